#pragma once
// What one run measured: a row per control period and the counters the
// loop kept. The checks (checks.hpp) and the writers (summary.hpp,
// signals_csv.hpp, junit.hpp) read it; nothing in here does I/O.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/common/quantiles.hpp"

namespace hilbench::bench {

// One control period as signals.csv records it. Degrees here: this is the
// report surface.
struct Row {
    double t_s = 0;
    double ref_deg[3] = {0, 0, 0};    // roll, pitch (deg), yaw rate (deg/s)
    double rate_ref_dps[2] = {0, 0};  // p*, q* (deg/s), control: rate only
    double euler_deg[3] = {0, 0, 0};
    double rate_dps[3] = {0, 0, 0};
    double motor[6] = {0, 0, 0, 0, 0, 0};
    double rotor_radps[6] = {0, 0, 0, 0, 0, 0};
    double dist_Nm[3] = {0, 0, 0};
    double dhat_Nm[3] = {0, 0, 0};
    bool answered = false;
    std::uint8_t faults = 0;
    // The mixer's working band this period (ESC units): base throttle -+
    // u_max / thrust_per_esc, within the ESC range. Not in signals.csv.
    double band_lo = 0, band_hi = 1;
};

// A motor command at the mixer's band edge: within this of lo or hi.
inline constexpr double kBandEdgeTolerance = 1e-3;  // ESC units; the frames resolve 2e-5
inline bool at_band_edge(double cmd, const Row& r) {
    return std::abs(cmd - r.band_lo) <= kBandEdgeTolerance || std::abs(cmd - r.band_hi) <= kBandEdgeTolerance;
}

// Motor chatter over consecutive rows: the squared period-to-period command
// changes, and the samples at the mixer band's edges. One definition for the
// whole-run metrics (RowStats: motor_ripple_rms, motor_band_edge_fraction)
// and the windowed checks of the same names.
struct MotorChatter {
    double sq_change[6] = {0, 0, 0, 0, 0, 0};  // per motor, ESC units^2
    std::uint64_t changes = 0;                 // consecutive row pairs counted
    std::uint64_t rows = 0;
    std::uint64_t edge_samples = 0;  // motor samples at a band edge, of 6 * rows
    double prev[6] = {0, 0, 0, 0, 0, 0};
    bool have_prev = false;
    void add(const Row& r) {
        if (have_prev) {
            for (int i = 0; i < 6; ++i) sq_change[i] += (r.motor[i] - prev[i]) * (r.motor[i] - prev[i]);
            ++changes;
        }
        for (int i = 0; i < 6; ++i) {
            prev[i] = r.motor[i];
            if (at_band_edge(r.motor[i], r)) ++edge_samples;
        }
        ++rows;
        have_prev = true;
    }
    // The next row does not follow the last one added (a window's gap): no
    // change is counted across it.
    void interrupt() { have_prev = false; }
    // RMS change of motor i, and of all six together.
    [[nodiscard]] double ripple_rms(int i) const {
        return changes > 0 ? std::sqrt(sq_change[i] / static_cast<double>(changes)) : 0.0;
    }
    [[nodiscard]] double ripple_rms() const {
        double all = 0;
        for (double v : sq_change) all += v;
        return changes > 0 ? std::sqrt(all / (6.0 * static_cast<double>(changes))) : 0.0;
    }
    [[nodiscard]] double edge_fraction() const {
        return rows > 0 ? static_cast<double>(edge_samples) / (6.0 * static_cast<double>(rows)) : 0.0;
    }
};

// An attitude error wrapped into [-180, 180] deg before any metric: a vehicle
// that tumbled once is 360 deg from where it started, not 360 deg wrong.
inline double wrap_error_deg(double e) { return std::remainder(e, 360.0); }

// Frames the receive path rejected, by the codec's stable error code.
inline constexpr std::size_t kCodecStatusCount = 11;
struct CodecErrorCounts {
    std::array<std::uint64_t, kCodecStatusCount> by_code{};
    void count(can::CodecStatus s) { ++by_code[static_cast<std::size_t>(s)]; }
    [[nodiscard]] std::uint64_t of(can::CodecStatus s) const { return by_code[static_cast<std::size_t>(s)]; }
};

// What the fault injector did to the bus.
struct InjectedCounts {
    std::uint64_t dropped = 0, duplicated = 0, corrupted = 0, silenced = 0, delayed = 0, reordered = 0;
};

// The relay identification as the controller reported it (CTRL_AUTOTUNE).
struct AutotuneRecord {
    int state = -1;  // -1 none seen; then can::AutotuneState
    double Kp = 0, delay_s = 0, period_s = 0, done_at_s = -1, failed_at_s = -1;
    std::uint64_t frames = 0;
    void on_report(double t_s, const can::AutotuneReport& r);
};

// Whole-run figures of the rows, accumulated as they stream (signals.csv
// holds the rows themselves; nothing keeps them in memory).
struct RowStats {
    std::uint64_t cycles = 0;
    double last_t_s = 0;
    // The tracking MSEs cover rows with t in [mse_t0_s, mse_t1_s] (the
    // scenario's metrics_window_s; the whole run by default).
    double mse_t0_s = 0, mse_t1_s = 1e300;
    std::uint64_t mse_rows = 0;
    double sq_err_deg2[2] = {0, 0};    // roll, pitch (wrapped to +-180 deg)
    double sq_err_dps2[3] = {0, 0, 0};  // p, q against p*, q*; r against the yaw-rate reference
    double max_motor = 0;
    MotorChatter chatter;  // every row: the cycles - 1 changes between consecutive rows
    double band_lo = 0, band_hi = 1;  // of the latest row
    void add(const Row& r) {
        chatter.add(r);
        band_lo = r.band_lo;
        band_hi = r.band_hi;
        ++cycles;
        last_t_s = r.t_s;
        for (double m : r.motor) max_motor = std::max(max_motor, m);
        if (r.t_s < mse_t0_s || r.t_s > mse_t1_s) return;
        ++mse_rows;
        for (int a = 0; a < 2; ++a) {
            const double e = wrap_error_deg(r.euler_deg[a] - r.ref_deg[a]);
            sq_err_deg2[a] += e * e;
        }
        const double d[3] = {r.rate_dps[0] - r.rate_ref_dps[0], r.rate_dps[1] - r.rate_ref_dps[1],
                             r.rate_dps[2] - r.ref_deg[2]};
        for (int a = 0; a < 3; ++a) sq_err_dps2[a] += d[a] * d[a];
    }
};

// Sensor-to-command latency histogram of the summary: bin upper edges, us.
inline constexpr double kLatencyEdgesUs[] = {50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000,
                                             std::numeric_limits<double>::infinity()};
inline constexpr std::size_t kLatencyBins = std::size(kLatencyEdgesUs);

// What one run measured, in memory that does not grow with its length.
struct RunRecord {
    // Mean of the compute times the controller reported in STATUS, us (0
    // when none): summary.json's controller_compute_us_mean and the
    // emulated board's figure in the link block.
    [[nodiscard]] double compute_us_mean() const {
        return compute_reports > 0 ? static_cast<double>(compute_us_sum) / static_cast<double>(compute_reports) : 0.0;
    }
    // Frames' time on the wire over the simulated time, percent (worst-case
    // stuffing; set at the end of the run: summary.json protocol block).
    double bus_load_percent = 0;
    RowStats rows;

    // Loop counters.
    std::uint64_t frames_tx = 0, frames_rx = 0;
    std::uint64_t deadline_misses = 0;  // lockstep: unanswered steps; realtime: bench overruns
    std::uint64_t missing_answers = 0;  // steps without both motor frames
    std::uint64_t late_frames = 0;      // answers to an earlier step
    std::uint64_t late_answers = 0;     // whole answers (both motor frames and STATUS) that came after their step, latency measured
    std::uint64_t duplicates = 0;       // a second answer to one step
    std::uint64_t controller_restarts = 0;  // boot announcements seen during the run
    std::uint64_t replayed_frames = 0;      // pure lockstep: bench frames sent again to a restarted controller
    std::uint64_t replay_mismatches = 0;    // its answers that differed from the logged ones
    std::uint64_t foreign_rx = 0, foreign_sent = 0, error_frames = 0;
    std::uint64_t unencodable_frames = 0;
    double first_unencodable_s = -1;
    CodecErrorCounts codec_errors;
    InjectedCounts injected;
    int max_consecutive_lost = 0;

    // Sensor set sent to last motor frame, per answer that arrived (on time,
    // or late and identified by its STATUS step echo): percentiles to 1 %
    // (stats::StreamingQuantiles) and the exact coarse histogram. Late
    // answers are in it so that a slow controller cannot look fast by
    // having its slow answers left out.
    stats::StreamingQuantiles latency_us;
    std::array<std::uint64_t, kLatencyBins> latency_bins{};
    stats::StreamingQuantiles period_lateness_us;  // realtime: start of each period after its deadline
    void add_latency(double us) {
        latency_us.add(us);
        std::size_t b = 0;
        while (us > kLatencyEdgesUs[b]) ++b;
        ++latency_bins[b];
    }

    // STATUS frames: the largest reported compute time, and the first time
    // a detection flag was up at or after the first injected fault.
    std::uint16_t max_compute_us = 0;
    std::uint64_t compute_us_sum = 0, compute_reports = 0;  // STATUS ST_ComputeTime, for the mean
    double first_fault_status_s = -1;
    AutotuneRecord autotune;

    // First injected CAN or sensor fault: known from the scenario before the
    // run starts (infinity without one).
    double fault_start_s = std::numeric_limits<double>::infinity();
    double wall_s = 0;
    std::int64_t max_rss_kB = 0;  // peak RSS of the bench process at the end (getrusage)
    std::vector<std::string> warnings;
    std::vector<std::pair<std::string, std::string>> realtime_options;  // what was asked, and what happened

    // Only STATUS flags that signal a detected problem (not output saturation).
    static constexpr std::uint8_t kDetectionFlags = 0x3F;
    void on_status(double t_s, const can::Status& s) {
        max_compute_us = std::max(max_compute_us, s.compute_time_us);
        if (!can::is_boot_announcement(s)) {
            compute_us_sum += s.compute_time_us;
            ++compute_reports;
        }
        if ((s.faults & kDetectionFlags) != 0 && first_fault_status_s < 0 && t_s + 1e-9 >= fault_start_s) {
            first_fault_status_s = t_s;
        }
    }
    void on_unencodable(double t_s) {
        if (unencodable_frames++ == 0) first_unencodable_s = t_s;
    }
};

inline void AutotuneRecord::on_report(double t_s, const can::AutotuneReport& r) {
    ++frames;
    state = static_cast<int>(r.state);
    if (r.state == can::AutotuneState::kDone && done_at_s < 0) {
        done_at_s = t_s;
        Kp = r.Kp;
        delay_s = r.delay_s;
        period_s = r.period_s;
    }
    if (r.state == can::AutotuneState::kFailed && failed_at_s < 0) failed_at_s = t_s;
}

}  // namespace hilbench::bench
