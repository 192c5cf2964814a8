#include "run/replay.hpp"

#include <fstream>

#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/can_protocol/codec.hpp"

namespace hilbench::bench {
namespace {

using SteadyClock = std::chrono::steady_clock;

bool in_group(const can::Frame& f, std::uint32_t base) { return !f.extended && (f.id & can::kIdGroupMask) == base; }

bool is_boot(const can::Frame& f) {
    can::Status s;
    std::uint8_t c = 0;
    return can::decode(f, s, c) == can::CodecStatus::kOk && can::is_boot_announcement(s);
}

// Waits for the controller's next frame and compares it with the logged one.
// Error frames and foreign frames are not answers and are passed over.
void await_answer(const can::Frame& logged, can::Transport& raw, std::chrono::microseconds timeout, ReplayResult& r) {
    const auto until = SteadyClock::now() + timeout;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - SteadyClock::now());
        if (left.count() <= 0) {
            r.silent = true;
            return;
        }
        can::Frame f;
        can::RxMeta m;
        const can::TransportStatus st = raw.receive(f, m, left);
        if (st == can::TransportStatus::kTimeout) continue;
        if (st == can::TransportStatus::kErrorFrame) continue;
        if (st != can::TransportStatus::kOk) {
            r.error = "receive failed on " + raw.name() + ": " + raw.last_error();
            return;
        }
        if (!in_group(f, can::kControllerIdBase)) continue;
        if (is_boot(f)) {
            r.rebooted = true;
            return;
        }
        (f == logged ? r.answers_matched : r.answers_differed)++;
        return;
    }
}

}  // namespace

ReplayResult replay_history(const std::string& log_path, std::uint64_t lines, can::Transport& raw,
                            std::chrono::microseconds answer_timeout) {
    ReplayResult r;
    std::ifstream in(log_path);
    if (!in) {
        r.error = "cannot open " + log_path + " to replay it";
        return r;
    }
    std::string line, why;
    for (std::uint64_t n = 1; n <= lines; ++n) {
        if (!std::getline(in, line)) {
            r.error = log_path + ": " + std::to_string(n - 1) + " lines, but the run had committed " + std::to_string(lines);
            return r;
        }
        can::LogEntry e;
        if (!can::parse_candump_line(line, e, why)) {
            r.error = log_path + ":" + std::to_string(n) + ": " + why;
            return r;
        }
        if (e.error_frame) continue;
        if (in_group(e.frame, can::kBenchIdBase)) {
            // What the controller's kernel filter admits: exactly what it saw.
            if (raw.send(e.frame) != can::TransportStatus::kOk) {
                r.error = "send failed on " + raw.name() + ": " + raw.last_error();
                return r;
            }
            ++r.frames_sent;
        } else if (in_group(e.frame, can::kControllerIdBase) && !is_boot(e.frame)) {
            await_answer(e.frame, raw, answer_timeout, r);
            if (r.silent || r.rebooted || !r.error.empty()) return r;
        }
    }
    return r;
}

}  // namespace hilbench::bench
