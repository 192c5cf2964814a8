// hilbench perf: each section a function; every figure comes from a run's
// typed summary (summary.hpp) or from the floor's own timing.
#include "hilbench/bench/perf.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "run/controller_host.hpp"
#include "hilbench/bench/runner.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/sweep.hpp"
#include "hilbench/can_protocol/bus_load.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/common/clock.hpp"
#include "hilbench/common/mapped_log.hpp"
#include "hilbench/common/stats.hpp"
#include "hilbench/config/config_error.hpp"
#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

// The two loop rates perf measures: what the tables print, what file and
// folder names use, and the scenarios it runs.
struct Rate {
    const char* label;  // "125 Hz"
    const char* tag;    // "125hz"
    const char* lockstep_file;
    const char* realtime_file;
    double dt_s;
};
constexpr Rate kRates[] = {{"125 Hz", "125hz", "lockstep_125hz.yaml", "realtime_125hz.yaml", 0.008},
                           {"1 kHz", "1khz", "lockstep_1khz.yaml", "realtime_1khz.yaml", 0.001}};

std::string fmt(double v, int digits = 1) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}
// A figure that was not measured (null: its run failed) shows as "n/a".
std::string fmt(const json& v, int digits = 1) { return v.is_number() ? fmt(v.get<double>(), digits) : "n/a"; }

// One period of the protocol's exact frame pattern against the peer:
// returns its wall cost in us, or a negative value when the peer stopped.
double floor_period(can::Transport& bus, std::uint32_t step) {
    const std::uint8_t c = can::counter_for_step(step);
    const double t0 = clock::monotonic_s();
    can::Frame out[4];
    can::encode(can::Attitude{0.01, -0.02, 0.3}, c, out[0]);
    can::encode(can::Rates{0.1, -0.2, 0.05}, c, out[1]);
    can::encode(can::Setpoint{0.05, 0.0, 0.0}, c, out[2]);
    can::encode(can::BenchSync{step, can::Mode::kRun, 0.55}, out[3]);
    for (const auto& x : out) {
        if (bus.send(x) != can::TransportStatus::kOk) return -1;
    }
    can::Frame f;
    can::RxMeta m;
    for (int got = 0; got < 4;) {
        if (bus.receive(f, m, 500ms) != can::TransportStatus::kOk) return -1;
        can::Message msg;
        if (can::decode(f, msg) == can::CodecStatus::kOk && msg.counter == c) ++got;
    }
    return (clock::monotonic_s() - t0) * 1e6;
}

// The floor: N periods of the protocol's frame pattern, no plant, no
// controller, against `hilbench perf-peer` (a ControllerHost child).
bool measure_floor(const PerfOptions& o, int periods, std::vector<double>& cost_us, std::string& err,
                   const std::atomic<bool>& stop) {
    HostConfig hc;
    hc.iface = o.iface;
    hc.spawn_args = {o.self_exe, "perf-peer", "--iface", o.iface, "--idle-timeout-ms", "3000",
                     "--parent", std::to_string(::getpid())};
    auto host = ControllerHost::open(hc, err);
    if (!host) return false;
    if (err = host->wait_ready(20.0, 0.2, stop); !err.empty()) {
        err = "the perf peer did not come up on " + o.iface + ": " + err;
        return false;
    }
    cost_us.clear();
    cost_us.reserve(static_cast<std::size_t>(periods));
    for (int k = 0; k < periods; ++k) {
        const double us = floor_period(host->bus(), static_cast<std::uint32_t>(k + 1000));
        if (us < 0) {
            err = "the perf peer stopped answering at period " + std::to_string(k) + " (" + host->bus().last_error() + ")";
            return false;
        }
        cost_us.push_back(us);
    }
    return true;
}

// One run of a perf scenario, with its typed summary.
struct PerfRun {
    std::optional<Summary> summary;
    std::string error;  // bad input or infrastructure
    [[nodiscard]] std::string verdict() const { return summary ? summary->verdict : "error"; }
    [[nodiscard]] bool has_metrics() const { return summary && summary->metrics; }
    [[nodiscard]] const Metrics& m() const { return *summary->metrics; }
    [[nodiscard]] double period_us() const {
        return has_metrics() && m().cycles > 0 ? m().wall_s / static_cast<double>(m().cycles) * 1e6 : 0.0;
    }
    [[nodiscard]] double realtime_factor() const { return has_metrics() ? m().realtime_factor : 0.0; }
};

// Which of the kept paths a run takes (each older one stays reachable by an
// option, so that a figure is measured beside its baseline by one binary).
enum class Path : std::uint8_t {
    kNow,            // the defaults
    kThreaded,       // the node on its own thread behind the virtual bus
    kRateSplit,      // the body rate's split alone, the logs formatted in the bench's thread
    kRestart,        // node thread, CVODE re-initialised every period, a write(2) per log per period
};

PerfRun run_one(const PerfOptions& o, const std::string& file, const std::string& iface, const std::string& out,
                double duration_override_s, const std::atomic<bool>& stop, Path path = Path::kNow,
                LogFormat log_format = LogFormat::kBoth) {
    PerfRun pr;
    Scenario s;
    try {
        s = load_scenario(file);
    } catch (const config::ConfigError& e) {
        pr.error = e.what();
        return pr;
    }
    if (duration_override_s > 0) s.duration_s = duration_override_s;
    RunOptions ro;
    ro.out_dir = out;
    ro.iface = iface;
    ro.node_exe = o.node_exe;
    ro.progress = false;
    ro.plots = false;
    ro.rt_priority = o.rt_priority;
    ro.mlock = o.mlock;
    ro.cpu = o.cpu;
    ro.inproc_threaded = path == Path::kThreaded || path == Path::kRestart;
    ro.log_format = log_format;
    mapped_log::Io log_io = mapped_log::Io::kKeeper;
    if (path == Path::kRateSplit) {
        ro.plant_integration = PlantIntegration::kContinuousRate;
        log_io = mapped_log::Io::kMapped;
    } else if (path == Path::kRestart) {
        // The slowest baseline: CVODE re-initialised every period and the
        // logs written with write(2) at every period.
        ro.plant_integration = PlantIntegration::kRestart;
        log_io = mapped_log::Io::kWrite;
    }
    // The log path is read when a log is created (mapped_log.hpp).
    const mapped_log::Io before = mapped_log::Log::default_io();
    mapped_log::Log::set_default_io(log_io);
    const RunResult r = run_scenario(s, ro, stop);
    mapped_log::Log::set_default_io(before);
    pr.summary = read_summary(out + "/summary.json");
    if (r.exit_code >= 2) pr.error = r.cause;
    return pr;
}

// The in-process throughput, inline (the node in the bench's thread) beside
// the node on its own thread behind the virtual bus, beside the body rate's
// split alone with the logs formatted in the loop, and beside the restart
// baseline (node thread, CVODE restarted every period, a write(2) per log
// per period), one run each, into row. False when a run
// failed.
bool measure_inprocess(const PerfOptions& o, const std::string& sc, const std::string& base, double duration_s,
                       json& row, const std::atomic<bool>& stop) {
    const PerfRun li = run_one(o, sc, kVirtualIface, base + "virtual", duration_s, stop);
    const PerfRun lt = run_one(o, sc, kVirtualIface, base + "virtual_threaded", duration_s, stop, Path::kThreaded);
    const PerfRun lp = run_one(o, sc, kVirtualIface, base + "virtual_rate_split", duration_s, stop, Path::kRateSplit);
    const PerfRun lb = run_one(o, sc, kVirtualIface, base + "virtual_restart", duration_s, stop, Path::kRestart);
    row["realtime_factor_inprocess_rate_split"] = lp.realtime_factor();
    row["inprocess_rate_split_period_us"] = lp.period_us();
    row["verdicts"]["inprocess_rate_split"] = lp.verdict();
    if (li.has_metrics() && lp.has_metrics() && li.period_us() > 0) {
        row["speedup_over_rate_split"] = lp.period_us() / li.period_us();
    }
    row["realtime_factor_inprocess_restart"] = lb.realtime_factor();
    row["inprocess_restart_period_us"] = lb.period_us();
    row["verdicts"]["inprocess_restart"] = lb.verdict();
    if (li.has_metrics() && lb.has_metrics() && lb.period_us() > 0) {
        row["speedup_over_restart"] = lb.period_us() / li.period_us();
    }
    row["cycles_inprocess"] = li.has_metrics() ? li.m().cycles : 0;
    row["realtime_factor_inprocess"] = li.realtime_factor();
    row["inprocess_period_us"] = li.period_us();
    row["realtime_factor_inprocess_threaded"] = lt.realtime_factor();
    row["inprocess_threaded_period_us"] = lt.period_us();
    row["verdicts"]["inprocess"] = li.verdict();
    row["verdicts"]["inprocess_threaded"] = lt.verdict();
    return li.error.empty() && lt.error.empty() && lp.error.empty() && lb.error.empty();
}

// Floor against loop at one rate, and the in-process throughput.
json measure_loop(const PerfOptions& o, const Rate& rate, int& rc, const std::atomic<bool>& stop) {
    auto progress = [](const std::string& what) { std::fprintf(stderr, "[perf] %s\n", what.c_str()); };
    const std::string sc = o.source_dir + "/scenarios/perf/" + rate.lockstep_file;
    const std::string base = o.out_dir + "/lockstep_" + rate.tag + "_";
    json row = {{"rate", rate.label}, {"dt_s", rate.dt_s}};
    // The scenario's own length unless --lockstep-periods shortens it.
    const double duration_s = o.lockstep_periods > 0 ? o.lockstep_periods * rate.dt_s : 0.0;
    if (duration_s > 0) row["lockstep_periods"] = o.lockstep_periods;
    if (o.iface == kVirtualIface) {
        // No kernel transport to measure a floor on: only the in-process loop.
        progress(std::string("lockstep loop at ") + rate.label + " in process (inline, then node thread)");
        if (!measure_inprocess(o, sc, base, duration_s, row, stop)) rc = 3;
        return row;
    }
    progress(std::string("floor at ") + rate.label + ": " + std::to_string(o.floor_periods) + " ping-pong periods on " + o.iface);
    std::vector<double> floor;
    std::string err;
    if (!measure_floor(o, o.floor_periods, floor, err, stop)) {
        row["error"] = err;
        rc = 3;
        return row;
    }
    double fsum = 0;
    for (double v : floor) fsum += v;
    const double floor_mean = fsum / static_cast<double>(floor.size());
    progress(std::string("lockstep loop at ") + rate.label + " on " + o.iface);
    const PerfRun lv = run_one(o, sc, o.iface, base + o.iface, duration_s, stop);
    progress(std::string("lockstep loop at ") + rate.label + " in process (inline, then node thread)");
    if (!measure_inprocess(o, sc, base, duration_s, row, stop)) rc = 3;
    row["floor_period_us"] = {{"mean", floor_mean}, {"p50", stats::percentile(floor, 0.5)},
                              {"p99", stats::percentile(floor, 0.99)}, {"periods", floor.size()}};
    row["loop_period_us"] = lv.period_us();
    row["ratio_loop_to_floor"] = floor_mean > 0 ? lv.period_us() / floor_mean : 0;
    row["realtime_factor_iface"] = lv.realtime_factor();
    row["verdicts"]["iface"] = lv.verdict();
    if (!lv.error.empty()) rc = 3;
    return row;
}

json measure_realtime(const PerfOptions& o, const Rate& rate, int& rc, const std::atomic<bool>& stop) {
    std::fprintf(stderr, "[perf] realtime at %s for %s s on %s\n", rate.label, fmt(o.realtime_s, 0).c_str(), o.iface.c_str());
    const PerfRun r = run_one(o, o.source_dir + "/scenarios/perf/" + rate.realtime_file, o.iface,
                              o.out_dir + "/realtime_" + rate.tag + "_" + o.iface, o.realtime_s, stop);
    json row = {{"rate", rate.label}, {"duration_s", o.realtime_s}};
    if (r.has_metrics()) {
        const Metrics& m = r.m();
        row["latency_us"] = fields::write(m.latency_us);
        row["latency_histogram"] = fields::write(m.latency_histogram);
        row["deadline_misses"] = m.deadline_misses;
        row["missing_answers"] = m.missing_answers;
        row["late_frames"] = m.late_frames;
        row["cycles"] = m.cycles;
        row["period_lateness_us"] = m.period_lateness_us ? fields::write(*m.period_lateness_us) : json::object();
        row["realtime_options"] = fields::write(m.realtime_options);
    }
    if (!r.error.empty()) {
        row["error"] = r.error;
        rc = 3;
    }
    return row;
}

// signals.mcap's cost: the paper's Table 1 run in process, with
// signals.csv only and with signals.mcap too, runs interleaved so that a
// slow spell of the machine falls on both; medians, and the files' sizes.
json measure_telemetry(const PerfOptions& o, int& rc, const std::atomic<bool>& stop) {
    const std::string sc = o.source_dir + "/scenarios/paper/table1_proposed.yaml";
    std::fprintf(stderr, "[perf] signals.mcap's cost: %d runs of table1_proposed with and without it, in process\n",
                 o.telemetry_runs);
    std::vector<double> csv, both;
    json out = {{"scenario", "scenarios/paper/table1_proposed.yaml"}, {"runs", o.telemetry_runs},
                {"target_realtime_factor_both", 1000}};
    std::string last;
    for (int i = 0; i < o.telemetry_runs && !stop.load(); ++i) {
        for (const LogFormat f : {LogFormat::kCsv, LogFormat::kBoth}) {
            const std::string dir = o.out_dir + "/telemetry_" + std::string(enum_name(kLogFormatNames, f)) + "_" + std::to_string(i);
            const PerfRun r = run_one(o, sc, kVirtualIface, dir, 0.0, stop, Path::kNow, f);
            if (!r.error.empty() || !r.has_metrics()) {
                out["error"] = r.error.empty() ? "no metrics in " + dir + "/summary.json" : r.error;
                rc = 3;
                return out;
            }
            (f == LogFormat::kCsv ? csv : both).push_back(r.realtime_factor());
            if (f == LogFormat::kBoth) last = dir;
        }
    }
    auto figures = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? json() : json{{"median", stats::percentile(v, 0.5)}, {"min", v.front()}, {"max", v.back()}};
    };
    out["realtime_factor_csv"] = figures(csv);
    out["realtime_factor_both"] = figures(both);
    std::error_code ec;
    json bytes = json::object();
    for (const char* f : {"signals.mcap", "signals.csv", "bus.log"}) {
        const auto n = last.empty() ? 0 : fs::file_size(fs::path(last) / f, ec);
        bytes[f] = ec ? json() : json(n);
    }
    out["bytes"] = bytes;
    return out;
}

std::string telemetry_md(const json& t) {
    if (t.is_null()) return "";
    if (t.contains("error")) return "\nsignals.mcap's cost: not measured (" + t["error"].get<std::string>() + ")\n";
    const auto& b = t["realtime_factor_both"];
    const auto& c = t["realtime_factor_csv"];
    if (b.is_null() || c.is_null()) return "";
    auto mb = [&](const char* f) { return fmt(t["bytes"][f].is_number() ? t["bytes"][f].get<double>() / 1e6 : 0.0, 2); };
    return "\nsignals.mcap's cost (" + t["scenario"].get<std::string>() + " in process, " + fmt(t["runs"], 0) +
           " interleaved runs each): realtime factor median " + fmt(b["median"], 0) + "x (" + fmt(b["min"], 0) + "-" +
           fmt(b["max"], 0) + ") with signals.mcap and signals.csv (target >= " +
           fmt(t["target_realtime_factor_both"], 0) + "x), " + fmt(c["median"], 0) + "x (" + fmt(c["min"], 0) + "-" +
           fmt(c["max"], 0) + ") with signals.csv only; one run writes signals.mcap " + mb("signals.mcap") +
           " MB, signals.csv " + mb("signals.csv") + " MB, bus.log " + mb("bus.log") + " MB.\n";
}

json bus_load_json() {
    json bl = json::array();
    json maxrate = json::array();
    for (bool dob : {false, true}) {
        const std::uint32_t bits = can::protocol_bits_per_period(dob, true);
        for (double rate : {125.0, 1000.0}) {
            for (double br : {500e3, 1e6}) {
                bl.push_back({{"frames_per_period", dob ? 8 : 7}, {"loop_hz", rate}, {"bitrate_bps", br},
                              {"bits_per_period_worst", bits}, {"load", can::bus_load(bits, rate, br)}});
            }
        }
        for (double br : {500e3, 1e6}) {
            maxrate.push_back({{"frames_per_period", dob ? 8 : 7}, {"bitrate_bps", br},
                               {"max_loop_hz_at_70pct", can::max_loop_rate_hz(bits, br, 0.7)}});
        }
    }
    // CAN FD: the same payloads in one frame each way (4 x 7 payload bytes
    // + header -> 32-byte frames), 1 Mbit/s nominal, 5 Mbit/s data.
    const double fd_period_s = 2 * can::fd_frame_seconds(32, 1e6, 5e6);
    const double classic_period_s = can::protocol_bits_per_period(true, true) / 1e6;
    return {{"rows", bl}, {"max_rate", maxrate},
            {"can_fd", {{"frames_per_period", 2}, {"frame_bytes", 32}, {"nominal_bps", 1e6}, {"data_bps", 5e6},
                        {"period_wire_time_us", fd_period_s * 1e6}, {"classic_8_frames_wire_time_us", classic_period_s * 1e6},
                        {"max_loop_hz_at_70pct", 0.7 / fd_period_s}}}};
}

// Holds this thread, and so every process it starts (the sweep's workers
// and their log keepers inherit it), to the nth CPU it may run on, for its
// lifetime; held() is false where the affinity cannot be read or set, or
// there is no nth CPU.
class OneCpu {
public:
    explicit OneCpu(int nth) {
        held_ = sched_getaffinity(0, sizeof before_, &before_) == 0;
        if (!held_) return;
        cpu_set_t one;
        CPU_ZERO(&one);
        int seen = 0;
        bool found = false;
        for (std::size_t c = 0; c < CPU_SETSIZE && !found; ++c) {
            if (CPU_ISSET(c, &before_) && seen++ == nth) {
                CPU_SET(c, &one);
                found = true;
            }
        }
        held_ = found && sched_setaffinity(0, sizeof one, &one) == 0;
    }
    ~OneCpu() {
        if (held_) (void)sched_setaffinity(0, sizeof before_, &before_);
    }
    OneCpu(const OneCpu&) = delete;
    OneCpu& operator=(const OneCpu&) = delete;
    [[nodiscard]] bool held() const { return held_; }

private:
    cpu_set_t before_{};
    bool held_ = false;
};

// The 20-run sweep with 1 and 2 pooled workers and, beside them, with a
// process per run (the slower path --process-per-run keeps), and with 1 pooled worker
// held to each of the first two CPUs in turn (the sweep, its worker and the
// worker's log keeper: the pool's scaling per CPU, since a free worker's
// keeper takes a share of the second CPU, and the CPUs' own speeds, which
// this machine kind's vCPUs do not share: docs/performance.md);
// PerfOptions::sweep_rounds rounds interleaved, each figure the median of
// its rounds. Wall times are run_sweep's own, from its start to its summary
// (prepare + runs + summary).
struct SweepKind {
    bool pool;
    int workers;
    int cpu = -1;  // >= 0: the sweep and every process it starts held to this (nth allowed) CPU
    [[nodiscard]] std::string key() const {
        return std::string(pool ? "" : "process_per_run_") + std::to_string(workers) + "_workers" +
               (cpu >= 0 ? "_cpu" + std::to_string(cpu) : "");
    }
};
constexpr int kOneCpuSweeps = 2;  // one-CPU sweeps on CPUs 0 and 1 of the allowed set

// One sweep of the measurement; its sweep_summary.json, or a discarded
// json when it left none (sw then says why).
json one_sweep(const Sweep& s, const PerfOptions& o, const SweepKind& k, int round, json& sw,
               const std::atomic<bool>& stop) {
    const std::string key = k.key();
    std::fprintf(stderr, "[perf] sweep of 20 runs, %d worker(s), %s%s, round %d of %d\n", k.workers,
                 k.pool ? "pooled" : "a process per run",
                 k.cpu >= 0 ? (", held to CPU " + std::to_string(k.cpu) + " of those allowed").c_str() : "", round + 1,
                 std::max(1, o.sweep_rounds));
    std::optional<OneCpu> one;
    if (k.cpu >= 0) {
        one.emplace(k.cpu);
        if (!one->held()) {
            sw["one_cpu_error_" + key] = "no such CPU, or sched_setaffinity refused";
            return json(json::value_t::discarded);
        }
    }
    SweepOptions so;
    so.out_dir = o.out_dir + "/sweep_" + key + "_" + std::to_string(round);
    so.workers = k.workers;
    so.ifaces = {kVirtualIface};
    so.hilbench_exe = o.self_exe;
    so.pool = k.pool;
    so.progress = false;
    const int src = run_sweep(s, so, stop);
    if (src != 0) sw["exit_" + key] = src;
    std::ifstream f(so.out_dir + "/sweep_summary.json");
    return json::parse(f, nullptr, false);
}

// From one CPU to two, from the one-CPU sweeps' medians (sw's
// wall_s_1_workers_cpuN): the faster CPU's sweep over the 2-worker one
// (speedup_per_cpu, the conservative reading), and how much of the two
// CPUs' summed one-CPU throughput the 2-worker pool delivers
// (pool_efficiency: 1 / (1/T0 + 1/T1) over T2; 1 is a perfect pool on these
// two CPUs, whatever their speeds).
void per_cpu_scaling(json& sw) {
    double fastest = 0, fastest_runs = 0, slowest = 0, rate = 0;
    int measured = 0;
    for (int c = 0; c < kOneCpuSweeps; ++c) {
        const std::string key = "wall_s_1_workers_cpu" + std::to_string(c);
        if (!sw.contains(key) || !(sw[key].get<double>() > 0)) continue;
        const double t = sw[key].get<double>();
        if (measured++ == 0 || t < fastest) {
            fastest = t;
            fastest_runs = sw.value("runs_s_1_workers_cpu" + std::to_string(c), 0.0);
        }
        slowest = std::max(slowest, t);
        rate += 1.0 / t;
    }
    const double t2 = sw.value("wall_s_2_workers", 0.0);
    const double r2 = sw.value("runs_s_2_workers", 0.0);
    if (measured == 0 || !(t2 > 0)) return;
    sw["speedup_per_cpu"] = fastest / t2;
    if (r2 > 0 && fastest_runs > 0) sw["speedup_per_cpu_runs_phase"] = fastest_runs / r2;
    if (measured == kOneCpuSweeps) {
        sw["cpu_speed_spread"] = slowest / fastest;  // 1: the two CPUs are equally fast for a sweep
        sw["pool_ideal_s"] = 1.0 / rate;
        sw["pool_efficiency"] = (1.0 / rate) / t2;
    }
}

json measure_sweeps(const PerfOptions& o, int& rc, const std::atomic<bool>& stop) {
    json sw = json::object();
    try {
        const Sweep s = load_sweep(o.source_dir + "/scenarios/sweeps/gust_seeds_20.yaml");
        const int kRounds = std::max(1, o.sweep_rounds);
        std::map<std::string, std::vector<double>> wall, prepare, runs;
        for (int round = 0; round < kRounds && !stop.load(); ++round) {
            for (const SweepKind k : {SweepKind{true, 1}, SweepKind{true, 2}, SweepKind{false, 1}, SweepKind{false, 2},
                                      SweepKind{true, 1, 0}, SweepKind{true, 1, 1}}) {
                const json j = one_sweep(s, o, k, round, sw, stop);
                if (j.is_discarded() || !j.contains("phases")) continue;
                wall[k.key()].push_back(j["wall_s"].get<double>());
                prepare[k.key()].push_back(j["phases"]["prepare_s"].get<double>());
                runs[k.key()].push_back(j["phases"]["runs_s"].get<double>());
            }
        }
        const auto median = [](std::vector<double> v) {
            std::sort(v.begin(), v.end());
            return v.empty() ? 0.0 : v[v.size() / 2];
        };
        for (const auto& [key, v] : wall) {
            sw["wall_s_" + key] = median(v);
            sw["prepare_s_" + key] = median(prepare[key]);
            sw["runs_s_" + key] = median(runs[key]);
        }
        sw["rounds"] = kRounds;
        const auto ratio = [&](const std::string& a, const std::string& b) {
            return sw.contains(a) && sw.contains(b) && sw[b].get<double>() > 0 ? json(sw[a].get<double>() / sw[b].get<double>()) : json();
        };
        sw["speedup"] = ratio("wall_s_1_workers", "wall_s_2_workers");
        sw["speedup_runs_phase"] = ratio("runs_s_1_workers", "runs_s_2_workers");
        sw["speedup_process_per_run"] = ratio("wall_s_process_per_run_1_workers", "wall_s_process_per_run_2_workers");
        sw["pool_over_process_per_run_1_worker"] = ratio("wall_s_process_per_run_1_workers", "wall_s_1_workers");
        sw["pool_over_process_per_run_2_workers"] = ratio("wall_s_process_per_run_2_workers", "wall_s_2_workers");
        per_cpu_scaling(sw);
    } catch (const config::ConfigError& e) {
        sw["error"] = e.what();
        rc = 2;
    }
    return sw;
}

json machine_json(const std::string& iface) {
    utsname u{};
    uname(&u);
    std::ifstream t("/sys/class/net/" + iface + "/type");
    std::string type;
    t >> type;
    const char* path = std::getenv("HILBENCH_VCAN_PATH");
    return {{"kernel", std::string(u.sysname) + " " + u.release},
            {"cpus", std::thread::hardware_concurrency()},
            {"interface", iface},
            {"interface_type", type == "280" ? std::string("CAN (ARPHRD_CAN)") : type.empty() ? std::string("missing") : type},
            {"note", path ? std::string("vcan path: ") + path : std::string("vcan path: not reported")}};
}

std::string loops_md(const json& loops, const std::string& iface) {
    std::string md = "| loop | floor per period (mean / p50 / p99) | lockstep loop per period | ratio (target <= 1.3) | realtime factor over " +
                     iface + " | in process, inline (target >= 1000x at 125 Hz, >= 200x at 1 kHz) | in process, node thread | in process, rate split only, logs formatted in the loop | in process, restart baseline (node thread, CVODE restarts, a write per period) |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : loops) {
        const std::string rate = r["rate"].get<std::string>();
        if (r.contains("error")) {
            md += "| " + rate + " | error: " + r["error"].get<std::string>() + " | | | | | | | |\n";
            continue;
        }
        const std::string inproc = fmt(r["realtime_factor_inprocess"]) + "x (" + fmt(r["inprocess_period_us"]) +
                                   " us per period) | " + fmt(r["realtime_factor_inprocess_threaded"]) + "x (" +
                                   fmt(r["inprocess_threaded_period_us"]) + " us per period) | " +
                                   fmt(r.value("realtime_factor_inprocess_rate_split", json(0.0))) + "x (" +
                                   fmt(r.value("inprocess_rate_split_period_us", json(0.0))) + " us per period; now " +
                                   fmt(r.value("speedup_over_rate_split", json(0.0)), 2) + "x faster) | " +
                                   fmt(r.value("realtime_factor_inprocess_restart", json(0.0))) + "x (" +
                                   fmt(r.value("inprocess_restart_period_us", json(0.0))) + " us per period) |\n";
        if (!r.contains("floor_period_us")) {
            md += "| " + rate + " | (in process: no transport) | | | | " + inproc;
            continue;
        }
        const auto& f = r["floor_period_us"];
        md += "| " + rate + " | " + fmt(f["mean"]) + " / " + fmt(f["p50"]) + " / " + fmt(f["p99"]) + " us | " +
              fmt(r["loop_period_us"]) + " us | " + fmt(r["ratio_loop_to_floor"], 2) + " | " + fmt(r["realtime_factor_iface"]) +
              "x | " + inproc;
    }
    return md;
}

std::string realtime_md(const json& rts) {
    std::string md =
        "\n| realtime run | latency p50 / p99 / p99.9 / max | deadline misses (target 0 at 125 Hz) | missing answers | period start "
        "lateness p50 / p99 / max | SCHED_FIFO / mlockall / affinity |\n|---|---|---|---|---|---|\n";
    for (const auto& r : rts) {
        if (!r.contains("latency_us")) {
            md += "| " + r["rate"].get<std::string>() + " | error | | | | |\n";
            continue;
        }
        const auto& l = r["latency_us"];
        const auto& pl = r["period_lateness_us"];
        const auto& ro = r["realtime_options"];
        md += "| " + r["rate"].get<std::string>() + ", " + fmt(r["duration_s"], 0) + " s | " + fmt(l.value("p50", 0.0), 0) +
              " / " + fmt(l.value("p99", 0.0), 0) + " / " + fmt(l.value("p999", 0.0), 0) + " / " + fmt(l.value("max", 0.0), 0) +
              " us | " + std::to_string(r["deadline_misses"].get<long>()) + " of " + std::to_string(r["cycles"].get<long>()) +
              " | " + std::to_string(r["missing_answers"].get<long>()) + " | " + fmt(pl.value("p50", 0.0), 0) + " / " +
              fmt(pl.value("p99", 0.0), 0) + " / " + fmt(pl.value("max", 0.0), 0) + " us | " + ro.value("sched_fifo", "") +
              " / " + ro.value("mlockall", "") + " / " + ro.value("cpu_affinity", "") + " |\n";
    }
    return md;
}

std::string bus_load_md(const json& b) {
    const auto& bl = b["rows"];
    std::string md = "\n| frames per period | loop | 500 kbit/s | 1 Mbit/s |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i + 1 < bl.size(); i += 2) {
        md += "| " + std::to_string(bl[i]["frames_per_period"].get<int>()) + " | " + fmt(bl[i]["loop_hz"], 0) + " Hz | " +
              fmt(100 * bl[i]["load"].get<double>()) + " % | " + fmt(100 * bl[i + 1]["load"].get<double>()) + " % |\n";
    }
    md += "\nHighest loop rate at <= 70 % load (worst-case stuffing): ";
    for (const auto& r : b["max_rate"]) {
        md += std::to_string(r["frames_per_period"].get<int>()) + " frames at " + fmt(r["bitrate_bps"].get<double>() / 1e3, 0) +
              " kbit/s: " + fmt(r["max_loop_hz_at_70pct"], 0) + " Hz; ";
    }
    const auto& fd = b["can_fd"];
    md += "CAN FD (2 frames of 32 bytes, 1/5 Mbit/s): " + fmt(fd["period_wire_time_us"]) + " us per period on the wire against " +
          fmt(fd["classic_8_frames_wire_time_us"]) + " us for 8 classic frames at 1 Mbit/s, so up to " +
          fmt(fd["max_loop_hz_at_70pct"], 0) + " Hz at 70 %.\n";
    return md;
}

std::string perf_markdown(const json& res, const std::string& iface) {
    const auto& mc = res["machine"];
    std::string md = "## hilbench perf on " + iface + " (" + mc["interface_type"].get<std::string>() + "), " +
                     mc["kernel"].get<std::string>() + ", " + std::to_string(mc["cpus"].get<unsigned>()) + " CPUs; " +
                     mc["note"].get<std::string>() + "\n\n";
    const auto& loops = res["floor_vs_loop"];
    if (!loops.empty() && loops[0].contains("lockstep_periods")) {
        md += "Lockstep runs shortened to " + std::to_string(loops[0]["lockstep_periods"].get<int>()) +
              " periods each (--lockstep-periods; the figures in docs/performance.md use the scenarios' 2000).\n\n";
    }
    md += loops_md(loops, iface) + realtime_md(res["realtime"]) + bus_load_md(res["bus_load"]) +
          telemetry_md(res.value("telemetry", json()));
    if (res.contains("sweep_scaling") && res["sweep_scaling"].contains("wall_s_1_workers")) {
        const auto& s = res["sweep_scaling"];
        md += "\nSweep of 20 runs (scenarios/sweeps/gust_seeds_20.yaml, in process, medians of " + fmt(s["rounds"], 0) +
              " interleaved rounds): pooled workers " + fmt(s["wall_s_1_workers"], 3) + " s with 1 worker, " +
              fmt(s["wall_s_2_workers"], 3) + " s with 2: speed-up " + fmt(s["speedup"], 2) +
              "x (target >= 1.7x; the runs alone " + fmt(s["speedup_runs_phase"], 2) + "x). A process per run: " +
              fmt(s["wall_s_process_per_run_1_workers"], 3) + " s and " + fmt(s["wall_s_process_per_run_2_workers"], 3) +
              " s (" + fmt(s["speedup_process_per_run"], 2) + "x); the pool is " +
              fmt(s["pool_over_process_per_run_1_worker"], 2) + "x and " + fmt(s["pool_over_process_per_run_2_workers"], 2) +
              "x faster. One pooled worker with the sweep held to one CPU: " + fmt(s.value("wall_s_1_workers_cpu0", json()), 3) +
              " s on the first CPU, " + fmt(s.value("wall_s_1_workers_cpu1", json()), 3) +
              " s on the second; from the faster to both, the pool gives " + fmt(s.value("speedup_per_cpu", json()), 2) +
              "x (the runs alone " + fmt(s.value("speedup_per_cpu_runs_phase", json()), 2) +
              "x), and it delivers " + fmt(s.value("pool_efficiency", json()), 2) +
              " of the two CPUs' summed one-CPU throughput (target 0.85; the slower CPU takes " +
              fmt(s.value("cpu_speed_spread", json()), 2) + "x as long).\n";
    }
    return md;
}

}  // namespace

int perf_peer(const std::string& iface, int idle_ms, int parent_pid) {
    if (parent_pid > 0) {
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent_pid) return 3;
    }
    can::SocketCanOptions so;
    so.interface_name = iface;
    so.filters = {{can::kBenchIdBase, can::kIdGroupMask}};
    can::TransportStatus st{};
    std::string err;
    auto sock = can::SocketCan::open(so, st, err);
    if (!sock) {
        std::fprintf(stderr, "hilbench perf-peer: %s\n", err.c_str());
        return 3;
    }
    can::Frame f;
    can::RxMeta m;
    for (;;) {
        const can::TransportStatus r = sock->receive(f, m, std::chrono::milliseconds(idle_ms));
        if (r == can::TransportStatus::kTimeout) return 0;
        if (r != can::TransportStatus::kOk) continue;
        can::BenchSync sync;
        std::uint8_t c = 0;
        if (can::decode(f, sync, c) != can::CodecStatus::kOk) continue;
        // The controller's four frames, as the node sends them (no control law).
        can::Frame out[4];
        can::encode_motors(can::Motors{{0.55, 0.55, 0.55}}, false, c, out[0]);
        can::encode_motors(can::Motors{{0.55, 0.55, 0.55}}, true, c, out[1]);
        can::encode(can::Status{sync.mode, 0, sync.step_index & 0xFFFFFFu, 0}, c, out[2]);
        can::encode(can::DobEstimate{{0.0, 0.0, 0.0}}, c, out[3]);
        for (const auto& x : out) sock->send(x);
    }
}

int run_perf(const PerfOptions& o, const std::atomic<bool>& stop) {
    std::error_code ec;
    if (fs::exists(fs::path(o.out_dir) / "perf.json", ec)) {
        std::fprintf(stderr, "hilbench perf: %s already holds results; choose another --out\n", o.out_dir.c_str());
        return 2;
    }
    fs::create_directories(o.out_dir, ec);
    int rc = 0;
    json res;
    res["machine"] = machine_json(o.iface);
    json loops = json::array();
    json rts = json::array();
    for (const Rate& rate : kRates) {
        if (!stop.load()) loops.push_back(measure_loop(o, rate, rc, stop));
    }
    for (const Rate& rate : kRates) {
        if (!stop.load()) rts.push_back(measure_realtime(o, rate, rc, stop));
    }
    res["floor_vs_loop"] = loops;
    res["realtime"] = rts;
    res["bus_load"] = bus_load_json();
    if (o.sweeps && !stop.load()) res["sweep_scaling"] = measure_sweeps(o, rc, stop);
    if (o.iface == kVirtualIface && o.telemetry_runs > 0 && !stop.load()) res["telemetry"] = measure_telemetry(o, rc, stop);
    std::ofstream(o.out_dir + "/perf.json") << res.dump(2) << "\n";
    const std::string md = perf_markdown(res, o.iface);
    std::ofstream(o.out_dir + "/perf.md") << md;
    std::printf("%s\noutputs: %s/{perf.json,perf.md}\n", md.c_str(), o.out_dir.c_str());
    return rc;
}

}  // namespace hilbench::bench
