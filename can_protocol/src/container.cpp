#include "hilbench/can_protocol/container.hpp"

#include "hilbench/can_protocol/crc8.hpp"

namespace hilbench::can {

namespace {

constexpr std::uint32_t kBenchSlots[kContainerSlots] = {0x101, 0x102, 0x103, 0x104, 0x100};
constexpr std::uint32_t kControllerSlots[kContainerSlots] = {0x110, 0x111, 0x112, 0x113, 0x114};

const std::uint32_t* slots_of(std::uint32_t container_id) noexcept {
    if (container_id == kBenchContainerId) return kBenchSlots;
    if (container_id == kControllerContainerId) return kControllerSlots;
    return nullptr;
}

std::uint8_t container_crc(std::uint32_t container_id, const std::uint8_t* data) noexcept {
    const std::uint16_t id = container_id == kBenchContainerId ? kBenchContainerDataId : kControllerContainerDataId;
    const std::uint8_t seed[2] = {static_cast<std::uint8_t>(id & 0xFFu), static_cast<std::uint8_t>(id >> 8)};
    std::uint8_t c = crc8_j1850_update(kCrc8J1850Init, seed, 2);
    c = crc8_j1850_update(c, data, kContainerMaskByte + 1);
    return static_cast<std::uint8_t>(c ^ kCrc8J1850XorOut);
}

}  // namespace

std::uint32_t container_slot_id(std::uint32_t container_id, std::size_t slot) noexcept {
    const std::uint32_t* s = slots_of(container_id);
    return s != nullptr && slot < kContainerSlots ? s[slot] : 0;
}

bool is_container(const Frame& f) noexcept {
    return !f.extended && slots_of(f.id) != nullptr;
}

CodecStatus pack_container(std::uint32_t container_id, const Frame* pdus, std::size_t n, Frame& out) noexcept {
    const std::uint32_t* slots = slots_of(container_id);
    if (slots == nullptr || n > kContainerSlots) return CodecStatus::kWrongMessage;
    Frame f;
    f.id = container_id;
    f.fd = true;
    f.len = kContainerLen;
    std::uint8_t mask = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Frame& p = pdus[i];
        if (p.len != kClassicMaxLen || p.fd) return CodecStatus::kWrongLength;
        std::size_t k = 0;
        while (k < kContainerSlots && (p.extended || slots[k] != p.id)) ++k;
        if (k == kContainerSlots || (mask & (1u << k)) != 0) return CodecStatus::kWrongMessage;
        mask = static_cast<std::uint8_t>(mask | (1u << k));
        for (std::size_t b = 0; b < kClassicMaxLen; ++b) f.data[k * kClassicMaxLen + b] = p.data[b];
    }
    f.data[kContainerMaskByte] = mask;
    f.data[kContainerCrcByte] = container_crc(container_id, f.data.data());
    out = f;
    return CodecStatus::kOk;
}

CodecStatus unpack_container(const Frame& in, Frame* out, std::size_t cap, std::size_t& n) noexcept {
    n = 0;
    if (!is_container(in)) return CodecStatus::kNotOurFrame;
    if (!in.fd || in.len != kContainerLen) return CodecStatus::kWrongLength;
    if (container_crc(in.id, in.data.data()) != in.data[kContainerCrcByte]) return CodecStatus::kBadCrc;
    const std::uint8_t mask = in.data[kContainerMaskByte];
    if ((mask >> kContainerSlots) != 0) return CodecStatus::kReservedBitsSet;
    for (std::size_t b = kContainerCrcByte + 1; b < kContainerLen; ++b) {
        if (in.data[b] != 0) return CodecStatus::kReservedBitsSet;
    }
    std::size_t count = 0;
    for (std::size_t k = 0; k < kContainerSlots; ++k) count += (mask >> k) & 1u;
    if (count > cap) return CodecStatus::kWrongLength;
    const std::uint32_t* slots = slots_of(in.id);
    for (std::size_t k = 0; k < kContainerSlots; ++k) {
        if (((mask >> k) & 1u) == 0) continue;
        Frame p;
        p.id = slots[k];
        p.len = kClassicMaxLen;
        for (std::size_t b = 0; b < kClassicMaxLen; ++b) p.data[b] = in.data[k * kClassicMaxLen + b];
        out[n++] = p;
    }
    return CodecStatus::kOk;
}

}  // namespace hilbench::can
