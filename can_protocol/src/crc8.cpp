#include "hilbench/can_protocol/crc8.hpp"

#include <array>

namespace hilbench::can {
namespace {

// 256-entry table built at compile time from the polynomial, MSB first.
constexpr std::array<std::uint8_t, 256> make_table() {
    std::array<std::uint8_t, 256> t{};
    for (unsigned i = 0; i < 256; ++i) t[i] = crc8_j1850_shift8(static_cast<std::uint8_t>(i));
    return t;
}
constexpr auto kTable = make_table();

}  // namespace

std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* data, std::size_t len) noexcept {
    for (std::size_t i = 0; i < len; ++i) {
        crc = kTable[static_cast<std::uint8_t>(crc ^ data[i])];
    }
    return crc;
}

std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t len) noexcept {
    return static_cast<std::uint8_t>(crc8_j1850_update(kCrc8J1850Init, data, len) ^ kCrc8J1850XorOut);
}

}  // namespace hilbench::can
