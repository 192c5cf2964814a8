// libFuzzer harness: the protocol's frame decoder and E2E receiver, with any
// ID, length and bytes. Input layout: 4 bytes ID (little-endian; bit 31 =
// extended, bit 30 = CAN FD), 1 byte length (any value; the frame keeps it as given, up to
// 64), then the payload. Several frames may follow one another.
// Invariants checked (a violation traps, which libFuzzer reports):
//  - decode never reads beyond the frame, never returns an undefined status;
//  - an accepted frame re-encodes to exactly the same bytes (the codec is a
//    bijection on valid frames), and every decoded value is finite and
//    inside its DBC range, or NaN on a signal with a no-value (a motor slot
//    past the airframe's last rotor, SignalDef::has_none);
//  - the E2E receiver only ever returns its documented statuses;
//  - a CAN FD container that unpacks repacks to exactly the same 48 bytes
//    (pack_container is the inverse of unpack_container on valid frames),
//    and every PDU it carries is in the container's own ID group.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/container.hpp"
#include "hilbench/can_protocol/e2e.hpp"

using namespace hilbench::can;

namespace {

void check_container(const Frame& f) {
    Frame pdus[kContainerSlots];
    std::size_t n = 0;
    const CodecStatus st = unpack_container(f, pdus, kContainerSlots, n);
    if (st != CodecStatus::kOk) {
        if (n != 0) __builtin_trap();
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if ((pdus[i].id & 0x7F8u) != (f.id & 0x7F8u) || pdus[i].len != 8 || pdus[i].fd) __builtin_trap();
    }
    Frame again;
    if (pack_container(f.id, pdus, n, again) != CodecStatus::kOk) {
        if (n != 0) __builtin_trap();  // an empty page other than 0 cannot be named by its PDUs: not repacked
        return;
    }
    if (n > 0 && (again.len != f.len || std::memcmp(again.data.data(), f.data.data(), f.len) != 0)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    E2EReceiver rx;
    std::int64_t now_ns = 0;
    while (size >= 5) {
        Frame f;
        std::uint32_t raw_id = 0;
        std::memcpy(&raw_id, data, 4);
        f.extended = (raw_id & 0x80000000u) != 0;
        f.fd = (raw_id & 0x40000000u) != 0;
        f.id = raw_id & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
        f.len = data[4] > 64 ? 64 : data[4];
        data += 5;
        size -= 5;
        const std::size_t n = size < f.len ? size : f.len;
        std::memcpy(f.data.data(), data, n);
        data += n;
        size -= n;

        check_container(f);
        Decoded d;
        const CodecStatus st = decode(f, d);
        if (static_cast<int>(st) > static_cast<int>(CodecStatus::kTimeout)) __builtin_trap();
        if (st == CodecStatus::kOk) {
            if (d.def == nullptr || d.value_count + 2u != d.def->signal_count) __builtin_trap();
            for (std::uint8_t i = 0; i < d.value_count; ++i) {
                const SignalDef& s = d.def->signals[i + 2];
                if (s.has_none && std::isnan(d.values[i])) continue;
                if (!std::isfinite(d.values[i]) || d.values[i] < s.min - 1e-9 || d.values[i] > s.max + 1e-9) __builtin_trap();
            }
            Frame again;
            if (encode(*d.def, d.values, d.value_count, d.counter, again) != CodecStatus::kOk) __builtin_trap();
            if (again.id != f.id || again.len != f.len || again.extended || again.fd || f.fd || std::memcmp(again.data.data(), f.data.data(), f.len) != 0) __builtin_trap();
            now_ns += 1'000'000;
            const E2EResult e = rx.check(d.counter, now_ns);
            switch (e.status) {
                case CodecStatus::kOk:
                case CodecStatus::kCounterRepeat:
                case CodecStatus::kCounterJump: break;
                default: __builtin_trap();
            }
        }
    }
    return 0;
}
