#pragma once
// Frame logs in candump's -L format, which can-utils' canplayer and
// python-can's log reader both read:
//   (1702566000.123456) vcan0 101#0E05E8033 0F83075
//   (seconds.microseconds) interface ID#DATA
// Standard IDs are 3 hex digits, extended IDs 8; CAN FD frames use
// ID##<flags>DATA with one hex digit of flags (bit 0 = BRS, bit 1 = ESI);
// error frames carry CAN_ERR_FLAG (0x20000000) in an 8-digit ID.
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hilbench/common/mapped_log.hpp"
#include "hilbench/can_protocol/frame.hpp"
#include "hilbench/can_protocol/transport.hpp"

namespace hilbench::can {

inline constexpr std::uint32_t kCanErrFlag = 0x20000000u;

struct LogEntry {
    std::int64_t timestamp_us = 0;  // since the epoch
    std::string interface_name;
    Frame frame;
    bool error_frame = false;  // frame.id then holds the error class bits
};

// Formats one line (without the newline).
std::string format_candump_line(const LogEntry& e);
// The same into out (no terminator, no newline); its length, or 0 when cap is too small.
std::size_t format_candump_line(const LogEntry& e, char* out, std::size_t cap);

// Parses one line; on failure returns false and says what was expected.
bool parse_candump_line(const std::string& line, LogEntry& out, std::string& error);

class CandumpWriter {
public:
    // Creates the file; refuses to overwrite an existing one unless asked.
    static std::unique_ptr<CandumpWriter> create(const std::string& path, bool overwrite, std::string& error);
    ~CandumpWriter();
    CandumpWriter(const CandumpWriter&) = delete;
    CandumpWriter& operator=(const CandumpWriter&) = delete;

    bool write(const LogEntry& e);
    // The same line from its parts, with no LogEntry to build (the bench's
    // transports log every frame through this).
    bool write(std::int64_t timestamp_us, const std::string& interface_name, const Frame& frame,
               bool error_frame = false);
    // Commits the lines written so far: they are the log's even if the
    // process is killed next (mapped_log.hpp: a memory store, no system call,
    // unless the log is on the write(2) path). The bench calls this once per
    // control period, so a killed process loses at most that period.
    bool flush();
    // Commits, and returns once the file holds every line committed (the
    // keeper formats them: mapped_log.hpp), for reading the log mid-run.
    bool sync();
    [[nodiscard]] std::uint64_t lines() const { return lines_; }
    [[nodiscard]] mapped_log::Io io() const { return log_->io(); }

private:
    explicit CandumpWriter(std::unique_ptr<mapped_log::Log> log) : log_(std::move(log)) {}
    std::unique_ptr<mapped_log::Log> log_;
    std::uint64_t lines_ = 0;
};

// Reads a whole log. Malformed lines are reported with their line number.
struct LogReadResult {
    std::vector<LogEntry> entries;
    std::string error;  // empty on success; "path:line: ..." otherwise
};
LogReadResult read_candump_log(const std::string& path);

// Sees every line the log gets, as it gets it (the bench's signals.mcap
// keeps the same frames on its /can channel).
class FrameObserver {
public:
    virtual ~FrameObserver() = default;
    virtual void on_frame(std::int64_t timestamp_us, bool tx, const Frame& frame, bool error_frame) = 0;
};

// A transport decorator: every frame sent or received goes to the log, and
// the counts of each are kept for the run summary.
class LoggedTransport final : public Transport {
public:
    LoggedTransport(Transport& inner, CandumpWriter& log) : inner_(inner), log_(&log) {}
    // No log: the frames are counted only (a run whose bus.log is not kept).
    LoggedTransport(Transport& inner, CandumpWriter* log) : inner_(inner), log_(log) {}
    TransportStatus send(const Frame& frame) override;
    TransportStatus receive(Frame& frame, RxMeta& meta, std::chrono::microseconds timeout) override;
    [[nodiscard]] const std::string& last_error() const override { return inner_.last_error(); }
    [[nodiscard]] const std::string& name() const override { return inner_.name(); }
    [[nodiscard]] bool frame_waiting() const override { return inner_.frame_waiting(); }
    [[nodiscard]] std::uint64_t frames_tx() const { return tx_; }
    [[nodiscard]] std::uint64_t frames_rx() const { return rx_; }
    [[nodiscard]] std::uint64_t error_frames() const { return err_; }
    [[nodiscard]] bool log_ok() const { return log_ok_; }
    // Time on the wire of every frame sent and received, seconds, at these
    // bit rates (data_bps: the CAN FD data phase, bit-rate switching), with
    // worst-case bit stuffing (bus_load.hpp). The bus load of a run is this
    // over the simulated time.
    [[nodiscard]] double wire_seconds(double nominal_bps, double data_bps) const;
    [[nodiscard]] std::uint64_t fd_frames() const;
    // Told of every frame logged (with a log), or none (nullptr).
    void set_observer(FrameObserver* o) { observer_ = o; }

private:
    void count(const Frame& f);
    void note(std::int64_t t_us, bool tx, const Frame& f, bool error_frame);
    Transport& inner_;
    CandumpWriter* log_;
    FrameObserver* observer_ = nullptr;
    std::uint64_t tx_ = 0, rx_ = 0, err_ = 0;
    std::array<std::uint64_t, kFdMaxLen + 1> classic_by_len_{}, classic_ext_by_len_{}, fd_by_len_{};
    bool log_ok_ = true;
};

// CLOCK_REALTIME in microseconds, the clock candump stamps with.
std::int64_t realtime_us();

}  // namespace hilbench::can
