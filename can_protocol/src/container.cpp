#include "hilbench/can_protocol/container.hpp"

#include "hilbench/can_protocol/crc8.hpp"

namespace hilbench::can {

namespace {

// One slot table per (container, page); 0 = no slot. The one place the
// layout lives: make_fd_dbc.py writes the same table into hilbench_fd.dbc.
struct Page {
    std::uint32_t container_id;
    std::uint8_t page;
    std::uint16_t data_id;
    std::uint32_t slots[kContainerSlots];
};

constexpr Page kPages[] = {
    {kBenchContainerId, 0, kBenchContainerDataId, {0x101, 0x102, 0x103, 0x104, 0x100}},
    {kControllerContainerId, 0, kControllerContainerDataId, {0x110, 0x111, 0x112, 0x113, 0x114}},
    {kControllerContainerId, 1, kControllerContainerPage1DataId, {0x115, 0x116, 0, 0, 0}},
};

const Page* page_of(std::uint32_t container_id, std::size_t page) noexcept {
    for (const Page& p : kPages) {
        if (p.container_id == container_id && p.page == page) return &p;
    }
    return nullptr;
}

// The page of this container whose slot table holds `id`, or nullptr.
const Page* page_holding(std::uint32_t container_id, const Frame& pdu) noexcept {
    if (pdu.extended) return nullptr;
    for (const Page& p : kPages) {
        if (p.container_id != container_id) continue;
        for (const std::uint32_t s : p.slots) {
            if (s != 0 && s == pdu.id) return &p;
        }
    }
    return nullptr;
}

std::size_t slot_count(const Page& p) noexcept {
    std::size_t n = 0;
    while (n < kContainerSlots && p.slots[n] != 0) ++n;
    return n;
}

std::uint8_t container_crc(const Page& p, const std::uint8_t* data) noexcept {
    const std::uint8_t seed[2] = {static_cast<std::uint8_t>(p.data_id & 0xFFu), static_cast<std::uint8_t>(p.data_id >> 8)};
    std::uint8_t c = crc8_j1850_update(kCrc8J1850Init, seed, 2);
    c = crc8_j1850_update(c, data, kContainerMaskByte + 1);
    return static_cast<std::uint8_t>(c ^ kCrc8J1850XorOut);
}

}  // namespace

std::uint32_t container_slot_id(std::uint32_t container_id, std::size_t slot, std::size_t page) noexcept {
    const Page* p = page_of(container_id, page);
    return p != nullptr && slot < kContainerSlots ? p->slots[slot] : 0;
}

std::size_t container_pages(std::uint32_t container_id) noexcept {
    std::size_t n = 0;
    for (const Page& p : kPages) n += p.container_id == container_id ? 1u : 0u;
    return n;
}

bool is_container(const Frame& f) noexcept {
    return !f.extended && page_of(f.id, 0) != nullptr;
}

CodecStatus pack_container(std::uint32_t container_id, const Frame* pdus, std::size_t n, Frame& out) noexcept {
    const Page* page = n > 0 ? page_holding(container_id, pdus[0]) : page_of(container_id, 0);
    if (page == nullptr || n > kContainerSlots) return CodecStatus::kWrongMessage;
    Frame f;
    f.id = container_id;
    f.fd = true;
    f.len = kContainerLen;
    std::uint8_t mask = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Frame& p = pdus[i];
        if (p.len != kClassicMaxLen || p.fd) return CodecStatus::kWrongLength;
        std::size_t k = 0;
        while (k < kContainerSlots && (p.extended || page->slots[k] == 0 || page->slots[k] != p.id)) ++k;
        if (k == kContainerSlots || (mask & (1u << k)) != 0) return CodecStatus::kWrongMessage;
        mask = static_cast<std::uint8_t>(mask | (1u << k));
        for (std::size_t b = 0; b < kClassicMaxLen; ++b) f.data[k * kClassicMaxLen + b] = p.data[b];
    }
    f.data[kContainerMaskByte] = mask;
    f.data[kContainerCrcByte] = container_crc(*page, f.data.data());
    f.data[kContainerPageByte] = page->page;
    out = f;
    return CodecStatus::kOk;
}

CodecStatus pack_containers(std::uint32_t container_id, const Frame* pdus, std::size_t n, Frame* out,
                            std::size_t cap, std::size_t& count) noexcept {
    Frame packed[kMaxContainerPages];
    std::size_t made = 0;
    std::size_t placed = 0;
    for (std::size_t pg = 0; pg < kMaxContainerPages; ++pg) {
        const Page* page = page_of(container_id, pg);
        if (page == nullptr) break;
        Frame mine[kContainerSlots];
        std::size_t m = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (page_holding(container_id, pdus[i]) != page) continue;
            if (m == kContainerSlots) return CodecStatus::kWrongMessage;  // a repeat: no page has more slots
            mine[m++] = pdus[i];
        }
        if (m == 0) continue;
        const CodecStatus st = pack_container(container_id, mine, m, packed[made]);
        if (st != CodecStatus::kOk) return st;
        ++made;
        placed += m;
    }
    if (placed != n) return CodecStatus::kWrongMessage;  // a PDU no page of this container holds
    if (made > cap) return CodecStatus::kWrongLength;
    for (std::size_t i = 0; i < made; ++i) out[i] = packed[i];
    count = made;
    return CodecStatus::kOk;
}

CodecStatus unpack_container(const Frame& in, Frame* out, std::size_t cap, std::size_t& n) noexcept {
    n = 0;
    if (!is_container(in)) return CodecStatus::kNotOurFrame;
    if (!in.fd || in.len != kContainerLen) return CodecStatus::kWrongLength;
    const Page* page = page_of(in.id, in.data[kContainerPageByte]);
    if (page == nullptr) return CodecStatus::kReservedBitsSet;
    if (container_crc(*page, in.data.data()) != in.data[kContainerCrcByte]) return CodecStatus::kBadCrc;
    const std::uint8_t mask = in.data[kContainerMaskByte];
    if ((mask >> slot_count(*page)) != 0) return CodecStatus::kReservedBitsSet;
    for (std::size_t b = kContainerPageByte + 1; b < kContainerLen; ++b) {
        if (in.data[b] != 0) return CodecStatus::kReservedBitsSet;
    }
    // An empty slot is zero, as the packer leaves it: the container is then
    // exactly what packing its PDUs makes (the fuzz harness's invariant).
    for (std::size_t k = 0; k < kContainerSlots; ++k) {
        if (((mask >> k) & 1u) != 0) continue;
        for (std::size_t b = 0; b < kClassicMaxLen; ++b) {
            if (in.data[k * kClassicMaxLen + b] != 0) return CodecStatus::kReservedBitsSet;
        }
    }
    std::size_t count = 0;
    for (std::size_t k = 0; k < kContainerSlots; ++k) count += (mask >> k) & 1u;
    if (count > cap) return CodecStatus::kWrongLength;
    for (std::size_t k = 0; k < kContainerSlots; ++k) {
        if (((mask >> k) & 1u) == 0) continue;
        Frame p;
        p.id = page->slots[k];
        p.len = kClassicMaxLen;
        for (std::size_t b = 0; b < kClassicMaxLen; ++b) p.data[b] = in.data[k * kClassicMaxLen + b];
        out[n++] = p;
    }
    return CodecStatus::kOk;
}

}  // namespace hilbench::can
