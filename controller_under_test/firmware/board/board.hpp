#pragma once
// The board-support layer: everything the firmware needs from the MCU, and
// all that a port to another board replaces (docs/real_board.md). The
// emulated reference board is QEMU's netduinoplus2 (STM32F405, Cortex-M4F):
// its CAN link is SLCAN over USART1, which the bench's Linux kernel turns
// into a CAN netdev with the slcan driver. A board with its own CAN
// controller (bxCAN, FDCAN) implements can_read/can_write directly instead.
#include <cstddef>
#include <cstdint>

#include "hilbench/can_protocol/frame.hpp"

namespace hilbench::board {

void init();
// The CAN link. can_read is non-blocking: false when no frame is pending.
bool can_read(can::Frame& f);
// Sends one frame; blocks until the link has taken it. False if the frame
// cannot be carried (CAN FD on a classic link).
bool can_write(const can::Frame& f);
// True once the host has opened the link (SLCAN 'O'); frames are exchanged
// only while it is open, as on a USB adapter.
bool can_open();

// Waits for work: returns when the link may have input (at once if it has),
// and at least once per cycle-counter wrap. A core that polls instead keeps
// its emulator busy while it waits: QEMU ran the polling loop at a full host
// core between periods (5.7 s of CPU for 150 periods spaced 20 ms apart,
// against 1.7 s with this WFI); a real MCU saves power the same way.
void idle();

// A free-running cycle count of the core clock, extended to 64 bits; call
// at least every 2^24 cycles (0.1 s at 168 MHz) so that no wrap is missed.
std::uint64_t cycles();
std::uint32_t cpu_hz();

// The parameter image (controller_binding/params.hpp) in flash.
const std::uint8_t* params(std::size_t& size);

// Diagnostics for a person, not for the bus (semihosting on the emulated
// board; a real board would use SWO or nothing).
void diag(const char* s);
[[noreturn]] void halt();

}  // namespace hilbench::board
