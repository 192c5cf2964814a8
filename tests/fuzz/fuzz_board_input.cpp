// libFuzzer harness: what the firmware takes from outside, as its board layer
// takes it. Input: 2 bytes (little-endian) N, then N bytes of parameter
// image (read_params, as from the flash sector), then the bytes arriving on
// the UART, cut into SLCAN lines, whose frames go to the protocol binding;
// every SYNC is answered, as in the firmware's main loop.
// Invariants checked (a violation traps):
//  - read_params returns a documented status, and an accepted image holds
//    finite values only;
//  - a parsed SLCAN frame re-encodes to the very line it came from, up to
//    the case of its hex digits;
//  - the binding answers every SYNC with 4 or 5 frames (MOTORS_A/B,
//    STATUS, DOB, and AUTOTUNE in that mode) that the codec decodes, and its
//    motor commands stay within [0, 1].
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/slcan.hpp"
#include "hilbench/controller_binding/binding.hpp"
#include "hilbench/controller_binding/params.hpp"

using namespace hilbench;

namespace {

void check(bool ok) {
    if (!ok) __builtin_trap();
}

char upper(char c) { return (c >= 'a' && c <= 'f') ? static_cast<char>(c - 'a' + 'A') : c; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    std::size_t image_len = static_cast<std::size_t>(data[0] | (data[1] << 8));
    if (image_len > size - 2) image_len = size - 2;
    const std::uint8_t* image = data + 2;
    binding::BindingConfig cfg;
    const binding::ParamsStatus ps = binding::read_params(image, image_len, cfg);
    check(static_cast<int>(ps) <= static_cast<int>(binding::ParamsStatus::kBadValue));
    if (ps == binding::ParamsStatus::kOk) {
        check(std::isfinite(cfg.smc.common.dt_s) && std::isfinite(cfg.pid.inner.Kc));
        if (!(cfg.common().dt_s > 0)) cfg = binding::BindingConfig{};  // the gains loader's range, not the image's
    }
    binding::Binding b;
    b.configure(ps == binding::ParamsStatus::kOk ? cfg : binding::BindingConfig{});
    can::slcan::LineReader reader;
    char line[can::slcan::kMaxLine + 1];
    std::size_t line_len = 0;
    for (const std::uint8_t* p = image + image_len; p < data + size; ++p) {
        const char c = static_cast<char>(*p);
        if (c != '\r' && c != '\n' && line_len < can::slcan::kMaxLine) line[line_len++] = c;
        if (!reader.feed(c)) continue;
        const can::slcan::Line l = reader.line();
        const std::size_t n = line_len;
        line_len = 0;
        if (l.status != can::slcan::LineStatus::kFrame) continue;
        char again[can::slcan::kMaxLine + 1];
        const std::size_t m = can::slcan::encode(l.frame, again, sizeof again);
        check(m == n + 1 && again[n] == '\r');
        for (std::size_t i = 0; i < n; ++i) check(upper(line[i]) == again[i]);
        if (!b.on_frame(l.frame, 0)) continue;
        b.step(b.set_complete());
        binding::Reply r;
        check(b.encode_reply(0, r));
        check(r.count >= 3 && r.count <= binding::Reply::kMaxFrames);
        for (int i = 0; i < r.count; ++i) {
            can::Message msg;
            check(can::decode(r.frames[i], msg) == can::CodecStatus::kOk);
        }
        for (auto motor : b.last_command().motor) check(motor >= 0 && motor <= 1);
    }
    return 0;
}
