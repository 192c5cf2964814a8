#include "hilbench/can_protocol/slcan.hpp"

namespace hilbench::can::slcan {
namespace {

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

constexpr char kHex[] = "0123456789ABCDEF";

}  // namespace

const char* line_status_name(LineStatus s) noexcept {
    switch (s) {
        case LineStatus::kFrame: return "frame";
        case LineStatus::kRemote: return "remote frame";
        case LineStatus::kCommand: return "command";
        case LineStatus::kEmpty: return "empty line";
        case LineStatus::kBadHex: return "bad hex digit";
        case LineStatus::kBadLength: return "data length does not match the DLC";
        case LineStatus::kBadId: return "identifier out of range";
        case LineStatus::kTooLong: return "line too long";
    }
    return "unknown";
}

Line parse_line(const char* s, std::size_t n) noexcept {
    Line l;
    if (n == 0) {
        l.status = LineStatus::kEmpty;
        return l;
    }
    const char k = s[0];
    const bool ext = k == 'T' || k == 'R';
    const bool remote = k == 'r' || k == 'R';
    if (k != 't' && k != 'T' && !remote) {
        l.status = LineStatus::kCommand;
        l.command = k;
        for (std::size_t i = 1; i < n && i < 4; ++i) l.arg[i - 1] = s[i];
        return l;
    }
    const std::size_t id_digits = ext ? 8 : 3;
    if (n < 1 + id_digits + 1) {
        l.status = LineStatus::kBadLength;
        return l;
    }
    std::uint32_t id = 0;
    for (std::size_t i = 0; i < id_digits; ++i) {
        const int v = hex_value(s[1 + i]);
        if (v < 0) {
            l.status = LineStatus::kBadHex;
            return l;
        }
        id = (id << 4) | static_cast<std::uint32_t>(v);
    }
    if (id > (ext ? kExtIdMask : kStdIdMask)) {
        l.status = LineStatus::kBadId;
        return l;
    }
    const int dlc = hex_value(s[1 + id_digits]);
    if (dlc < 0 || dlc > 8) {
        l.status = dlc < 0 ? LineStatus::kBadHex : LineStatus::kBadLength;
        return l;
    }
    const std::size_t data_at = 2 + id_digits;
    const std::size_t want = remote ? data_at : data_at + 2 * static_cast<std::size_t>(dlc);
    if (n != want) {
        l.status = LineStatus::kBadLength;
        return l;
    }
    l.frame.id = id;
    l.frame.extended = ext;
    l.frame.len = static_cast<std::uint8_t>(dlc);
    if (remote) {
        l.status = LineStatus::kRemote;
        return l;
    }
    for (int i = 0; i < dlc; ++i) {
        const int hi = hex_value(s[data_at + 2 * static_cast<std::size_t>(i)]);
        const int lo = hex_value(s[data_at + 2 * static_cast<std::size_t>(i) + 1]);
        if (hi < 0 || lo < 0) {
            l.status = LineStatus::kBadHex;
            return l;
        }
        l.frame.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((hi << 4) | lo);
    }
    l.status = LineStatus::kFrame;
    return l;
}

std::size_t encode(const Frame& f, char* out, std::size_t cap) noexcept {
    if (f.fd || f.len > 8) return 0;
    const std::size_t id_digits = f.extended ? 8 : 3;
    const std::size_t total = 1 + id_digits + 1 + 2 * std::size_t{f.len} + 1;
    if (cap < total) return 0;
    std::size_t k = 0;
    out[k++] = f.extended ? 'T' : 't';
    for (std::size_t i = 0; i < id_digits; ++i) {
        out[k++] = kHex[(f.id >> (4 * (id_digits - 1 - i))) & 0xFu];
    }
    out[k++] = kHex[f.len];
    for (std::size_t i = 0; i < f.len; ++i) {
        out[k++] = kHex[f.data[i] >> 4];
        out[k++] = kHex[f.data[i] & 0xFu];
    }
    out[k++] = '\r';
    return k;
}

bool LineReader::feed(char c) noexcept {
    if (c == '\n') return false;
    if (c == '\r') {
        done_overflow_ = overflow_;
        done_n_ = n_;
        n_ = 0;
        overflow_ = false;
        return true;
    }
    if (n_ < kMaxLine) {
        buf_[n_++] = c;
    } else {
        overflow_ = true;
    }
    return false;
}

Line LineReader::line() const noexcept {
    if (done_overflow_) {
        Line l;
        l.status = LineStatus::kTooLong;
        return l;
    }
    // The buffer was reset for the next line, but its characters are only
    // overwritten by later feeds, and line() is read before those.
    return parse_line(buf_, done_n_);
}

}  // namespace hilbench::can::slcan
