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
//   bytes  0..39  slots 0..4, 8 bytes each, in delivery order
//   byte   40     presence mask: bit k set = slot k holds its PDU
//   byte   41     CRC-8 SAE J1850 over (data ID low, data ID high, bytes 0..40)
//   bytes 42..47  reserved, zero
//
// Slots, bench container 0x107: BENCH_ATTITUDE, BENCH_RATES, BENCH_SETPOINT,
// BENCH_RATE_SETPOINT, BENCH_SYNC (SYNC last: it is what starts the
// controller's step, as it is the last classic frame of a period).
// Controller container 0x117: CTRL_MOTORS_A, CTRL_MOTORS_B, CTRL_STATUS,
// CTRL_DOB, CTRL_AUTOTUNE.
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
inline constexpr std::uint16_t kBenchContainerDataId = 0xB107;
inline constexpr std::uint16_t kControllerContainerDataId = 0xB117;

// The classic ID in slot k of a container (k < kContainerSlots).
std::uint32_t container_slot_id(std::uint32_t container_id, std::size_t slot) noexcept;
// True for the two container IDs (standard identifiers).
bool is_container(const Frame& f) noexcept;

// Packs n classic PDUs (each 8 bytes, each an ID of this container's slots,
// none twice) into one CAN FD frame. All-or-nothing: kWrongMessage for a PDU
// that has no slot here or repeats one, kWrongLength for a PDU that is not 8
// bytes; `out` is untouched on error.
CodecStatus pack_container(std::uint32_t container_id, const Frame* pdus, std::size_t n, Frame& out) noexcept;

// Unpacks a container into its PDUs, in slot order, as classic frames.
// kNotOurFrame for any other frame (not an error), kWrongLength unless a
// 48-byte FD frame, kBadCrc for a container CRC mismatch, kReservedBitsSet
// for mask bits past the last slot or non-zero reserved bytes. n = 0 and
// `out` untouched on error.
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
