#pragma once
// SLCAN (the Lawicel ASCII protocol of serial and USB CAN adapters such as
// CANable, and of the Linux slcan line discipline): classic CAN frames as
// text lines over a UART. Portable (no heap, exceptions or OS), used by the
// firmware's board layer, which speaks it to the kernel's slcan driver.
//
//   t iii l dd..  \r   standard frame: 3 hex ID digits, DLC 0-8, 2*DLC hex
//   T iiiiiiii l dd.. \r   extended frame: 8 hex ID digits
//   r iii l / R iiiiiiii l   remote frames (parsed, reported as kRemote)
//   O, C, S0..S8, V, N, F, Z..: adapter commands (open, close, bitrate, ...)
// Hex digits are accepted in either case and written upper case, as the
// kernel driver writes them.
#include <cstddef>
#include <cstdint>

#include "hilbench/can_protocol/frame.hpp"

namespace hilbench::can::slcan {

// The longest line: T + 8 ID digits + DLC + 16 data digits (+ '\r').
inline constexpr std::size_t kMaxLine = 26;

enum class LineStatus : std::uint8_t {
    kFrame = 0,    // a data frame in `frame`
    kRemote,       // a remote frame: not used by the protocol, not an error
    kCommand,      // an adapter command in `command` (the first character)
    kEmpty,        // an empty line (a bare '\r', e.g. an acknowledgement)
    kBadHex,       // a character that is not a hex digit where one must be
    kBadLength,    // digits do not match the DLC, or the DLC is over 8
    kBadId,        // a standard ID above 0x7FF or an extended one above 29 bits
    kTooLong,      // the line overflowed kMaxLine before its '\r'
};
const char* line_status_name(LineStatus s) noexcept;

struct Line {
    LineStatus status = LineStatus::kEmpty;
    Frame frame;
    char command = 0;
    char arg[4] = {0, 0, 0, 0};  // up to 3 characters after a command letter
};

// Parses one line without its terminating '\r'.
Line parse_line(const char* s, std::size_t n) noexcept;

// Writes f as a transmit command with its '\r'. Returns the number of
// characters, 0 (and nothing written) when f is a CAN FD frame, longer than
// 8 bytes, or cap is too small.
std::size_t encode(const Frame& f, char* out, std::size_t cap) noexcept;

// Collects characters into lines. feed() returns true when c ended a line
// ('\r'); line() then holds it until the next feed(). An overlong line is
// reported once, as kTooLong, at its '\r'. '\n' is ignored (terminals add it).
class LineReader {
public:
    bool feed(char c) noexcept;
    [[nodiscard]] Line line() const noexcept;

private:
    char buf_[kMaxLine] = {};
    std::size_t n_ = 0;
    bool overflow_ = false;
    bool done_overflow_ = false;
    std::size_t done_n_ = 0;
};

}  // namespace hilbench::can::slcan
