#pragma once
// A run's outputs: signals.csv (streamed, flushed every period),
// summary.json (written "incomplete" first, replaced at the end),
// junit.xml, and plots through gnuplot when it is installed.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hilbench/bench/runner.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/can_protocol/codec.hpp"

namespace hilbench::bench {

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
};

struct CheckOutcome {
    std::string name;
    bool passed = false;       // the check's own condition
    bool as_expected = false;  // passed == (expect == pass)
    double value = 0;
    double limit = 0;
    std::string unit;
    std::string detail;
};

class Report {
public:
    Report(const Scenario& s, const RunOptions& o);
    ~Report();
    void write_summary_incomplete();
    void add_row(const Row& r);
    void on_status(double t_s, std::uint8_t faults, std::uint16_t compute_us);
    // A sensor-set frame the encoder refused (e.g. a NaN sensor value): not sent.
    void on_unencodable(double t_s, int frame_index, can::CodecStatus why);
    // A CTRL_AUTOTUNE frame: state 0 running, 1 done, 2 failed.
    void on_autotune(double t_s, int state, double Kp, double delay_s, double period_s);
    RunResult finish(const std::string& early_stop_cause);
    void finish_incomplete(const RunResult& r);

    // Counters filled by the runner.
    std::uint64_t frames_tx = 0, frames_rx = 0, deadline_misses = 0, missing_answers = 0, late_frames = 0,
                  duplicates = 0;
    std::uint64_t foreign_rx = 0, foreign_sent = 0, error_frames = 0;
    std::uint64_t codec_errors[11] = {};
    int max_consecutive_lost = 0;
    std::vector<double> latency_us;
    double wall_s = 0;
    double fault_start_s = 1e300;
    struct Injected {
        std::uint64_t dropped, duplicated, corrupted, silenced, delayed, reordered;
    } injected{0, 0, 0, 0, 0, 0};

    std::uint64_t unencodable_frames = 0;
    std::vector<std::string> warnings;  // in summary.json and the verdict table
    std::vector<double> period_lateness_us;  // realtime: start of each period after its deadline
    std::vector<std::pair<std::string, std::string>> realtime_options;
    double first_unencodable_s = -1;

private:
    std::vector<CheckOutcome> evaluate() const;
    void write_autotune() const;
    struct Autotune {
        int state = -1;  // none seen
        double Kp = 0, delay_s = 0, period_s = 0, done_at_s = -1, failed_at_s = -1;
        std::uint64_t frames = 0;
    } autotune_;
    void write_summary(const std::string& verdict, int exit_code, const std::string& cause,
                       const std::vector<CheckOutcome>& checks) const;
    void write_junit(const std::vector<CheckOutcome>& checks, const std::string& cause) const;
    void write_plots();

    const Scenario& s_;
    const RunOptions& o_;
    std::FILE* csv_ = nullptr;
    std::vector<Row> rows_;
    double first_fault_status_s_ = -1;
    std::uint16_t max_compute_us_ = 0;
    std::vector<double> fault_times_;  // times of statuses that reported a problem
    std::string plots_note_;
};

}  // namespace hilbench::bench
