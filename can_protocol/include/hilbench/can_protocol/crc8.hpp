#pragma once
// CRC-8 SAE J1850 as used by AUTOSAR E2E profiles 1 and 11:
// polynomial 0x1D, initial value 0xFF, final XOR 0xFF, no reflection.
#include <cstddef>
#include <cstdint>

namespace hilbench::can {

inline constexpr std::uint8_t kCrc8J1850Poly = 0x1D;
inline constexpr std::uint8_t kCrc8J1850Init = 0xFF;
inline constexpr std::uint8_t kCrc8J1850XorOut = 0xFF;

// One byte's eight polynomial steps, MSB first: what the table holds for
// each byte value (crc8.cpp), and what constexpr code can use directly.
constexpr std::uint8_t crc8_j1850_shift8(std::uint8_t c) {
    for (int b = 0; b < 8; ++b) {
        c = static_cast<std::uint8_t>((c & 0x80u) != 0 ? ((c << 1) ^ kCrc8J1850Poly) : (c << 1));
    }
    return c;
}

// Continues a CRC over `len` bytes. `crc` is the running register value
// (start from kCrc8J1850Init; apply kCrc8J1850XorOut once at the end).
std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* data, std::size_t len) noexcept;

// The complete AUTOSAR Crc_CalculateCRC8 over one buffer.
std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t len) noexcept;

}  // namespace hilbench::can
