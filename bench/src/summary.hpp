#pragma once
// summary.json, typed: the one writer and the one reader. The run writes it
// (incomplete first, replaced at the end); the verdict table, sweeps and
// perf read it back through read_summary, never by string keys of their own.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "checks.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

struct Percentiles {
    double p50 = 0, p99 = 0, p999 = 0, max = 0;
};

struct HistogramBin {
    double le_us = 0;  // upper edge; infinity for the last bin
    std::uint64_t count = 0;
};

struct AutotuneSummary {
    std::string state;  // running | done | failed
    double Kp = 0, delay_s = 0, period_s = 0, done_at_s = -1;
};

struct InjectedFaultSummary {
    std::string kind;  // plant fault kind, or can_<kind>
    double start_s = 0;
    std::optional<double> end_s;
    std::optional<std::string> direction;  // CAN faults
};

struct Metrics {
    double mse_roll_deg2 = 0, mse_pitch_deg2 = 0, mse_attitude_deg2 = 0;
    double mse_roll_rate_dps2 = 0, mse_pitch_rate_dps2 = 0, mse_yaw_rate_dps2 = 0;
    double max_motor_cmd = 0;
    double motor_cmd_limit = 1.0;
    // Motor chatter: RMS of the period-to-period command change,
    // all motors and per motor (ESC units), and the fraction of motor samples
    // at the mixer's band edges.
    double motor_ripple_rms = 0;
    std::array<double, 6> motor_ripple_rms_per_motor{};
    double motor_band_edge_fraction = 0;
    double motor_band_lo = 0, motor_band_hi = 1;
    std::uint64_t cycles = 0;
    std::uint64_t deadline_misses = 0, missing_answers = 0;
    std::uint64_t frames_tx = 0, frames_rx = 0;
    CodecErrorCounts codec_errors;
    std::uint64_t lost_frames = 0, late_frames = 0, late_answers = 0, duplicate_frames = 0;
    std::uint64_t controller_restarts = 0, replayed_frames = 0, replay_mismatches = 0;
    std::uint64_t foreign_frames_sent = 0, foreign_frames_rx = 0, error_frames = 0;
    int max_consecutive_lost = 0;
    InjectedCounts injected;
    std::optional<Percentiles> period_lateness_us;                    // realtime runs
    std::vector<std::pair<std::string, std::string>> realtime_options;  // realtime runs
    Percentiles latency_us;
    std::vector<HistogramBin> latency_histogram;
    std::uint16_t controller_compute_us_max = 0;
    double controller_compute_us_mean = 0;  // over every STATUS answer
    std::uint64_t unencodable_frames = 0;
    std::optional<double> first_unencodable_s;
    std::optional<AutotuneSummary> autotune;
    double sim_s = 0, wall_s = 0, realtime_factor = 0;
    std::int64_t max_rss_kB = 0;  // the bench process's peak resident memory (getrusage), kB
};

struct Summary {
    std::string scenario, scenario_file;
    std::string verdict = "incomplete";  // pass | fail | incomplete
    int exit_code = -1;
    std::string cause;
    std::string mode;       // lockstep | realtime
    std::string interface;  // as given to --iface
    std::string controller_kind, controller_gains, controller_process;
    std::vector<InjectedFaultSummary> injected_faults;
    std::vector<CheckOutcome> checks;
    bool has_metrics = false;  // false only when read from a file without them
    Metrics metrics;
    std::vector<std::string> warnings;
    std::string plots_note;
    // The CAN link as the kernel describes it at the start and the end of the
    // run (kind, driver, controller state, error counters), the bench
    // socket's TX-queue waits, and for --controller firmware the emulated
    // board and its compute time in instructions. Written as built.
    nlohmann::json link = nlohmann::json::object();
    // The plant's integrator and what it cost: path, tolerances, CVODE
    // steps, right-hand-side evaluations, error-test failures and restarts
    // (totals and per period). Written as built.
    nlohmann::json plant_solver = nlohmann::json::object();
    // The protocol on the bus and the load it made: classic or fd, frames per
    // period, the bit rates it is computed at, the frames' time on the wire
    // (worst-case stuffing, every frame sent and received, foreign ones
    // included) and that as a fraction of the simulated time. Written as built.
    nlohmann::json protocol = nlohmann::json::object();
};

// summary.json's content (what write_summary writes).
nlohmann::json to_json(const Summary& s);

// The metrics of a record (whole-run MSEs, percentiles, histogram).
Metrics summarise(const RunRecord& r);

// Atomic replace, so a reader never sees half a summary. False on an I/O error.
bool write_summary(const std::string& path, const Summary& s);
// nullopt when the file is missing or is not a summary.
std::optional<Summary> read_summary(const std::string& path);

// The JSON forms summary.json uses, for reports built from a summary (perf).
nlohmann::json to_json(const Percentiles& p);
nlohmann::json to_json(const std::vector<HistogramBin>& h);
nlohmann::json to_json(const std::vector<std::pair<std::string, std::string>>& options);

// Writes text to path through path.tmp and rename (atomic replace).
bool write_file_atomic(const std::string& path, const std::string& text);

}  // namespace hilbench::bench
