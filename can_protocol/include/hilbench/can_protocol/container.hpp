#pragma once
// CAN FD containers: one CAN FD frame carries a whole direction
// of a control period, so a period takes 2 frames instead of 8 and a 1 kHz
// loop fits a 1 Mbit/s / 5 Mbit/s FD bus (docs/protocol.md, bus load).
//
// A container is a static layout of the classic protocol's 8-byte PDUs
// (hilbench_fd.dbc): each PDU keeps its own E2E protection (CRC-8 and alive
// counter, AUTOSAR profile 1 style), so the receiver checks every message
// exactly as it does on a classic bus. The container adds a presence mask
// (which slots are filled) and a CRC-8 over the slots and the mask, seeded
// with the container's data ID; the CAN FD frame's own CRC-17/21 covers the
// rest.
//
//   bytes  0..39  slots 0..4, 8 bytes each, in delivery order; an empty slot is zero
//   byte   40     presence mask: bit k set = slot k holds its PDU
//   byte   41     CRC-8 SAE J1850 over (page's data ID low, high, bytes 0..40)
//   byte   42     page: which slot table bytes 0..39 follow (a multiplexor)
//   bytes 43..47  reserved, zero
//
// Slots, bench container 0x107, page 0: BENCH_ATTITUDE, BENCH_RATES,
// BENCH_SETPOINT, BENCH_RATE_SETPOINT, BENCH_SYNC (SYNC last: it is what
// starts the controller's step, as it is the last classic frame of a period).
// Controller container 0x117, page 0: CTRL_MOTORS_A, CTRL_MOTORS_B,
// CTRL_STATUS, CTRL_DOB, CTRL_AUTOTUNE; page 1: CTRL_MOTORS_C, CTRL_MOTORS_D
// (rotors 7-12), sent only when the airframe has them. Each page seeds the
// container CRC with its own data ID, so a page byte bent on the wire fails
// the CRC rather than moving PDUs to another slot table. Page 0 is byte for
// byte the container of a six-rotor answer; a second page (a second 48-byte
// frame) rather than a longer frame keeps one length per DBC message.
//
// Portable: no heap, no exceptions (the firmware builds it).
#include <cstddef>
#include <cstdint>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/frame.hpp"

namespace hilbench::can {

inline constexpr std::uint32_t kBenchContainerId = 0x107;       // in the bench's ID group
inline constexpr std::uint32_t kControllerContainerId = 0x117;  // in the controller's ID group
inline constexpr std::uint8_t kContainerLen = 48;               // a valid CAN FD length (DLC 14)
inline constexpr std::size_t kContainerSlots = 5;
inline constexpr std::size_t kContainerMaskByte = 40;
inline constexpr std::size_t kContainerCrcByte = 41;
inline constexpr std::size_t kContainerPageByte = 42;
inline constexpr std::size_t kMaxContainerPages = 2;  // per container ID
inline constexpr std::uint16_t kBenchContainerDataId = 0xB107;
inline constexpr std::uint16_t kControllerContainerDataId = 0xB117;       // page 0
inline constexpr std::uint16_t kControllerContainerPage1DataId = 0xB217;  // page 1

// The classic ID in slot k of a container's page, 0 where that page has no
// such slot (or the container no such page).
std::uint32_t container_slot_id(std::uint32_t container_id, std::size_t slot, std::size_t page = 0) noexcept;
// The number of pages a container ID has (0 for any other ID).
std::size_t container_pages(std::uint32_t container_id) noexcept;
// True for the two container IDs (standard identifiers).
bool is_container(const Frame& f) noexcept;

// Packs n classic PDUs (each 8 bytes, all in one page of this container's
// slot tables, none twice) into one CAN FD frame. All-or-nothing:
// kWrongMessage for a PDU that has no slot in the first PDU's page or repeats
// one, kWrongLength for a PDU that is not 8 bytes; `out` is untouched on error.
CodecStatus pack_container(std::uint32_t container_id, const Frame* pdus, std::size_t n, Frame& out) noexcept;

// Packs n PDUs into one container per page they use, in page order (page 0
// first): what a sender with up to kMaxContainerPages pages of PDUs calls.
// All-or-nothing as pack_container; count = the frames written to out
// (cap >= kMaxContainerPages always suffices).
CodecStatus pack_containers(std::uint32_t container_id, const Frame* pdus, std::size_t n, Frame* out,
                            std::size_t cap, std::size_t& count) noexcept;

// Unpacks a container into its PDUs, in slot order, as classic frames.
// kNotOurFrame for any other frame (not an error), kWrongLength unless a
// 48-byte FD frame, kReservedBitsSet for a page the container does not have,
// mask bits past the page's last slot, non-zero reserved bytes or a non-zero
// byte in an empty slot, kBadCrc for
// a container CRC mismatch. n = 0 and `out` untouched on error.
CodecStatus unpack_container(const Frame& in, Frame* out, std::size_t cap, std::size_t& n) noexcept;

// Calls fn(pdu) for each PDU a received frame carries: the frame itself
// when it is not a container, else the container's PDUs in slot order.
// Returns kOk, or the container's refusal (fn is then not called): the one
// place every receiver (bench, node, firmware, fault injector) unpacks.
template <typename Fn>
CodecStatus for_each_pdu(const Frame& f, Fn&& fn) {
    if (!is_container(f)) {
        fn(f);
        return CodecStatus::kOk;
    }
    Frame pdus[kContainerSlots];
    std::size_t n = 0;
    const CodecStatus st = unpack_container(f, pdus, kContainerSlots, n);
    if (st != CodecStatus::kOk) return st;
    for (std::size_t i = 0; i < n; ++i) fn(pdus[i]);
    return CodecStatus::kOk;
}

}  // namespace hilbench::can
