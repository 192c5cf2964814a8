// hilbench: the bench's command-line entry point.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "hilbench/controller/autotune.hpp"

#include <signal.h>

#include <atomic>
#include <ctime>

#include "hilbench/bench/perf.hpp"
#include "hilbench/bench/runner.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/smoke.hpp"
#include "hilbench/bench/sweep.hpp"
#include "hilbench/plant_model/config_error.hpp"
#include "hilbench/plant_model/version.hpp"

namespace {

std::string self_executable() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) {
        return {};
    }
    buf[n] = '\0';
    return buf;
}

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"hilbench: hardware-in-the-loop bench for multirotor attitude controllers over CAN"};
    app.require_subcommand(1);

    std::string iface = "vcan0";
    std::uint32_t frames = 100;
    auto* smoke = app.add_subcommand("smoke", "Exchange frames with a peer process over a CAN interface and check them");
    smoke->add_option("--iface", iface, "CAN interface")->capture_default_str();
    smoke->add_option("--frames", frames, "number of request/reply pairs")->check(CLI::Range(1, 65535))->capture_default_str();

    std::string peer_iface = "vcan0";
    std::uint32_t peer_frames = 100;
    int idle_ms = 5000;
    auto* peer = app.add_subcommand("smoke-peer", "The peer side of 'smoke' (started by it)");
    peer->add_option("--iface", peer_iface, "CAN interface")->capture_default_str();
    peer->add_option("--frames", peer_frames, "requests to answer")->check(CLI::Range(1, 65535));
    peer->add_option("--idle-timeout-ms", idle_ms, "give up after this long without a request")->check(CLI::Range(1, 600000));

    auto* version = app.add_subcommand("version", "Print versions");

    std::string scenario_path;
    hilbench::bench::RunOptions ro;
    ro.node_exe = HILBENCH_NODE_EXE_DEFAULT;
    std::string mode_override;
    auto* run = app.add_subcommand("run", "Run one scenario closed-loop over CAN and write its verdict and outputs");
    run->add_option("scenario", scenario_path, "scenario YAML file")->required();
    run->add_option("--out", ro.out_dir, "output directory (must not hold a run already); default out/NAME-TIME");
    run->add_option("--iface", ro.iface, "CAN interface, or 'virtual' for the in-process bus")->capture_default_str();
    run->add_option("--mode", mode_override, "lockstep | realtime (overrides the scenario)")
        ->check(CLI::IsMember({"lockstep", "realtime"}));
    run->add_option("--controller", ro.controller, "spawn: start the controller node; external: a board on the bus")
        ->check(CLI::IsMember({"spawn", "external"}))
        ->capture_default_str();
    run->add_option("--node-exe", ro.node_exe, "controller node executable for --controller spawn")->capture_default_str();
    run->add_option("--ready-timeout", ro.ready_timeout_s, "seconds to wait for the controller's first answer")
        ->check(CLI::Range(0.1, 600.0))
        ->capture_default_str();
    bool quiet = false;
    run->add_flag("--quiet", quiet, "no progress line");
    bool no_plots = false;
    run->add_flag("--no-plots", no_plots, "skip the gnuplot PNGs");
    run->add_option("--rt-priority", ro.rt_priority, "realtime: run the bench under SCHED_FIFO at this priority (needs CAP_SYS_NICE)")
        ->check(CLI::Range(1, 99));
    run->add_flag("--mlockall", ro.mlock, "realtime: lock the bench's memory (mlockall)");
    run->add_option("--cpu", ro.cpu, "realtime: pin the bench to this CPU")->check(CLI::Range(0, 1023));

    std::string sweep_path;
    hilbench::bench::SweepOptions so;
    std::string sweep_ifaces = "virtual";
    auto* sweep = app.add_subcommand("sweep",
        "Run a scenario over a parameter grid or Monte Carlo seeds with parallel workers; writes sweep.csv and sweep_summary.json");
    sweep->add_option("sweep", sweep_path, "sweep YAML file (scenarios/README.md, Sweeps)")->required();
    sweep->add_option("--out", so.out_dir, "output directory; default out/NAME-TIME");
    sweep->add_option("--workers", so.workers, "parallel runs")->check(CLI::Range(1, 64))->capture_default_str();
    sweep->add_option("--iface", sweep_ifaces,
        "'virtual', or a comma-separated list of CAN interfaces, one per worker (vcan0,vcan1)")->capture_default_str();
    bool sweep_quiet = false;
    sweep->add_flag("--quiet", sweep_quiet, "no progress line");

    hilbench::bench::PerfOptions po;
    po.source_dir = HILBENCH_SOURCE_DIR_DEFAULT;
    po.node_exe = HILBENCH_NODE_EXE_DEFAULT;
    auto* perf = app.add_subcommand("perf",
        "Measure the loop against the transport floor, throughput, realtime latency, bus load and sweep scaling; "
        "writes perf.json and perf.md");
    perf->add_option("--iface", po.iface, "CAN interface (vcan0 in the VM, or a real adapter)")->capture_default_str();
    perf->add_option("--out", po.out_dir, "output directory; default out/perf-TIME");
    perf->add_option("--realtime-s", po.realtime_s, "length of each realtime run, s")->check(CLI::Range(1.0, 3600.0))->capture_default_str();
    perf->add_option("--floor-periods", po.floor_periods, "ping-pong periods for the transport floor")
        ->check(CLI::Range(100, 1000000))->capture_default_str();
    perf->add_option("--source-dir", po.source_dir, "the hilbench checkout (for scenarios/perf)")->capture_default_str();
    bool perf_no_sweeps = false;
    perf->add_flag("--no-sweeps", perf_no_sweeps, "skip the sweep-scaling measurement");
    perf->add_option("--rt-priority", po.rt_priority, "realtime runs under SCHED_FIFO at this priority")->check(CLI::Range(1, 99));
    perf->add_flag("--mlockall", po.mlock, "realtime runs with mlockall");
    perf->add_option("--cpu", po.cpu, "realtime runs pinned to this CPU")->check(CLI::Range(0, 1023));

    std::string pp_iface = "vcan0";
    int pp_idle = 3000, pp_parent = 0;
    auto* perf_peer = app.add_subcommand("perf-peer", "The peer side of 'perf' (started by it)");
    perf_peer->add_option("--iface", pp_iface, "CAN interface");
    perf_peer->add_option("--idle-timeout-ms", pp_idle, "exit after this long without a SYNC")->check(CLI::Range(1, 600000));
    perf_peer->add_option("--parent", pp_parent, "exit when this process dies");

    double kp = 0, delay = 0, beta = 4;
    auto* tune = app.add_subcommand("tune",
        "PID gains from an integrator-plus-delay model G(s) = Kp e^(-ds)/s by the paper's eq. (23); prints JSON");
    tune->add_option("--kp", kp, "integrator gain Kp (dimensionless)")->required()->check(CLI::Range(1e-9, 1e9));
    tune->add_option("--delay", delay, "delay d, s")->required()->check(CLI::Range(1e-9, 1e9));
    tune->add_option("--beta", beta, "performance parameter beta (closed-loop time constant beta*d)")
        ->capture_default_str()
        ->check(CLI::Range(1e-9, 1e9));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 exits 0 for --help and 106/109... for errors; map every error to 2.
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    if (*version) {
        std::printf("hilbench %s, plant model %s\n", HILBENCH_VERSION, hilbench::plant::model_version());
        return 0;
    }
    if (*run) {
        hilbench::bench::Scenario sc;
        try {
            sc = hilbench::bench::load_scenario(scenario_path);
        } catch (const hilbench::config::ConfigError& e) {
            std::fprintf(stderr, "hilbench run: bad scenario: %s\n", e.what());
            return 2;
        }
        if (!mode_override.empty()) sc.mode = mode_override;
        if (ro.out_dir.empty()) {
            char stamp[32];
            const std::time_t now = std::time(nullptr);
            std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::gmtime(&now));
            ro.out_dir = "out/" + sc.name + "-" + stamp;
        }
        ro.progress = !quiet;
        ro.plots = !no_plots;
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, nullptr);
        sigaction(SIGTERM, &sa, nullptr);
        const auto r = hilbench::bench::run_scenario(sc, ro, g_stop);
        print_verdict(sc, ro, r);
        return r.exit_code;
    }
    if (*sweep) {
        hilbench::bench::Sweep sw;
        try {
            sw = hilbench::bench::load_sweep(sweep_path);
        } catch (const hilbench::config::ConfigError& e) {
            std::fprintf(stderr, "hilbench sweep: bad sweep file: %s\n", e.what());
            return 2;
        }
        so.ifaces.clear();
        for (std::size_t a = 0; a <= sweep_ifaces.size();) {
            const std::size_t c = std::min(sweep_ifaces.find(',', a), sweep_ifaces.size());
            if (c > a) so.ifaces.push_back(sweep_ifaces.substr(a, c - a));
            a = c + 1;
        }
        const bool all_virtual = so.ifaces.size() == 1 && so.ifaces[0] == "virtual";
        if (!all_virtual && static_cast<int>(so.ifaces.size()) < so.workers) {
            std::fprintf(stderr, "hilbench sweep: %d workers need %d CAN interfaces (one each), got %zu\n", so.workers,
                         so.workers, so.ifaces.size());
            return 2;
        }
        if (so.out_dir.empty()) {
            char stamp[32];
            const std::time_t now = std::time(nullptr);
            std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::gmtime(&now));
            so.out_dir = "out/" + sw.name + "-" + stamp;
        }
        so.hilbench_exe = self_executable();
        so.progress = !sweep_quiet;
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, nullptr);
        sigaction(SIGTERM, &sa, nullptr);
        try {
            return hilbench::bench::run_sweep(sw, so, g_stop);
        } catch (const hilbench::config::ConfigError& e) {
            std::fprintf(stderr, "hilbench sweep: %s\n", e.what());
            return 2;
        }
    }
    if (*perf_peer) {
        return hilbench::bench::perf_peer(pp_iface, pp_idle, pp_parent);
    }
    if (*perf) {
        if (po.out_dir.empty()) {
            char stamp[32];
            const std::time_t now = std::time(nullptr);
            std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::gmtime(&now));
            po.out_dir = std::string("out/perf-") + stamp;
        }
        po.self_exe = self_executable();
        po.sweeps = !perf_no_sweeps;
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, nullptr);
        sigaction(SIGTERM, &sa, nullptr);
        return hilbench::bench::run_perf(po, g_stop);
    }
    if (*tune) {
        if (!std::isfinite(kp) || !std::isfinite(delay) || !std::isfinite(beta)) {
            std::fprintf(stderr, "hilbench tune: --kp, --delay and --beta must be finite\n");
            return 2;
        }
        const auto g = hilbench::controller::tune_from_ipd(hilbench::controller::IpdModel{kp, delay}, beta);
        const nlohmann::json out = {{"Kc", g.Kc}, {"tauI_s", g.tauI_s}, {"tauD_s", g.tauD_s}};
        std::printf("%s\n", out.dump().c_str());
        return 0;
    }
    if (*peer) {
        return hilbench::bench::smoke_peer(peer_iface, peer_frames, idle_ms);
    }
    if (*smoke) {
        const auto r = hilbench::bench::run_smoke(iface, frames, self_executable());
        std::printf("SocketCAN smoke exchange on %s (two processes, project socket code)\n", iface.c_str());
        std::printf("  %-28s %s\n", "verdict", r.ok ? "PASS" : "FAIL");
        std::printf("  %-28s %u\n", "requests sent", r.sent);
        std::printf("  %-28s %u\n", "good replies received", r.received);
        std::printf("  %-28s %u\n", "requests seen by peer", r.peer_count);
        std::printf("  %-28s %u / %u\n", "bad IDs / bad payloads", r.bad_id, r.bad_payload);
        std::printf("  %-28s %.0f / %.0f / %.0f\n", "round trip us min/med/max", r.rtt_us_min, r.rtt_us_median,
                    r.rtt_us_max);
        if (!r.ok) {
            std::printf("  %-28s %s\n", "error", r.error.c_str());
            return r.peer_exit == -1 && r.sent == 0 ? 3 : 1;
        }
        return 0;
    }
    return 2;
}
