#include "hilbench/bench/perf.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "hilbench/bench/runner.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/sweep.hpp"
#include "hilbench/can_protocol/bus_load.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/config/config_error.hpp"

extern char** environ;

namespace hilbench::bench {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

double mono_s() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double pct(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                             std::ceil(p * static_cast<double>(v.size())) - 1));
    return v[i];
}

std::string fmt(double v, int digits = 1) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

// The floor: N periods of the protocol's exact frame pattern, no plant, no
// controller. Returns per-period wall costs in microseconds.
bool measure_floor(const PerfOptions& o, int periods, std::vector<double>& cost_us, std::string& err) {
    can::SocketCanOptions so;
    so.interface_name = o.iface;
    so.filters = {{can::kControllerIdBase, can::kIdGroupMask}};
    can::TransportStatus st{};
    auto sock = can::SocketCan::open(so, st, err);
    if (!sock) return false;
    pid_t peer = -1;
    std::vector<std::string> args{o.self_exe, "perf-peer", "--iface", o.iface, "--idle-timeout-ms", "3000",
                                  "--parent", std::to_string(::getpid())};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&peer, o.self_exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        err = "cannot start the perf peer";
        return false;
    }
    auto stop_peer = [&] {
        ::kill(peer, SIGTERM);
        int ws = 0;
        ::waitpid(peer, &ws, 0);
    };
    can::Frame f;
    can::RxMeta m;
    // Readiness: idle SYNCs until the peer answers, then drain.
    bool up = false;
    for (std::uint32_t probe = 0; probe < 200 && !up; ++probe) {
        can::encode(can::BenchSync{probe, can::Mode::kIdle, 0.0}, f);
        sock->send(f);
        if (sock->receive(f, m, 100ms) == can::TransportStatus::kOk) up = true;
    }
    if (!up) {
        stop_peer();
        err = "the perf peer did not answer on " + o.iface;
        return false;
    }
    while (sock->receive(f, m, 200ms) == can::TransportStatus::kOk) {
    }
    cost_us.clear();
    cost_us.reserve(static_cast<std::size_t>(periods));
    for (int k = 0; k < periods; ++k) {
        const auto step = static_cast<std::uint32_t>(k + 1000);
        const std::uint8_t c = can::counter_for_step(step);
        const double t0 = mono_s();
        can::Frame out[4];
        can::encode(can::Attitude{0.01, -0.02, 0.3}, c, out[0]);
        can::encode(can::Rates{0.1, -0.2, 0.05}, c, out[1]);
        can::encode(can::Setpoint{0.05, 0.0, 0.0}, c, out[2]);
        can::encode(can::BenchSync{step, can::Mode::kRun, 0.55}, out[3]);
        for (const auto& x : out) {
            if (sock->send(x) != can::TransportStatus::kOk) {
                stop_peer();
                err = "send failed: " + sock->last_error();
                return false;
            }
        }
        int got = 0;
        while (got < 4) {
            if (sock->receive(f, m, 500ms) != can::TransportStatus::kOk) {
                stop_peer();
                err = "the perf peer stopped answering at period " + std::to_string(k);
                return false;
            }
            can::Decoded d;
            if (can::decode(f, d) == can::CodecStatus::kOk && d.counter == c) ++got;
        }
        cost_us.push_back((mono_s() - t0) * 1e6);
    }
    stop_peer();
    return true;
}

json read_summary(const std::string& dir) {
    json j;
    std::ifstream in(dir + "/summary.json");
    try {
        in >> j;
    } catch (const json::exception&) {
    }
    return j;
}

// One run of a perf scenario; returns its summary (with "error" on failure).
json run_one(const PerfOptions& o, const std::string& file, const std::string& iface, const std::string& out,
             double duration_override_s, const std::atomic<bool>& stop) {
    Scenario s;
    try {
        s = load_scenario(file);
    } catch (const config::ConfigError& e) {
        return {{"error", e.what()}};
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
    const RunResult r = run_scenario(s, ro, stop);
    json j = read_summary(out);
    if (r.exit_code >= 2) j["error"] = r.cause;
    return j;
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
    const std::string sc = o.source_dir + "/scenarios/perf/";
    json res;
    utsname u{};
    uname(&u);
    res["machine"] = {{"kernel", std::string(u.sysname) + " " + u.release}, {"cpus", std::thread::hardware_concurrency()},
                      {"interface", o.iface},
                      {"interface_type", [&] {
                           std::ifstream t("/sys/class/net/" + o.iface + "/type");
                           std::string v;
                           t >> v;
                           return v == "280" ? std::string("CAN (ARPHRD_CAN)") : v.empty() ? std::string("missing") : v;
                       }()},
                      {"note", std::getenv("HILBENCH_VCAN_PATH") ? std::string("vcan path: ") + std::getenv("HILBENCH_VCAN_PATH")
                                                                 : std::string("vcan path: not reported")}};
    int rc = 0;
    auto progress = [](const std::string& what) { std::fprintf(stderr, "[perf] %s\n", what.c_str()); };

    // --- 2, 3: floor against loop, and throughput ---------------------------
    json loops = json::array();
    for (const auto& [rate, file, dt] : {std::tuple{"125 Hz", "lockstep_125hz.yaml", 0.008},
                                         std::tuple{"1 kHz", "lockstep_1khz.yaml", 0.001}}) {
        if (stop.load()) break;
        progress(std::string("floor at ") + rate + ": " + std::to_string(o.floor_periods) + " ping-pong periods on " + o.iface);
        std::vector<double> floor;
        std::string err;
        json row = {{"rate", rate}, {"dt_s", dt}};
        const bool inprocess_only = o.iface == "virtual";
        if (inprocess_only) {
            // No kernel transport to measure a floor on: only the in-process loop.
            progress(std::string("lockstep loop at ") + rate + " in process");
            const std::string name = std::string(rate == std::string("125 Hz") ? "125hz" : "1khz");
            const json li = run_one(o, sc + file, "virtual", o.out_dir + "/lockstep_" + name + "_virtual", 0, stop);
            const double cycles = li.contains("metrics") ? li["metrics"].value("cycles", 0.0) : 0.0;
            row["realtime_factor_inprocess"] = li.contains("metrics") ? li["metrics"].value("realtime_factor", 0.0) : 0.0;
            row["inprocess_period_us"] = cycles > 0 ? li["metrics"].value("wall_s", 0.0) / cycles * 1e6 : 0.0;
            row["verdicts"] = {{"inprocess", li.value("verdict", "error")}};
            if (li.contains("error")) rc = 3;
            loops.push_back(row);
            continue;
        }
        if (!measure_floor(o, o.floor_periods, floor, err)) {
            row["error"] = err;
            rc = 3;
            loops.push_back(row);
            continue;
        }
        double fsum = 0;
        for (double v : floor) fsum += v;
        const double floor_mean = fsum / static_cast<double>(floor.size());
        progress(std::string("lockstep loop at ") + rate + " on " + o.iface);
        const std::string name = std::string(rate == std::string("125 Hz") ? "125hz" : "1khz");
        const json lv = run_one(o, sc + file, o.iface, o.out_dir + "/lockstep_" + name + "_" + o.iface, 0, stop);
        progress(std::string("lockstep loop at ") + rate + " in process");
        const json li = run_one(o, sc + file, "virtual", o.out_dir + "/lockstep_" + name + "_virtual", 0, stop);
        auto per_period = [](const json& j) {
            const double cycles = j.contains("metrics") ? j["metrics"].value("cycles", 0.0) : 0.0;
            return cycles > 0 ? j["metrics"].value("wall_s", 0.0) / cycles * 1e6 : 0.0;
        };
        const double loop_us = per_period(lv);
        row["floor_period_us"] = {{"mean", floor_mean}, {"p50", pct(floor, 0.5)}, {"p99", pct(floor, 0.99)},
                                  {"periods", floor.size()}};
        row["loop_period_us"] = loop_us;
        row["ratio_loop_to_floor"] = floor_mean > 0 ? loop_us / floor_mean : 0;
        row["realtime_factor_iface"] = lv.contains("metrics") ? lv["metrics"].value("realtime_factor", 0.0) : 0.0;
        row["realtime_factor_inprocess"] = li.contains("metrics") ? li["metrics"].value("realtime_factor", 0.0) : 0.0;
        row["inprocess_period_us"] = per_period(li);
        row["verdicts"] = {{"iface", lv.value("verdict", "error")}, {"inprocess", li.value("verdict", "error")}};
        if (lv.contains("error") || li.contains("error")) rc = 3;
        loops.push_back(row);
    }
    res["floor_vs_loop"] = loops;

    // --- 4: realtime ------------------------------------------------------
    json rts = json::array();
    for (const auto& [rate, file] : {std::pair{"125 Hz", "realtime_125hz.yaml"}, std::pair{"1 kHz", "realtime_1khz.yaml"}}) {
        if (stop.load()) break;
        progress(std::string("realtime at ") + rate + " for " + fmt(o.realtime_s, 0) + " s on " + o.iface);
        const std::string name = std::string(rate == std::string("125 Hz") ? "125hz" : "1khz");
        const json j = run_one(o, sc + file, o.iface, o.out_dir + "/realtime_" + name + "_" + o.iface, o.realtime_s, stop);
        json row = {{"rate", rate}, {"duration_s", o.realtime_s}};
        if (j.contains("metrics")) {
            const auto& m = j["metrics"];
            row["latency_us"] = m.value("latency_us", json::object());
            row["latency_histogram"] = m.value("latency_histogram", json::array());
            row["deadline_misses"] = m.value("deadline_misses", 0);
            row["missing_answers"] = m.value("missing_answers", 0);
            row["late_frames"] = m.value("late_frames", 0);
            row["cycles"] = m.value("cycles", 0);
            row["period_lateness_us"] = m.value("period_lateness_us", json::object());
            row["realtime_options"] = m.value("realtime_options", json::object());
        }
        if (j.contains("error")) {
            row["error"] = j["error"];
            rc = 3;
        }
        rts.push_back(row);
    }
    res["realtime"] = rts;

    // --- 5: bus load --------------------------------------------------------
    json bl = json::array();
    for (bool dob : {false, true}) {
        const std::uint32_t bits = can::protocol_bits_per_period(dob, true);
        for (double rate : {125.0, 1000.0}) {
            for (double br : {500e3, 1e6}) {
                bl.push_back({{"frames_per_period", dob ? 8 : 7}, {"loop_hz", rate}, {"bitrate_bps", br},
                              {"bits_per_period_worst", bits}, {"load", can::bus_load(bits, rate, br)}});
            }
        }
    }
    json maxrate = json::array();
    for (bool dob : {false, true}) {
        const std::uint32_t bits = can::protocol_bits_per_period(dob, true);
        for (double br : {500e3, 1e6}) {
            maxrate.push_back({{"frames_per_period", dob ? 8 : 7}, {"bitrate_bps", br},
                               {"max_loop_hz_at_70pct", can::max_loop_rate_hz(bits, br, 0.7)}});
        }
    }
    // CAN FD: the same payloads in one frame each way (4 x 7 payload bytes
    // + header -> 32-byte frames), 1 Mbit/s nominal, 5 Mbit/s data.
    const double fd_period_s = 2 * can::fd_frame_seconds(32, 1e6, 5e6);
    const double classic_period_s = can::protocol_bits_per_period(true, true) / 1e6;
    res["bus_load"] = {{"rows", bl}, {"max_rate", maxrate},
                       {"can_fd", {{"frames_per_period", 2}, {"frame_bytes", 32}, {"nominal_bps", 1e6}, {"data_bps", 5e6},
                                   {"period_wire_time_us", fd_period_s * 1e6},
                                   {"classic_8_frames_wire_time_us", classic_period_s * 1e6},
                                   {"max_loop_hz_at_70pct", 0.7 / fd_period_s}}}};

    // --- 6: sweep scaling -------------------------------------------------
    if (o.sweeps && !stop.load()) {
        json sw = json::object();
        try {
            const Sweep s = load_sweep(o.source_dir + "/scenarios/sweeps/gust_seeds_20.yaml");
            for (int w : {1, 2}) {
                progress("sweep of 20 runs with " + std::to_string(w) + " worker(s), in process");
                SweepOptions so;
                so.out_dir = o.out_dir + "/sweep_" + std::to_string(w) + "w";
                so.workers = w;
                so.ifaces = {"virtual"};
                so.hilbench_exe = o.self_exe;
                so.progress = false;
                const double t0 = mono_s();
                const int src = run_sweep(s, so, stop);
                sw["wall_s_" + std::to_string(w) + "_workers"] = mono_s() - t0;
                if (src != 0) sw["exit_" + std::to_string(w) + "_workers"] = src;
            }
            sw["speedup"] = sw["wall_s_1_workers"].get<double>() / sw["wall_s_2_workers"].get<double>();
        } catch (const config::ConfigError& e) {
            sw["error"] = e.what();
            rc = 2;
        }
        res["sweep_scaling"] = sw;
    }

    std::ofstream(o.out_dir + "/perf.json") << res.dump(2) << "\n";

    // --- markdown ---------------------------------------------------------
    std::string md = "## hilbench perf on " + o.iface + " (" + res["machine"]["interface_type"].get<std::string>() +
                     "), " + res["machine"]["kernel"].get<std::string>() + ", " +
                     std::to_string(res["machine"]["cpus"].get<unsigned>()) + " CPUs; " +
                     res["machine"]["note"].get<std::string>() + "\n\n";
    md += "| loop | floor per period (mean / p50 / p99) | lockstep loop per period | ratio (target <= 1.3) | realtime factor over " +
          o.iface + " | in process (target >= 1000x) |\n|---|---|---|---|---|---|\n";
    for (const auto& r : loops) {
        if (!r.contains("floor_period_us") && r.contains("inprocess_period_us")) {
            md += "| " + r["rate"].get<std::string>() + " | (in process: no transport) | | | | " +
                  fmt(r["realtime_factor_inprocess"]) + "x (" + fmt(r["inprocess_period_us"]) + " us per period) |\n";
            continue;
        }
        if (r.contains("error")) {
            md += "| " + r["rate"].get<std::string>() + " | error: " + r["error"].get<std::string>() + " | | | | |\n";
            continue;
        }
        md += "| " + r["rate"].get<std::string>() + " | " + fmt(r["floor_period_us"]["mean"]) + " / " +
              fmt(r["floor_period_us"]["p50"]) + " / " + fmt(r["floor_period_us"]["p99"]) + " us | " +
              fmt(r["loop_period_us"]) + " us | " + fmt(r["ratio_loop_to_floor"], 2) + " | " +
              fmt(r["realtime_factor_iface"]) + "x | " + fmt(r["realtime_factor_inprocess"]) + "x (" +
              fmt(r["inprocess_period_us"]) + " us per period) |\n";
    }
    md += "\n| realtime run | latency p50 / p99 / p99.9 / max | deadline misses (target 0 at 125 Hz) | missing answers | period start lateness p50 / p99 / max | SCHED_FIFO / mlockall / affinity |\n|---|---|---|---|---|---|\n";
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
    md += "\n| frames per period | loop | 500 kbit/s | 1 Mbit/s |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i + 1 < bl.size(); i += 2) {
        md += "| " + std::to_string(bl[i]["frames_per_period"].get<int>()) + " | " + fmt(bl[i]["loop_hz"], 0) + " Hz | " +
              fmt(100 * bl[i]["load"].get<double>()) + " % | " + fmt(100 * bl[i + 1]["load"].get<double>()) + " % |\n";
    }
    md += "\nHighest loop rate at <= 70 % load (worst-case stuffing): ";
    for (const auto& r : maxrate) {
        md += std::to_string(r["frames_per_period"].get<int>()) + " frames at " + fmt(r["bitrate_bps"].get<double>() / 1e3, 0) +
              " kbit/s: " + fmt(r["max_loop_hz_at_70pct"], 0) + " Hz; ";
    }
    md += "CAN FD (2 frames of 32 bytes, 1/5 Mbit/s): " + fmt(fd_period_s * 1e6) + " us per period on the wire against " +
          fmt(classic_period_s * 1e6) + " us for 8 classic frames at 1 Mbit/s, so up to " + fmt(0.7 / fd_period_s, 0) +
          " Hz at 70 %.\n";
    if (res.contains("sweep_scaling") && res["sweep_scaling"].contains("speedup")) {
        const auto& s = res["sweep_scaling"];
        md += "\nSweep of 20 runs (scenarios/sweeps/gust_seeds_20.yaml, in process): " + fmt(s["wall_s_1_workers"]) +
              " s with 1 worker, " + fmt(s["wall_s_2_workers"]) + " s with 2: speed-up " + fmt(s["speedup"], 2) +
              "x (target >= 1.7x).\n";
    }
    std::ofstream(o.out_dir + "/perf.md") << md;
    std::printf("%s\noutputs: %s/{perf.json,perf.md}\n", md.c_str(), o.out_dir.c_str());
    return rc;
}

}  // namespace hilbench::bench
