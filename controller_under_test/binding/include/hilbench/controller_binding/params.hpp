#pragma once
// The parameter image: a BindingConfig as bytes, the way a flight board keeps
// its parameters in a flash sector. The bench writes it from a gains file;
// the firmware reads it at boot from a fixed address (on the emulated board,
// QEMU's -device loader puts it there; on a real board a flashing tool does).
//
// Layout, little-endian, independent of the compiler and of Scalar:
//   u32 magic 'HBP1' (0x31504248), u16 version, u16 payload bytes,
//   payload: u8/u16 fields and IEEE-754 binary32 values in visit order,
//   u32 CRC-32 (IEEE 802.3, reflected, init and xorout 0xFFFFFFFF) of all
//   bytes before it.
// Values are stored as float32 because the firmware computes in float; a
// double build that reads an image gets the same float-rounded gains.
#include <cstddef>
#include <cstdint>

#include "hilbench/controller_binding/binding.hpp"

namespace hilbench::binding {

inline constexpr std::uint32_t kParamsMagic = 0x31504248u;  // "HBP1" in memory order
inline constexpr std::uint16_t kParamsVersion = 2;
inline constexpr std::size_t kParamsMaxBytes = 1024;

enum class ParamsStatus : std::uint8_t {
    kOk = 0,
    kTooSmall,     // buffer shorter than the header, or than header + payload + CRC
    kBadMagic,     // no image here (erased flash reads 0xFF...)
    kBadVersion,   // written by another layout version
    kBadLength,    // payload length differs from this version's
    kBadCrc,
    kBadValue,     // an enum or count out of range, or a non-finite value
};
const char* params_status_name(ParamsStatus s) noexcept;

// Writes the image of c into out (capacity cap). Returns its size in bytes,
// 0 when cap is too small (nothing useful is written then).
std::size_t write_params(const BindingConfig& c, std::uint8_t* out, std::size_t cap) noexcept;
// Reads an image; c is changed only when the result is kOk.
ParamsStatus read_params(const std::uint8_t* in, std::size_t size, BindingConfig& c) noexcept;
std::uint32_t crc32_ieee(const std::uint8_t* p, std::size_t n) noexcept;

}  // namespace hilbench::binding
