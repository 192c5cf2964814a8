// libFuzzer harness: the DroneCAN receiver and data types, with any ids,
// lengths and bytes (frames laid out as fuzz_frame_decoder.cpp's: 4 bytes
// id, little-endian, bit 31 extended; 1 byte length; the payload).
// Invariants checked (a violation traps, which libFuzzer reports):
//  - the receiver returns only its documented statuses, and a whole
//    transfer never exceeds its buffer;
//  - a decoded message encodes, and what it encodes to decodes and encodes
//    to the same bytes again (encoding is a function of the values);
//  - a re-encoded transfer's frames reassemble to the same payload;
//  - the same for GetNodeInfo's responses (service frames, any source).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hilbench/can_protocol/dronecan.hpp"

using namespace hilbench::can;
namespace dc = hilbench::can::dronecan;

namespace {

template <class M>
void round_trip(const std::uint8_t* p, std::size_t n, dc::DataType type) {
    M m;
    const dc::Status st = dc::decode(p, n, m);
    if (st != dc::Status::kOk && st != dc::Status::kBadPayload && st != dc::Status::kOverlong) __builtin_trap();
    if (st != dc::Status::kOk) return;
    std::uint8_t a[dc::kMaxPayload], b[dc::kMaxPayload];
    std::size_t na = 0, nb = 0;
    if (dc::encode(m, a, sizeof a, na) != dc::Status::kOk) __builtin_trap();
    M again;
    if (dc::decode(a, na, again) != dc::Status::kOk) __builtin_trap();
    if (dc::encode(again, b, sizeof b, nb) != dc::Status::kOk) __builtin_trap();
    if (nb != na || std::memcmp(a, b, na) != 0) __builtin_trap();
    Frame frames[dc::kMaxFrames];
    std::size_t nf = 0;
    if (dc::encode_transfer({16, type.id, 42}, type.signature, 3, a, na, frames, dc::kMaxFrames, nf) != dc::Status::kOk) __builtin_trap();
    dc::Receiver rx(type, 42);
    dc::Status last = dc::Status::kNotOurs;
    for (std::size_t i = 0; i < nf; ++i) last = rx.accept(frames[i]);
    if (last != dc::Status::kOk || rx.size() != na || std::memcmp(rx.payload(), a, na) != 0) __builtin_trap();
}

struct Followed {
    dc::DataType type;
    void (*check)(const std::uint8_t*, std::size_t, dc::DataType);
};

constexpr Followed kTypes[] = {
    {dc::kRawCommand, round_trip<dc::RawCommand>},   {dc::kEscStatus, round_trip<dc::EscStatus>},
    {dc::kRawImu, round_trip<dc::RawImu>},           {dc::kMagneticFieldStrength2, round_trip<dc::MagneticFieldStrength2>},
    {dc::kStaticPressure, round_trip<dc::StaticPressure>}, {dc::kStaticTemperature, round_trip<dc::StaticTemperature>},
    {dc::kFix2, round_trip<dc::Fix2>},               {dc::kArmingStatus, round_trip<dc::ArmingStatus>},
    {dc::kNodeStatus, round_trip<dc::NodeStatus>},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // One receiver per type, following the source of the first frame.
    if (size < 5) return 0;
    std::uint32_t first_id = 0;
    std::memcpy(&first_id, data, 4);
    const auto source = static_cast<std::uint8_t>(first_id & 0x7FU);
    dc::Receiver rx[sizeof kTypes / sizeof kTypes[0]] = {
        {kTypes[0].type, source}, {kTypes[1].type, source}, {kTypes[2].type, source},
        {kTypes[3].type, source}, {kTypes[4].type, source}, {kTypes[5].type, source},
        {kTypes[6].type, source}, {kTypes[7].type, source}, {kTypes[8].type, source}};
    dc::Receiver info = dc::Receiver::responses_to(dc::kGetNodeInfo, static_cast<std::uint8_t>((first_id >> 8) & 0x7FU));
    while (size >= 5) {
        Frame f;
        std::uint32_t raw_id = 0;
        std::memcpy(&raw_id, data, 4);
        f.extended = (raw_id & 0x80000000U) != 0;
        f.id = raw_id & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
        f.len = data[4] > 8 ? 8 : data[4];
        data += 5;
        size -= 5;
        const std::size_t n = size < f.len ? size : f.len;
        std::memcpy(f.data.data(), data, n);
        f.len = static_cast<std::uint8_t>(n);
        data += n;
        size -= n;
        for (std::size_t k = 0; k < sizeof kTypes / sizeof kTypes[0]; ++k) {
            const dc::Status st = rx[k].accept(f);
            if (static_cast<int>(st) >= static_cast<int>(dc::Status::kCount)) __builtin_trap();
            if (rx[k].size() > dc::kMaxPayload) __builtin_trap();
            if (st == dc::Status::kOk) kTypes[k].check(rx[k].payload(), rx[k].size(), kTypes[k].type);
        }
        // GetNodeInfo's responses, from any node, one transfer at a time.
        const dc::Status st = info.accept(f);
        if (static_cast<int>(st) >= static_cast<int>(dc::Status::kCount)) __builtin_trap();
        if (info.size() > dc::kMaxPayload) __builtin_trap();
        if (st == dc::Status::kOk) round_trip<dc::NodeInfo>(info.payload(), info.size(), dc::kGetNodeInfo);
    }
    return 0;
}
