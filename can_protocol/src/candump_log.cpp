#include "hilbench/can_protocol/candump_log.hpp"

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <type_traits>

#include "hilbench/can_protocol/bus_load.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/common/decimal.hpp"

namespace hilbench::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
// Each byte's two hex digits, for a frame's data: a copy a byte, not two
// lookups and shifts.
constexpr std::array<char, 512> kHexPairs = [] {
    std::array<char, 512> t{};
    for (std::size_t b = 0; b < 256; ++b) {
        t[2 * b] = kHex[b >> 4];
        t[2 * b + 1] = kHex[b & 0xF];
    }
    return t;
}();

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

// The CAN FD lengths a DLC can express.
bool valid_fd_len(std::size_t n) {
    return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

}  // namespace

std::int64_t realtime_us() { return clock::realtime_ns() / 1000; }

namespace {

// One line from its parts: the writer's LogEntry, or the keeper's record.
std::size_t format_line(std::int64_t timestamp_us, const char* name, std::size_t name_len, const Frame& frame,
                        bool error_frame, char* out, std::size_t cap) {
    // Written by hand, not with snprintf: this runs for every frame of every
    // run, and snprintf cost about 3 500 instructions a line.
    const std::size_t n = frame.len > kFdMaxLen ? kFdMaxLen : frame.len;
    const std::size_t need = 20 + name_len + 1 + 8 + 3 + 2 * n;
    if (cap < need) return 0;
    std::size_t k = 0;
    const std::int64_t us = timestamp_us < 0 ? 0 : timestamp_us;
    auto digits = [&](std::uint64_t v, int width) {
        k = static_cast<std::size_t>(decimal::put(out + k, v, width) - out);
    };
    out[k++] = '(';
    const auto seconds = static_cast<std::uint64_t>(us / 1'000'000);
    if (seconds <= UINT32_MAX) {
        // Until the year 2106: 32-bit divisions, cheaper than 64-bit ones.
        k = static_cast<std::size_t>(decimal::put_fixed(out + k, static_cast<std::uint32_t>(seconds), 10) - out);
    } else {
        digits(seconds, 10);
    }
    out[k++] = '.';
    k = static_cast<std::size_t>(decimal::put_fixed(out + k, static_cast<std::uint32_t>(us % 1'000'000), 6) - out);
    out[k++] = ')';
    out[k++] = ' ';
    std::memcpy(out + k, name, name_len);
    k += name_len;
    out[k++] = ' ';
    const bool wide = error_frame || frame.extended;
    const std::uint32_t id = error_frame ? ((frame.id & 0x1FFFFFFFu) | kCanErrFlag)
                             : frame.extended ? (frame.id & kExtIdMask)
                                                : (frame.id & kStdIdMask);
    if (wide) {
        for (int shift = 24; shift >= 0; shift -= 8) {
            std::memcpy(out + k, kHexPairs.data() + 2 * ((id >> shift) & 0xFFu), 2);
            k += 2;
        }
    } else {
        out[k++] = kHex[(id >> 8) & 0xFu];
        std::memcpy(out + k, kHexPairs.data() + 2 * (id & 0xFFu), 2);
        k += 2;
    }
    out[k++] = '#';
    if (frame.fd) {
        out[k++] = '#';
        out[k++] = '1';  // flags: BRS; hilbench sends FD frames with bit-rate switching
    }
    const auto hex_bytes = [&](std::size_t count) {
        for (std::size_t i = 0; i < count; ++i) std::memcpy(out + k + 2 * i, kHexPairs.data() + 2 * frame.data[i], 2);
        k += 2 * count;
    };
    if (n == 8) {
        hex_bytes(8);  // nearly every frame: a loop of known length, unrolled
    } else {
        hex_bytes(n);
    }
    return k;
}

// What the bench's thread copies into the keeper's ring for one frame
// (mapped_log.hpp, kKeeper): the line's parts, the payload only as long as
// the frame's.
struct CandumpRecord {
    std::int64_t timestamp_us;
    std::uint32_t id;
    std::uint8_t len;
    std::uint8_t flags;  // bit 0 extended, bit 1 FD, bit 2 error frame
    std::uint8_t name_len;
    std::uint8_t pad;
    char name[16];
    std::uint8_t data[kFdMaxLen];
};
static_assert(std::is_trivially_copyable_v<CandumpRecord> && sizeof(CandumpRecord) <= mapped_log::kMaxRecord);

// Runs in the keeper: plain computation on the record's bytes.
std::size_t format_record(const void* record, char* out, std::size_t cap) {
    CandumpRecord r;
    std::memcpy(&r, record, offsetof(CandumpRecord, data));
    Frame f;
    f.id = r.id;
    f.extended = (r.flags & 1u) != 0;
    f.fd = (r.flags & 2u) != 0;
    f.len = r.len;
    std::memcpy(f.data.data(), static_cast<const unsigned char*>(record) + offsetof(CandumpRecord, data),
                r.len > kFdMaxLen ? kFdMaxLen : r.len);
    const std::size_t n = format_line(r.timestamp_us, r.name, r.name_len, f, (r.flags & 4u) != 0, out, cap - 1);
    out[n] = '\n';
    return n + 1;
}

}  // namespace

std::size_t format_candump_line(const LogEntry& e, char* out, std::size_t cap) {
    return format_line(e.timestamp_us, e.interface_name.data(), e.interface_name.size(), e.frame, e.error_frame, out,
                       cap);
}

std::string format_candump_line(const LogEntry& e) {
    char buf[256];
    const std::size_t n = format_candump_line(e, buf, sizeof buf);
    if (n > 0) return std::string(buf, n);
    std::string big(20 + e.interface_name.size() + 16 + 2 * kFdMaxLen, '\0');
    big.resize(format_candump_line(e, big.data(), big.size()));
    return big;
}

namespace {

// "(seconds.micros)" at the start of the line, then its space; p after it.
bool parse_timestamp(const std::string& line, LogEntry& e, std::size_t& p, std::string& error) {
    if (line.empty() || line[0] != '(') {
        error = "expected '(' starting a timestamp '(seconds.micros)'";
        return false;
    }
    const std::size_t close = line.find(')');
    const std::size_t dot = line.find('.');
    if (close == std::string::npos || dot == std::string::npos || dot > close || close - dot != 7) {
        error = "expected a timestamp '(seconds.micros)' with 6 digits of microseconds";
        return false;
    }
    std::int64_t sec = 0;
    std::int64_t usec = 0;
    for (std::size_t i = 1; i < dot; ++i) {
        if (line[i] < '0' || line[i] > '9') {
            error = "expected digits in the timestamp's seconds";
            return false;
        }
        sec = sec * 10 + (line[i] - '0');
        // At most 12 digits (31,000 years), so that sec * 1e6 + usec fits in
        // 64 bits (the fuzzer found the overflow; tests/fuzz/regressions/).
        if (sec > 999'999'999'999LL) {
            error = "timestamp seconds out of range (at most 12 digits)";
            return false;
        }
    }
    for (std::size_t i = dot + 1; i < close; ++i) {
        if (line[i] < '0' || line[i] > '9') {
            error = "expected digits in the timestamp's microseconds";
            return false;
        }
        usec = usec * 10 + (line[i] - '0');
    }
    if (dot == 1) {
        error = "expected digits before '.' in the timestamp";
        return false;
    }
    e.timestamp_us = sec * 1'000'000 + usec;
    p = close + 1;
    if (p >= line.size() || line[p] != ' ') {
        error = "expected a space after the timestamp";
        return false;
    }
    ++p;
    return true;
}

// "iface " from p; p after the space.
bool parse_interface(const std::string& line, LogEntry& e, std::size_t& p, std::string& error) {
    const std::size_t sp = line.find(' ', p);
    if (sp == std::string::npos || sp == p || sp - p > 15) {
        error = "expected an interface name (1-15 characters) followed by a space";
        return false;
    }
    e.interface_name = line.substr(p, sp - p);
    p = sp + 1;
    return true;
}

// "ID#" or "ID##F" from p (3 or 8 hex digits, the error flag in the 8-digit
// form); p at the payload's first digit.
bool parse_id(const std::string& line, LogEntry& e, std::size_t& p, std::string& error) {
    const std::size_t hash = line.find('#', p);
    if (hash == std::string::npos) {
        error = "expected ID#DATA";
        return false;
    }
    const std::size_t id_len = hash - p;
    if (id_len != 3 && id_len != 8) {
        error = "expected a 3-digit (standard) or 8-digit (extended) hex ID";
        return false;
    }
    std::uint32_t id = 0;
    for (std::size_t i = p; i < hash; ++i) {
        const int v = hex_value(line[i]);
        if (v < 0) {
            error = "expected hex digits in the ID";
            return false;
        }
        id = (id << 4) | static_cast<std::uint32_t>(v);
    }
    if (id_len == 8) {
        if ((id & kCanErrFlag) != 0) {
            e.error_frame = true;
            id &= ~kCanErrFlag;
        } else {
            e.frame.extended = true;
        }
        if (id > kExtIdMask) {
            error = "ID out of 29-bit range";
            return false;
        }
    } else if (id > kStdIdMask) {
        error = "standard ID above 0x7FF";
        return false;
    }
    e.frame.id = id;
    p = hash + 1;
    if (p < line.size() && line[p] == '#') {
        e.frame.fd = true;
        ++p;
        if (p >= line.size() || hex_value(line[p]) < 0) {
            error = "expected one hex digit of CAN FD flags after '##'";
            return false;
        }
        ++p;
    } else if (p < line.size() && (line[p] == 'R' || line[p] == 'r')) {
        error = "remote frames are not used by this protocol";
        return false;
    }
    return true;
}

// The payload's hex pairs from p to the end of the line.
bool parse_payload(const std::string& line, LogEntry& e, std::size_t p, std::string& error) {
    std::size_t end = line.size();
    while (end > p && (line[end - 1] == '\r' || line[end - 1] == ' ')) {
        --end;  // tolerate trailing whitespace from other tools
    }
    const std::size_t digits = end - p;
    const std::size_t max_len = e.frame.fd ? kFdMaxLen : kClassicMaxLen;
    if (digits % 2 != 0 || digits / 2 > max_len || (e.frame.fd && !valid_fd_len(digits / 2))) {
        error = e.frame.fd ? "expected a CAN FD payload of 0-8, 12, 16, 20, 24, 32, 48 or 64 bytes in hex"
                           : "expected 0-8 payload bytes as pairs of hex digits";
        return false;
    }
    for (std::size_t i = 0; i < digits / 2; ++i) {
        const int hi = hex_value(line[p + 2 * i]);
        const int lo = hex_value(line[p + 2 * i + 1]);
        if (hi < 0 || lo < 0) {
            error = "expected hex digits in the payload";
            return false;
        }
        e.frame.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
    }
    e.frame.len = static_cast<std::uint8_t>(digits / 2);
    return true;
}

}  // namespace

bool parse_candump_line(const std::string& line, LogEntry& out, std::string& error) {
    // "(sec.usec) iface ID#DATA" (candump -L), field by field.
    LogEntry e;
    std::size_t p = 0;
    if (!parse_timestamp(line, e, p, error) || !parse_interface(line, e, p, error) || !parse_id(line, e, p, error) ||
        !parse_payload(line, e, p, error)) {
        return false;
    }
    out = e;
    return true;
}

std::unique_ptr<CandumpWriter> CandumpWriter::create(const std::string& path, bool overwrite, std::string& error) {
    auto log = mapped_log::Log::create(path, overwrite, error);
    if (!log) {
        error = "cannot create log: " + error;
        return nullptr;
    }
    return std::unique_ptr<CandumpWriter>(new CandumpWriter(std::move(log)));
}

CandumpWriter::~CandumpWriter() { log_->close(); }

bool CandumpWriter::write(const LogEntry& e) {
    return write(e.timestamp_us, e.interface_name, e.frame, e.error_frame);
}

bool CandumpWriter::write(std::int64_t timestamp_us, const std::string& interface_name, const Frame& frame,
                          bool error_frame) {
    bool ok = false;
    if (interface_name.size() <= sizeof(CandumpRecord::name)) {
        // As a record: the keeper formats it, off this thread (kKeeper), or
        // append_record formats it here (the other paths). Under kKeeper it
        // is built in the ring itself, not built here and then copied there
        // (1 kHz: 16 frames a period).
        const std::uint8_t len = frame.len > kFdMaxLen ? static_cast<std::uint8_t>(kFdMaxLen) : frame.len;
        const std::size_t n = offsetof(CandumpRecord, data) + len;
        CandumpRecord local;
        void* in_ring = log_->record_space(&format_record, n);
        auto* r = static_cast<unsigned char*>(in_ring != nullptr ? in_ring : &local);
        CandumpRecord head;  // the fields before the name, then the name's bytes in place
        head.timestamp_us = timestamp_us;
        head.id = frame.id;
        head.len = len;
        head.flags = static_cast<std::uint8_t>((frame.extended ? 1u : 0u) | (frame.fd ? 2u : 0u) |
                                               (error_frame ? 4u : 0u));
        head.name_len = static_cast<std::uint8_t>(interface_name.size());
        head.pad = 0;
        std::memcpy(r, &head, offsetof(CandumpRecord, name));
        std::memcpy(r + offsetof(CandumpRecord, name), interface_name.data(), interface_name.size());
        std::memset(r + offsetof(CandumpRecord, name) + interface_name.size(), 0,
                    sizeof(CandumpRecord::name) - interface_name.size());
        std::memcpy(r + offsetof(CandumpRecord, data), frame.data.data(), len);
        ok = in_ring != nullptr || log_->append_record(&format_record, &local, n);
    } else {
        ok = log_->append(format_candump_line(LogEntry{timestamp_us, interface_name, frame, error_frame}) +
                          '\n');  // an unusually long interface name
    }
    if (ok) ++lines_;
    return ok;
}

bool CandumpWriter::flush() { return log_->commit(); }

bool CandumpWriter::sync() { return log_->sync(); }

LogReadResult read_candump_log(const std::string& path) {
    LogReadResult r;
    std::ifstream in(path);
    if (!in) {
        r.error = path + ": cannot open: " + std::strerror(errno);
        return r;
    }
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) {
            continue;
        }
        LogEntry e;
        std::string err;
        if (!parse_candump_line(line, e, err)) {
            r.error = path + ":" + std::to_string(n) + ": " + err;
            return r;
        }
        r.entries.push_back(std::move(e));
    }
    return r;
}

void LoggedTransport::count(const Frame& f) {
    const std::size_t n = f.len > kFdMaxLen ? kFdMaxLen : f.len;
    if (f.fd) {
        ++fd_by_len_[n];
    } else if (f.extended) {
        ++classic_ext_by_len_[n];
    } else {
        ++classic_by_len_[n];
    }
}

std::uint64_t LoggedTransport::fd_frames() const {
    std::uint64_t n = 0;
    for (const auto c : fd_by_len_) n += c;
    return n;
}

double LoggedTransport::wire_seconds(double nominal_bps, double data_bps) const {
    double s = 0;
    for (std::size_t len = 0; len <= kFdMaxLen; ++len) {
        const auto l = static_cast<std::uint8_t>(len);
        if (classic_by_len_[len] != 0 && len <= kClassicMaxLen) {
            s += static_cast<double>(classic_by_len_[len]) * classic_frame_bits(l, false, true) / nominal_bps;
        }
        if (classic_ext_by_len_[len] != 0 && len <= kClassicMaxLen) {
            s += static_cast<double>(classic_ext_by_len_[len]) * classic_frame_bits(l, true, true) / nominal_bps;
        }
        if (fd_by_len_[len] != 0) s += static_cast<double>(fd_by_len_[len]) * fd_frame_seconds(l, nominal_bps, data_bps);
    }
    return s;
}

void LoggedTransport::note(std::int64_t t_us, bool tx, const Frame& f, bool error_frame) {
    if (log_ == nullptr) return;
    log_ok_ = log_->write(t_us, inner_.name(), f, error_frame) && log_ok_;
    if (observer_ != nullptr) observer_->on_frame(t_us, tx, f, error_frame);
}

TransportStatus LoggedTransport::send(const Frame& frame) {
    const std::int64_t t = realtime_us();
    const TransportStatus st = inner_.send(frame);
    if (st == TransportStatus::kOk) {
        ++tx_;
        count(frame);
        note(t, true, frame, false);
    }
    return st;
}

TransportStatus LoggedTransport::receive(Frame& frame, RxMeta& meta, std::chrono::microseconds timeout) {
    const TransportStatus st = inner_.receive(frame, meta, timeout);
    const std::int64_t t = meta.timestamp_ns > 0 ? meta.timestamp_ns / 1000 : realtime_us();
    if (st == TransportStatus::kOk) {
        ++rx_;
        count(frame);
        note(t, false, frame, false);
    } else if (st == TransportStatus::kErrorFrame) {
        ++err_;
        Frame ef;
        ef.id = meta.error.raw_class;
        ef.len = 8;
        ef.data[6] = meta.error.tx_error_count;
        ef.data[7] = meta.error.rx_error_count;
        note(t, false, ef, true);
    }
    return st;
}

}  // namespace hilbench::can
