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

#include "report/checks.hpp"
#include "report/statistics.hpp"
#include "fields.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

struct Percentiles {
    double p50 = 0, p99 = 0, p999 = 0, max = 0;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"p50", "us", "median"}, s.p50);
        v(Field{"p99", "us", "99th percentile"}, s.p99);
        v(Field{"p999", "us", "99.9th percentile"}, s.p999);
        v(Field{"max", "us", "largest"}, s.max);
    }
};

struct HistogramBin {
    double le_us = 0;  // upper edge; infinity for the last bin
    std::uint64_t count = 0;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"le_us", "us", "upper edge of the bin (\"inf\" for the last)", fields::kInfAsString}, s.le_us);
        v(Field{"count", "answers", "answers with a latency in the bin"}, s.count);
    }
};

struct AutotuneSummary {
    std::string state;  // running | done | failed
    double Kp = 0, delay_s = 0, period_s = 0, done_at_s = -1;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"state", "", "the relay identification's last state: running, done or failed"}, s.state);
        v(Field{"Kp", "1/s", "identified gain of G(s) = Kp e^(-ds)/s (eqs. 19-22)"}, s.Kp);
        v(Field{"delay_s", "s", "identified delay d"}, s.delay_s);
        v(Field{"period_s", "s", "limit-cycle period"}, s.period_s);
        v(Field{"done_at_s", "s", "simulated time the identification finished (-1: not done)"}, s.done_at_s);
    }
};

struct InjectedFaultSummary {
    std::string kind;  // plant fault kind, or can_<kind>
    double start_s = 0;
    std::optional<double> end_s;
    std::optional<std::string> direction;  // CAN faults

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"kind", "", "the plant fault's kind, or can_<kind> for a bus fault"}, s.kind);
        v(Field{"start_s", "s", "simulated time the fault starts"}, s.start_s);
        v(Field{"end_s", "s", "simulated time it ends (absent: to the end)"}, s.end_s);
        v(Field{"direction", "", "the frames a bus fault acts on"}, s.direction);
    }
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
    std::vector<double> motor_ripple_rms_per_motor;  // one per rotor
    double motor_band_edge_fraction = 0;
    std::array<double, 2> motor_band{0, 1};  // lo, hi (ESC units) of the last period
    std::uint64_t cycles = 0;
    std::uint64_t deadline_misses = 0, missing_answers = 0;
    std::uint64_t frames_tx = 0, frames_rx = 0;
    std::uint64_t crc_errors = 0;  // codec_errors' kBadCrc, for readers of the file
    CodecErrorCounts codec_errors;
    std::uint64_t lost_frames = 0, late_frames = 0, late_answers = 0, duplicate_frames = 0;
    std::uint64_t controller_restarts = 0, replayed_frames = 0, replay_mismatches = 0;
    std::uint64_t foreign_frames_sent = 0, foreign_frames_rx = 0, error_frames = 0;
    int max_consecutive_lost = 0;
    InjectedCounts injected;
    std::optional<Percentiles> period_lateness_us;  // realtime runs
    fields::StringPairs realtime_options;           // realtime runs
    Percentiles latency_us;
    std::vector<HistogramBin> latency_histogram;
    std::uint16_t controller_compute_us_max = 0;
    double controller_compute_us_mean = 0;  // over every STATUS answer
    std::uint64_t unencodable_frames = 0;
    std::optional<double> first_unencodable_s;
    std::optional<AutotuneSummary> autotune;
    double sim_s = 0, wall_s = 0, realtime_factor = 0;
    std::int64_t max_rss_kB = 0;  // the bench process's peak resident memory (getrusage), kB

    // Flags of a field: a column of sweep.csv; measures the machine.
    static constexpr unsigned kColumn = 1U << 8;
    static constexpr unsigned kMachine = fields::kMachine;
    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"mse_deg2/roll", "deg^2", "roll tracking MSE over the metrics window", kColumn, "mse_roll_deg2"}, s.mse_roll_deg2);
        v(Field{"mse_deg2/pitch", "deg^2", "pitch tracking MSE over the metrics window", kColumn, "mse_pitch_deg2"},
          s.mse_pitch_deg2);
        v(Field{"mse_deg2/attitude", "deg^2", "mean of the roll and pitch MSEs", kColumn, "mse_attitude_deg2"},
          s.mse_attitude_deg2);
        v(Field{"mse_rate_dps2/roll_rate", "(deg/s)^2", "roll-rate MSE against p* (rate control) or 0"},
          s.mse_roll_rate_dps2);
        v(Field{"mse_rate_dps2/pitch_rate", "(deg/s)^2", "pitch-rate MSE against q* (rate control) or 0"},
          s.mse_pitch_rate_dps2);
        v(Field{"mse_rate_dps2/yaw_rate", "(deg/s)^2", "yaw-rate MSE against the yaw-rate reference"},
          s.mse_yaw_rate_dps2);
        v(Field{"max_motor_cmd", "ESC units", "largest motor command of the run", kColumn}, s.max_motor_cmd);
        v(Field{"motor_cmd_limit", "ESC units", "the ESC range's upper end"}, s.motor_cmd_limit);
        v(Field{"motor_ripple_rms", "ESC units", "RMS period-to-period command change, all motors", kColumn},
          s.motor_ripple_rms);
        v(Field{"motor_ripple_rms_per_motor", "ESC units", "the same per motor", fields::kPerRotor},
          s.motor_ripple_rms_per_motor);
        v(Field{"motor_band_edge_fraction", "1", "fraction of motor samples at the mixer band's edges", kColumn},
          s.motor_band_edge_fraction);
        v(Field{"motor_band", "ESC units", "the mixer's working band [lo, hi] of the last period"}, s.motor_band);
        v(Field{"cycles", "periods", "control periods recorded", kColumn}, s.cycles);
        v(Field{"deadline_misses", "periods", "lockstep: unanswered steps; realtime: bench overruns", kColumn},
          s.deadline_misses);
        v(Field{"missing_answers", "periods", "steps without both motor frames"}, s.missing_answers);
        v(Field{"frames_tx", "frames", "frames the bench sent"}, s.frames_tx);
        v(Field{"frames_rx", "frames", "frames the bench received"}, s.frames_rx);
        v(Field{"crc_errors", "frames", "received frames with a bad E2E CRC"}, s.crc_errors);
        v(Field{"codec_errors", "frames", "received frames refused, by the codec's stable error code"},
          s.codec_errors.by_code);
        v(Field{"lost_frames", "frames", "frames dropped or silenced by an injected fault", kColumn}, s.lost_frames);
        v(Field{"late_frames", "frames", "answers to an earlier step"}, s.late_frames);
        v(Field{"late_answers", "answers", "whole answers that came after their step", kMachine}, s.late_answers);
        v(Field{"duplicate_frames", "frames", "second answers to one step"}, s.duplicate_frames);
        v(Field{"controller_restarts", "1", "boot announcements seen during the run"}, s.controller_restarts);
        v(Field{"replayed_frames", "frames", "bench frames sent again to a restarted controller"}, s.replayed_frames);
        v(Field{"replay_mismatches", "frames", "replayed answers that differed from the logged ones"},
          s.replay_mismatches);
        v(Field{"foreign_frames_sent", "frames", "frames of no protocol the fault injector put on the bus"},
          s.foreign_frames_sent);
        v(Field{"foreign_frames_rx", "frames", "received frames of no protocol"}, s.foreign_frames_rx);
        v(Field{"error_frames", "frames", "CAN error frames read"}, s.error_frames);
        v(Field{"max_consecutive_lost", "periods", "longest run of periods without an answer"}, s.max_consecutive_lost);
        v(Field{"injected", "", "what the fault injector did to the bus"}, s.injected);
        v(Field{"period_lateness_us", "us", "realtime: start of each period after its deadline", kMachine},
          s.period_lateness_us);
        v(Field{"realtime_options", "", "realtime: each option asked for, and what happened",
                kMachine | fields::kOmitEmpty},
          s.realtime_options);
        v(Field{"latency_us", "us", "sensor set sent to last motor frame, per answer", kMachine}, s.latency_us);
        v(Field{"latency_histogram", "", "the same as an exact coarse histogram", kMachine}, s.latency_histogram);
        v(Field{"controller_compute_us_max", "us", "largest compute time the controller reported", kMachine},
          s.controller_compute_us_max);
        v(Field{"controller_compute_us_mean", "us", "mean compute time over every STATUS answer"},
          s.controller_compute_us_mean);
        v(Field{"unencodable_frames", "frames", "bench frames whose values did not fit the frame"},
          s.unencodable_frames);
        v(Field{"first_unencodable_s", "s", "simulated time of the first of them"}, s.first_unencodable_s);
        v(Field{"autotune", "", "the relay identification as the controller reported it"}, s.autotune);
        v(Field{"sim_s", "s", "simulated time"}, s.sim_s);
        v(Field{"wall_s", "s", "wall time of the run", kColumn | kMachine}, s.wall_s);
        v(Field{"realtime_factor", "1", "simulated over wall time", kMachine}, s.realtime_factor);
        v(Field{"max_rss_kB", "kB", "peak resident memory of the bench process", kMachine}, s.max_rss_kB);
    }
};

struct Summary {
    std::string scenario, scenario_file;
    std::string verdict = "incomplete";  // pass | fail | incomplete
    int exit_code = -1;
    std::string cause;
    std::string mode;       // lockstep | realtime
    std::string interface;  // as given to --iface
    std::string controller_kind, controller_gains, controller_process;
    std::string airframe_frame;  // the vehicle's named frame, or "custom" for an explicit rotor list
    int airframe_rotors = 0;
    std::vector<std::array<double, 3>> airframe_positions_B_m;  // each rotor's hub in B (FRD), m
    std::vector<int> airframe_spins;                            // +1 counter-clockwise seen from above, -1 clockwise
    std::vector<InjectedFaultSummary> injected_faults;
    std::vector<CheckOutcome> checks;
    std::optional<Metrics> metrics;  // absent only when read from a file without them
    std::vector<std::string> warnings;
    std::string plots_note;
    std::optional<LinkSummary> link;
    std::optional<PlantSolverSummary> plant_solver;
    std::optional<TelemetrySummary> telemetry;
    std::optional<ProtocolSummary> protocol;
    std::optional<StatisticsSummary> statistics;  // a statistical run

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"scenario", "", "the scenario's name"}, s.scenario);
        v(Field{"scenario_file", "", "the scenario file, absolute"}, s.scenario_file);
        v(Field{"verdict", "", "pass, fail, undecided (a statistical run) or incomplete"}, s.verdict);
        v(Field{"exit_code", "", "the bench's exit code (-1 while the run is in progress)"}, s.exit_code);
        v(Field{"cause", "", "why the verdict is not pass"}, s.cause);
        v(Field{"mode", "", "lockstep or realtime"}, s.mode);
        v(Field{"interface", "", "the interface given to --iface"}, s.interface);
        v(Field{"controller/kind", "", "the controller kind"}, s.controller_kind);
        v(Field{"controller/gains", "", "the gains file"}, s.controller_gains);
        v(Field{"airframe/frame", "", "the vehicle's named frame (common/airframe.hpp), or custom for an explicit rotor list"},
          s.airframe_frame);
        v(Field{"airframe/rotors", "", "the airframe's rotor count (signals.csv has a motor and a rotor column each)"},
          s.airframe_rotors);
        v(Field{"airframe/positions_B_m", "m", "each rotor's hub in the body frame (FRD: x forward, y right, z down)",
                fields::kOmitEmpty},
          s.airframe_positions_B_m);
        v(Field{"airframe/spins", "", "each rotor's spin: 1 counter-clockwise seen from above, -1 clockwise", fields::kOmitEmpty},
          s.airframe_spins);
        v(Field{"controller/process", "", "how the controller ran: spawn, external, in-process, ..."},
          s.controller_process);
        v(Field{"injected_faults", "", "every fault the scenario injects"}, s.injected_faults);
        v(Field{"checks", "", "every check and its outcome"}, s.checks);
        v(Field{"metrics", "", "whole-run figures"}, s.metrics);
        v(Field{"warnings", "", "what the run noticed that is not a check", fields::kOmitEmpty}, s.warnings);
        v(Field{"plots_note", "", "why plots are missing, when they are", fields::kOmitEmpty}, s.plots_note);
        v(Field{"link", "", "what carried the run"}, s.link);
        v(Field{"plant_solver", "", "the plant's integrator and what it cost"}, s.plant_solver);
        v(Field{"telemetry", "", "signals.mcap and the live stream: what they carried, dropped and refused"},
          s.telemetry);
        v(Field{"protocol", "", "the protocol on the bus and the load it made"}, s.protocol);
        v(Field{"statistics", "", "a statistical run: the seeds flown and each check's decision over them"},
          s.statistics);
    }
};

// The verdict table's metric lines, from the field table (fields::format_fields).
inline constexpr const char* kVerdictMetricLines[] = {
    "MSE roll/pitch/attitude: {mse_roll_deg2:.4f} / {mse_pitch_deg2:.4f} / {mse_attitude_deg2:.4f} deg^2; max motor "
    "{max_motor_cmd:.3f}; {cycles:d} cycles, {deadline_misses:d} deadline misses",
    "motor ripple (RMS period-to-period change) {motor_ripple_rms:.4f} ESC units; {motor_band_edge_fraction:.1f%} % of "
    "motor samples at the band's edges [{motor_band.0:.3f}, {motor_band.1:.3f}]",
    "frames tx/rx {frames_tx:d}/{frames_rx:d}; latency p50/p99/max {latency_us.p50:.0f}/{latency_us.p99:.0f}/"
    "{latency_us.max:.0f} us; {sim_s:.1f} s simulated in {wall_s:.1f} s ({realtime_factor:.1f}x)",
};

// The metric columns of sweep.csv: f(name, value) for each number field of
// the table marked kColumn, in the table's order (header and rows alike).
template <class F>
void for_each_column(const Metrics& m, F&& f) {
    Metrics::fields(m, [&f](const fields::Field& field, const auto& v) {
        if constexpr (std::is_arithmetic_v<std::remove_cvref_t<decltype(v)>>) {
            if ((field.flags & Metrics::kColumn) != 0) f(field.flat_name(), static_cast<double>(v));
        }
    });
}

// What every summary starts with: the scenario and how it was flown (the
// verdict still incomplete).
Summary summary_header(const Scenario& s, const std::string& iface, const std::string& controller_process);

// summary.json's content (what write_summary writes).
nlohmann::json to_json(const Summary& s);

// The metrics of a record (whole-run MSEs, percentiles, histogram).
Metrics summarise(const RunRecord& r);

// Atomic replace, so a reader never sees half a summary. False on an I/O error.
bool write_summary(const std::string& path, const Summary& s);
// nullopt when the file is missing or is not a summary.
std::optional<Summary> read_summary(const std::string& path);

// summary.json's JSON Schema, from the field tables.
nlohmann::json summary_schema();

// Writes text to path through path.tmp and rename (atomic replace).
bool write_file_atomic(const std::string& path, const std::string& text);

}  // namespace hilbench::bench
