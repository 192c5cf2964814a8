// hilbench: the bench's command-line entry point. main() declares the
// subcommands; each one runs in its own small function below.
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "hilbench/bench/calibrate.hpp"
#include "hilbench/bench/perf.hpp"
#include "hilbench/bench/runner.hpp"
#include "hilbench/bench/schemas.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/smoke.hpp"
#include "hilbench/bench/sweep.hpp"
#include "hilbench/common/mapped_log.hpp"
#include "hilbench/common/run_dir.hpp"
#include "hilbench/common/stop_signal.hpp"
#include "hilbench/config/config_error.hpp"
#include "hilbench/controller/autotune.hpp"
#include "hilbench/plant_model/version.hpp"

namespace {

// An option whose values are an enum's names: checked against the table,
// listed in --help, parsed by it.
template <class E, std::size_t N>
CLI::Option* add_enum_option(CLI::App* app, const std::string& name, E& target, const hilbench::EnumName<E> (&table)[N],
                             const std::string& help) {
    auto* o = app->add_option_function<std::string>(
        name, [&target, &table](const std::string& s) { target = *hilbench::enum_parse(table, s); }, help);
    o->check(CLI::IsMember(hilbench::enum_names(table)));
    o->default_str(hilbench::enum_name(table, target));
    return o;
}


using namespace hilbench;

std::string self_executable() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return {};
    buf[n] = '\0';
    return buf;
}

struct SmokeArgs {
    std::string iface = "vcan0";
    std::uint32_t frames = 100;
};
struct PeerArgs {
    std::string iface = "vcan0";
    std::uint32_t frames = 100;
    int idle_ms = 5000;
};
struct RunArgs {
    std::string scenario;
    bench::RunOptions ro;
    std::optional<bench::Scenario::Mode> mode_override;
    bool quiet = false, no_plots = false, validate_only = false;
    std::string iface;  // --iface as given; empty: the default for the controller (below)
    std::string inproc = "inline";
    long fixed_runs = 0;  // > 0: --fixed-runs
    long seed_run = -1;   // >= 0: --seed-run
    mapped_log::Io log_io = mapped_log::Io::kKeeper;
    CLI::Option* live = nullptr;  // --live, with or without its address
};
struct SweepArgs {
    std::string file;
    // --engine slurm's options, to tell one given from its default (the sweep file's slurm: block fills the rest)
    CLI::Option *partition = nullptr, *time = nullptr, *cpus = nullptr, *licenses = nullptr, *chunk = nullptr, *sbatch = nullptr;
    bench::SweepOptions so;
    std::string ifaces = bench::kVirtualIface;
    bool quiet = false, validate_only = false;
};
struct CampaignArgs {
    std::string dir, file;
    long chunk = -1, chunk_size = 0;
    bench::SweepOptions so;
};

struct PerfArgs {
    bench::PerfOptions po;
    bool no_sweeps = false;
};
struct PerfPeerArgs {
    std::string iface = "vcan0";
    int idle_ms = 3000, parent = 0;
};
struct TuneArgs {
    double kp = 0, delay = 0, beta = 4;
    double kc = 0, taui = 0, taud = 0;  // gains to judge beside eq. (23)'s; 0: none given
};
struct CalibrateArgs {
    bench::CalibrateOptions co;
    double re = -0.1029, im = -0.3324;
    std::vector<std::string> fit;
    long long first_seed = 1;
    bool quiet = false;
};

int cmd_run(RunArgs& a) {
    // --iface's default depends on the controller: the bench's vcan0, or a
    // new SLCAN interface per bench process for the emulated board (runs in
    // parallel do not collide).
    if (a.iface.empty()) a.iface = a.ro.firmware() ? "hbfw" + std::to_string(::getpid()) : "vcan0";
    a.ro.iface = a.iface;
    if (a.ro.firmware()) {
        if (a.ro.in_process()) {
            std::fprintf(stderr, "hilbench run: --controller firmware needs a CAN interface name for the board's SLCAN link, not 'virtual'\n");
            return 2;
        }
    }
    if (a.ro.in_process() && a.ro.controller == bench::ControllerProcess::kExternal) {
        // The virtual bus lives in this process: nothing external can be on it.
        std::fprintf(stderr, "hilbench run: --controller external needs a CAN interface; --iface virtual runs the node in process\n");
        return 2;
    }
    bench::Scenario sc;
    try {
        sc = bench::load_scenario(a.scenario);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench run: bad scenario: %s\n", e.what());
        return 2;
    }
    if (a.validate_only) {
        std::printf("hilbench run: %s is a valid scenario\n", a.scenario.c_str());
        return 0;
    }
    if (a.mode_override) {
        sc.mode = *a.mode_override;
    }
    if ((a.fixed_runs > 0 || a.seed_run >= 0) && !sc.statistics) {
        std::fprintf(stderr, "hilbench run: --fixed-runs and --seed-run need a scenario with a statistics block\n");
        return 2;
    }
    if (a.fixed_runs > 0 && a.seed_run >= 0) {
        std::fprintf(stderr, "hilbench run: --fixed-runs and --seed-run exclude each other\n");
        return 2;
    }
    if (a.fixed_runs > 0) sc.statistics->max_runs = sc.statistics->batch = a.fixed_runs;
    if (a.seed_run >= 0) {
        if (a.seed_run >= sc.statistics->max_runs) {
            std::fprintf(stderr, "hilbench run: --seed-run %ld: the scenario flies runs 0 to %ld\n", a.seed_run,
                         sc.statistics->max_runs - 1);
            return 2;
        }
        sc = bench::with_run_seeds(sc, a.seed_run);
        sc.statistics.reset();
    }
    if (a.ro.out_dir.empty()) a.ro.out_dir = run_dir::default_name(sc.name);
    a.ro.progress = !a.quiet;
    a.ro.inproc_threaded = a.inproc == "threaded";
    a.ro.plots = !a.no_plots;
    if (a.live != nullptr && a.live->count() > 0 && a.ro.live.empty()) a.ro.live = bench::kDefaultLiveAddress;
    mapped_log::Log::set_default_io(a.log_io);
    const auto r = bench::run_scenario(sc, a.ro, stop_signal::install());
    bench::print_verdict(sc, a.ro.out_dir, a.ro.iface, r);
    return r.exit_code;
}

std::vector<std::string> split_commas(const std::string& s) {
    std::vector<std::string> out;
    for (std::size_t a = 0; a <= s.size();) {
        const std::size_t c = std::min(s.find(',', a), s.size());
        if (c > a) out.push_back(s.substr(a, c - a));
        a = c + 1;
    }
    return out;
}

int cmd_sweep_plan(CampaignArgs& a) {
    bench::Sweep sw;
    try {
        sw = bench::load_sweep(a.file);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench sweep-plan: bad sweep file: %s\n", e.what());
        return 2;
    }
    const long n = bench::sweep_runs(sw);
    const long chunk = a.chunk_size > 0 ? a.chunk_size : bench::default_chunk_size(n, bench::kSlurmDefaultMaxArraySize);
    std::string err;
    if (const int rc = bench::plan_campaign(sw, a.dir, chunk, err); rc != 0) {
        std::fprintf(stderr, "hilbench sweep-plan: %s\n", err.c_str());
        return rc;
    }
    std::printf("campaign %s: %ld runs in %ld chunks of %ld in %s\n", sw.name.c_str(), n, (n + chunk - 1) / chunk, chunk,
                a.dir.c_str());
    return 0;
}

int cmd_sweep(SweepArgs& a) {
    bench::Sweep sw;
    try {
        sw = bench::load_sweep(a.file);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench sweep: bad sweep file: %s\n", e.what());
        return 2;
    }
    if (a.validate_only) {
        try {
            bench::validate_sweep_runs(sw);
        } catch (const config::ConfigError& e) {
            std::fprintf(stderr, "hilbench sweep: %s\n", e.what());
            return 2;
        }
        std::printf("hilbench sweep: %s and its runs are valid\n", a.file.c_str());
        return 0;
    }
    a.so.ifaces = split_commas(a.ifaces);
    const bool all_virtual = a.so.ifaces.size() == 1 && a.so.ifaces[0] == bench::kVirtualIface;
    if (!all_virtual && static_cast<int>(a.so.ifaces.size()) < a.so.workers) {
        std::fprintf(stderr, "hilbench sweep: %d workers need %d CAN interfaces (one each), got %zu\n", a.so.workers,
                     a.so.workers, a.so.ifaces.size());
        return 2;
    }
    if (a.so.out_dir.empty()) a.so.out_dir = run_dir::default_name(sw.name);
    a.so.hilbench_exe = self_executable();
    a.so.progress = !a.quiet;
    if (a.so.engine == bench::SweepEngine::kSlurm && (!all_virtual || !a.so.pool)) {
        std::fprintf(stderr, "hilbench sweep: --engine slurm runs each chunk on the node's own pool, in process "
                             "(--iface virtual); a CAN interface or --process-per-run is for the local engine\n");
        return 2;
    }
    // The sweep file's slurm: block, where the command line gave nothing.
    auto& so = a.so.slurm;
    if (a.partition->count() == 0) so.partition = sw.slurm.partition;
    if (a.time->count() == 0) so.time_limit = sw.slurm.time_limit;
    if (a.licenses->count() == 0) so.licenses = sw.slurm.licenses;
    if (a.cpus->count() == 0 && sw.slurm.cpus_per_task > 0) so.cpus_per_task = sw.slurm.cpus_per_task;
    if (a.chunk->count() == 0) so.chunk_size = sw.slurm.chunk_size;
    if (a.sbatch->count() == 0) so.sbatch_args = sw.slurm.sbatch_args;
    try {
        if (a.so.engine == bench::SweepEngine::kSlurm) return bench::run_sweep_slurm(sw, a.so, stop_signal::install());
        return bench::run_sweep(sw, a.so, stop_signal::install());
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "hilbench sweep: %s\n", e.what());
        return 2;
    }
}

int cmd_perf(PerfArgs& a) {
    if (a.po.out_dir.empty()) a.po.out_dir = run_dir::default_name("perf");
    a.po.self_exe = self_executable();
    a.po.sweeps = !a.no_sweeps;
    return bench::run_perf(a.po, stop_signal::install());
}

nlohmann::json margin_json(const controller::IpdModel& m, const controller::PidTuning& g) {
    const auto pm = controller::phase_margin(m, g);
    nlohmann::json j = {{"Kc", g.Kc}, {"tauI_s", g.tauI_s}, {"tauD_s", g.tauD_s}};
    if (pm.found) {
        j["phase_margin_deg"] = pm.phase_margin_deg;
        j["crossover_radps"] = pm.crossover_radps;
    } else {
        j["phase_margin_deg"] = nullptr;
    }
    return j;
}

int cmd_tune(const TuneArgs& a) {
    if (!std::isfinite(a.kp) || !std::isfinite(a.delay) || !std::isfinite(a.beta)) {
        std::fprintf(stderr, "hilbench tune: --kp, --delay and --beta must be finite\n");
        return 2;
    }
    const bool given = a.kc != 0.0 || a.taui != 0.0 || a.taud != 0.0;
    if (given && !(a.kc > 0.0 && a.taui > 0.0 && a.taud >= 0.0 && std::isfinite(a.kc + a.taui + a.taud))) {
        std::fprintf(stderr, "hilbench tune: --kc and --taui must be > 0 and --taud >= 0, all three given together\n");
        return 2;
    }
    const controller::IpdModel m{a.kp, a.delay};
    nlohmann::json out = margin_json(m, controller::tune_from_ipd(m, a.beta));
    if (given) out["given"] = margin_json(m, controller::PidTuning{a.kc, a.taui, a.taud});
    std::printf("%s\n", out.dump().c_str());
    return 0;
}

int cmd_calibrate(CalibrateArgs& a) {
    a.co.target_G = {a.re, a.im};
    a.co.progress = !a.quiet;
    if (a.first_seed < 0) {
        std::fprintf(stderr, "hilbench calibrate: --first-seed must be >= 0\n");
        return 2;
    }
    a.co.first_seed = static_cast<std::uint64_t>(a.first_seed);
    for (const auto& f : a.fit) {
        bench::FitParameter p;
        std::string err;
        if (!bench::parse_fit_parameter(f, p, err)) {
            std::fprintf(stderr, "hilbench calibrate: --fit %s\n", err.c_str());
            return 2;
        }
        a.co.params.push_back(p);
    }
    if (a.co.work_dir.empty()) a.co.work_dir = run_dir::default_name("calibrate");
    return bench::run_calibrate(a.co, stop_signal::install());
}

CLI::App* add_calibrate(CLI::App& app, CalibrateArgs& a) {
    auto* c = app.add_subcommand("calibrate",
        "Fit vehicle keys so that a scenario, flown over many seeds, reproduces a target (the relay test's G(jw1) "
        "and period, or an attitude MSE); reports the interval each key is pinned to, and writes a vehicle file");
    c->add_option("scenario", a.co.scenario, "the experiment: a relay_autotune scenario, or with --target-mse one with attitude references")->required();
    c->add_option("--out", a.co.out_vehicle, "vehicle file to write (its folder must exist; an existing file needs --force)")->required();
    c->add_flag("--force", a.co.force, "replace an existing --out");
    c->add_option("--vehicle", a.co.base_vehicle, "base vehicle file (default: the scenario's)");
    c->add_option("--name", a.co.name, "the written vehicle's name (default: the base's)");
    c->add_option("--provenance", a.co.provenance, "how to regenerate the fit, for the written file's comment (default: this command as typed)");
    c->add_option("--target-re", a.re, "Re G(jw1) (default: the paper's, section 4.2)")->capture_default_str();
    c->add_option("--target-im", a.im, "Im G(jw1)")->capture_default_str();
    c->add_option("--target-period", a.co.target_period_s, "oscillation period, s")->capture_default_str()->check(CLI::Range(1e-3, 1e3));
    c->add_option("--target-mse", a.co.target_mse_deg2, "an attitude MSE target, deg^2, instead of the relay test's (e.g. Table 1's PID: 21.42)")
        ->check(CLI::Range(1e-9, 1e6));
    c->add_option("--fit", a.fit, "key=lo:hi, repeatable (default: attitude_path_lag_s=0:0.15)");
    c->add_option("--grid", a.co.grid_points, "grid points per parameter (default: 9 for one key, 6 for two, 4 for more)")->check(CLI::Range(2, 50));
    c->add_option("--scan", a.co.scan_points, "points per parameter of the profile after the search")->check(CLI::Range(2, 200))->capture_default_str();
    c->add_option("--max-evaluations", a.co.max_evaluations, "candidates at most")->check(CLI::Range(1, 100000))->capture_default_str();
    c->add_option("--seeds", a.co.seeds, "runs per candidate, averaged; their spread is the noise the fit is judged by")->check(CLI::Range(2, 1000))->capture_default_str();
    c->add_option("--first-seed", a.first_seed, "the candidates' seeds are first .. first + seeds - 1 (predictions should use others)")->capture_default_str();
    c->add_option("--work-dir", a.co.work_dir, "scratch directory for the runs and calibration.json (must not exist); default out/calibrate-TIME");
    c->add_flag("--quiet", a.quiet, "no line per evaluation");
    return c;
}

int cmd_smoke(const SmokeArgs& a) {
    const auto r = bench::run_smoke(a.iface, a.frames, self_executable());
    std::printf("SocketCAN smoke exchange on %s (two processes, project socket code)\n", a.iface.c_str());
    std::printf("  %-28s %s\n", "verdict", r.ok ? "PASS" : "FAIL");
    std::printf("  %-28s %u\n", "requests sent", r.sent);
    std::printf("  %-28s %u\n", "good replies received", r.received);
    std::printf("  %-28s %u\n", "requests seen by peer", r.peer_count);
    std::printf("  %-28s %u / %u\n", "bad IDs / bad payloads", r.bad_id, r.bad_payload);
    std::printf("  %-28s %.0f / %.0f / %.0f\n", "round trip us min/med/max", r.rtt_us_min, r.rtt_us_median, r.rtt_us_max);
    if (!r.ok) {
        std::printf("  %-28s %s\n", "error", r.error.c_str());
        return r.peer_exit == -1 && r.sent == 0 ? 3 : 1;
    }
    return 0;
}

CLI::App* add_run(CLI::App& app, RunArgs& a) {
    a.ro.node_exe = HILBENCH_NODE_EXE_DEFAULT;
    auto* run = app.add_subcommand("run", "Run one scenario closed-loop over CAN and write its verdict and outputs");
    run->add_option("scenario", a.scenario, "scenario YAML file")->required();
    run->add_option("--out", a.ro.out_dir, "output directory (must not hold a run already); default out/NAME-TIME");
    run->add_option("--iface", a.iface,
                    "CAN interface, or 'virtual' for the in-process bus (default vcan0); with --controller firmware, "
                    "the name of the SLCAN interface the emulated board creates (default hbfwPID)");
    run->add_option_function<std::string>(
           "--mode", [&a](const std::string& m) { a.mode_override = enum_parse(bench::kModeNames, m); },
           "overrides the scenario's mode")
        ->check(CLI::IsMember(enum_names(bench::kModeNames)));
    add_enum_option(run, "--controller", a.ro.controller, bench::kControllerProcessNames,
                    "spawn: start the controller node; firmware: start the controller firmware on the emulated "
                    "board (QEMU netduinoplus2, SLCAN); external: a board on the bus");
    a.ro.firmware_elf = HILBENCH_FIRMWARE_ELF_DEFAULT;
    a.ro.board_launcher = HILBENCH_BOARD_LAUNCHER_DEFAULT;
    run->add_option("--firmware-elf", a.ro.firmware_elf, "firmware image for --controller firmware")->capture_default_str();
    run->add_option("--board-launcher", a.ro.board_launcher, "emulated-board script for --controller firmware")
        ->capture_default_str();
    run->add_option("--node-exe", a.ro.node_exe, "controller node executable for --controller spawn")->capture_default_str();
    run->add_option("--inproc", a.inproc, "--iface virtual: inline (the node called in the bench's thread) or "
                                          "threaded (the node on its own thread behind the virtual bus)")
        ->check(CLI::IsMember({"inline", "threaded"}))
        ->capture_default_str();
    add_enum_option(run, "--plant-integration", a.ro.plant_integration, bench::kPlantIntegrationNames,
                    "continuous (held inputs, and the body rate and Euler angles they build up, in closed form; CVODE "
                    "across periods), continuous-rate (the same with the body rate's held part alone) or restart "
                    "(CVODE re-initialised every period; slower, kept to compare against)");
    add_enum_option(run, "--plant-vector-ops", a.ro.plant_vector_ops, bench::kVectorOpsNames,
                    "continuous: CVODE's vector operations at the state's fixed length (fixed) or SUNDIALS' serial "
                    "ones (serial: the baseline; the results are bit-identical)");
    a.live = run->add_option("--live", a.ro.live,
                             std::string("serve the run live over the Foxglove WebSocket protocol on ADDR:PORT (default ") +
                                 bench::kDefaultLiveAddress + ", loopback; docs/live.md)")
                 ->expected(0, 1);
    run->add_option("--live-wait", a.ro.live_wait_s,
                    "--live: before the first period, wait up to this many seconds for a client to subscribe")
        ->check(CLI::Range(0.0, 3600.0));
    run->add_option("--pace", a.ro.pace,
                    "lockstep: fly at this many times real time (1 = wall-clock speed), for a person watching --live")
        ->check(CLI::Range(0.001, 1e6));
    add_enum_option(run, "--log-format", a.ro.log_format, bench::kLogFormatNames,
                    "the per-period signals as signals.csv, signals.mcap (MCAP, JSON messages on the live stream's "
                    "channels, with bus.log's frames and the injected faults; docs/live.md) or both");
    add_enum_option(run, "--log-io", a.log_io, mapped_log::kIoNames,
                    "how signals.csv and bus.log are written: keeper (a forked keeper formats and writes them), "
                    "mapped (formatted in the loop into a shared mapping) or write (write(2) at every commit); the "
                    "last two to compare against, the files are the same");
    run->add_option("--plant-rtol", a.ro.plant_rtol, "the plant's CVODE relative tolerance (absolute: rtol * 1e-3)")
        ->check(CLI::Range(1e-13, 1e-2))
        ->capture_default_str();
    run->add_option("--node-iface", a.ro.node_iface,
                    "--controller spawn: the node's interface, when it is not the bench's (e.g. bench on can0, node "
                    "on can1: two adapters on one bus)");
    run->add_option("--board-timeout", a.ro.board_timeout_s,
                    "--controller firmware: seconds to wait for the emulated board's SLCAN link")
        ->check(CLI::Range(1.0, 3600.0))
        ->capture_default_str();
    run->add_option("--ready-timeout", a.ro.ready_timeout_s, "seconds to wait for the controller's first answer")
        ->check(CLI::Range(0.1, 600.0))
        ->capture_default_str();
    run->add_option("--jobs", a.ro.jobs, "a statistical scenario on the virtual bus: runs flown at once (default: every usable CPU)")
        ->check(CLI::Range(1, 256));
    run->add_option("--fixed-runs", a.fixed_runs,
                    "a statistical scenario: fly exactly this many seeds and judge once (one look), not sequentially")
        ->check(CLI::Range(1, 100000));
    run->add_option("--seed-run", a.seed_run,
                    "a statistical scenario: fly only run I (0-based) of its seeds, as a plain run with every output")
        ->check(CLI::Range(0, 99999));
    run->add_flag("--quiet", a.quiet, "no progress line");
    run->add_flag("--no-plots", a.no_plots, "skip the gnuplot PNGs");
    run->add_flag("--validate-only", a.validate_only, "only load and check the scenario and its files (exit 0 or 2); run nothing");
    run->add_option("--rt-priority", a.ro.rt_priority, "realtime: run the bench under SCHED_FIFO at this priority (needs CAP_SYS_NICE)")
        ->check(CLI::Range(1, 99));
    run->add_flag("--mlockall", a.ro.mlock, "realtime: lock the bench's memory (mlockall)");
    run->add_option("--cpu", a.ro.cpu, "realtime: pin the bench to this CPU")->check(CLI::Range(0, 1023));
    return run;
}

CLI::App* add_sweep(CLI::App& app, SweepArgs& a) {
    auto* sweep = app.add_subcommand("sweep",
        "Run a scenario over a parameter grid or Monte Carlo seeds with parallel workers; writes sweep.csv and sweep_summary.json");
    sweep->add_option("sweep", a.file, "sweep YAML file (scenarios/README.md, Sweeps)")->required();
    sweep->add_option("--out", a.so.out_dir, "output directory; default out/NAME-TIME");
    sweep->add_option("--workers", a.so.workers, "parallel runs")->check(CLI::Range(1, 64))->capture_default_str();
    sweep->add_option("--iface", a.ifaces,
        "'virtual', or a comma-separated list of CAN interfaces, one per worker (vcan0,vcan1)")->capture_default_str();
    sweep->add_flag("--quiet", a.quiet, "no progress line");
    sweep->add_flag_callback("--process-per-run", [&a] { a.so.pool = false; },
                             "start a `hilbench run` process per run (slower, kept to compare against) instead of one "
                             "worker process per worker that runs its runs one after another");
    sweep->add_flag("--validate-only", a.validate_only, "only check the sweep file and every run it generates (exit 0 or 2)");
    add_enum_option(sweep, "--engine", a.so.engine, bench::kSweepEngineNames,
                    "local: this machine's worker pool; slurm: a campaign of Slurm array tasks (docs/campaigns.md)");
    auto& so = a.so.slurm;
    a.chunk = sweep->add_option("--chunk-size", so.chunk_size, "runs per chunk (a Slurm array task; default: at least 1000, at most 1001 chunks, within MaxArraySize)")
        ->check(CLI::Range(1L, 100000000L));
    a.partition = sweep->add_option("--partition", so.partition, "slurm: the partition (default: the cluster's)");
    a.time = sweep->add_option("--time", so.time_limit, "slurm: each chunk's time limit, as sbatch --time takes it");
    a.cpus = sweep->add_option("--cpus-per-task", so.cpus_per_task, "slurm: CPUs a chunk gets, and the workers it runs")
        ->check(CLI::Range(1, 256))->capture_default_str();
    a.licenses = sweep->add_option("--licenses", so.licenses, "slurm: licenses each chunk holds, e.g. board:1 for runs on the one board");
    a.sbatch = sweep->add_option("--sbatch-arg", so.sbatch_args, "slurm: another sbatch option, as sbatch takes it (repeatable)");
    sweep->add_flag_callback("--no-wait", [&so] { so.wait = false; }, "slurm: submit, print the job ids and return");
    sweep->add_flag("--keep-all", a.so.keep_all, "every run keeps its full outputs (default: failing runs and the 10 worst passing ones)");
    return sweep;
}

void add_campaign(CLI::App& app, CampaignArgs& a, CLI::App** plan, CLI::App** chunk, CLI::App** aggregate) {
    *plan = app.add_subcommand("sweep-plan",
        "Plan a sweep as a campaign (docs/campaigns.md) without running it: every grid point checked, campaign.json and plan.csv");
    (*plan)->add_option("sweep", a.file, "sweep YAML file")->required();
    (*plan)->add_option("--out", a.dir, "the campaign's folder (must not hold a sweep)")->required();
    (*plan)->add_option("--chunk-size", a.chunk_size, "runs per chunk (default: at least 1000, at most 1001 chunks)")
        ->check(CLI::Range(1L, 100000000L));
    *chunk = app.add_subcommand("sweep-run-chunk",
        "Run a chunk of a campaign (docs/campaigns.md): its runs without a result, on the local pool; without --chunk, every chunk's");
    (*chunk)->add_option("dir", a.dir, "the campaign's folder (holds campaign.json)")->required();
    (*chunk)->add_option("--chunk", a.chunk, "the chunk, 0-based (a Slurm array task's SLURM_ARRAY_TASK_ID); default: every chunk, in turn")
        ->check(CLI::Range(0L, 100000000L));
    (*chunk)->add_option("--workers", a.so.workers, "parallel runs")->check(CLI::Range(1, 256))->capture_default_str();
    (*chunk)->add_flag("--keep-all", a.so.keep_all, "every run keeps its full outputs");
    *aggregate = app.add_subcommand("sweep-aggregate",
        "Merge a campaign's finished runs into sweep.csv, sweep_summary.json and results.db; name the runs missing (exit 1)");
    (*aggregate)->add_option("dir", a.dir, "the campaign's folder (holds campaign.json)")->required();
}

CLI::App* add_perf(CLI::App& app, PerfArgs& a) {
    a.po.source_dir = HILBENCH_SOURCE_DIR_DEFAULT;
    a.po.node_exe = HILBENCH_NODE_EXE_DEFAULT;
    auto* perf = app.add_subcommand("perf",
        "Measure the loop against the transport floor, throughput, realtime latency, bus load and sweep scaling; "
        "writes perf.json and perf.md");
    perf->add_option("--iface", a.po.iface, "CAN interface (vcan0 in the VM, or a real adapter)")->capture_default_str();
    perf->add_option("--out", a.po.out_dir, "output directory; default out/perf-TIME");
    perf->add_option("--realtime-s", a.po.realtime_s, "length of each realtime run, s")->check(CLI::Range(1.0, 3600.0))->capture_default_str();
    perf->add_option("--floor-periods", a.po.floor_periods, "ping-pong periods for the transport floor")
        ->check(CLI::Range(100, 1000000))->capture_default_str();
    perf->add_option("--lockstep-periods", a.po.lockstep_periods,
                     "periods of each lockstep run (default: the scenario's, 2000); a smoke test needs fewer")
        ->check(CLI::Range(100, 1000000));
    perf->add_option("--source-dir", a.po.source_dir, "the hilbench checkout (for scenarios/perf)")->capture_default_str();
    perf->add_flag("--no-sweeps", a.no_sweeps, "skip the sweep-scaling measurement");
    perf->add_option("--sweep-rounds", a.po.sweep_rounds,
                     "interleaved rounds of the sweep measurement (pooled and a process per run, 1 and 2 workers, "
                     "and 1 pooled worker held to each of the first two CPUs in turn); "
                     "medians; a smoke test needs one")
        ->check(CLI::Range(1, 99))
        ->capture_default_str();
    perf->add_option("--telemetry-runs", a.po.telemetry_runs,
                     "in process: runs of scenarios/paper/table1_proposed.yaml with signals.csv only and with "
                     "signals.mcap too, interleaved (medians; 0 leaves the section out)")
        ->check(CLI::Range(0, 99))
        ->capture_default_str();
    perf->add_option("--rt-priority", a.po.rt_priority, "realtime runs under SCHED_FIFO at this priority")->check(CLI::Range(1, 99));
    perf->add_flag("--mlockall", a.po.mlock, "realtime runs with mlockall");
    perf->add_option("--cpu", a.po.cpu, "realtime runs pinned to this CPU")->check(CLI::Range(0, 1023));
    return perf;
}

CLI::App* add_small(CLI::App& app, SmokeArgs& sm, PeerArgs& pe, PerfPeerArgs& pp, TuneArgs& tu, CLI::App** peer,
                    CLI::App** perf_peer, CLI::App** tune) {
    auto* smoke = app.add_subcommand("smoke", "Exchange frames with a peer process over a CAN interface and check them");
    smoke->add_option("--iface", sm.iface, "CAN interface")->capture_default_str();
    smoke->add_option("--frames", sm.frames, "number of request/reply pairs")->check(CLI::Range(1, 65535))->capture_default_str();
    *peer = app.add_subcommand("smoke-peer", "The peer side of 'smoke' (started by it)");
    (*peer)->add_option("--iface", pe.iface, "CAN interface")->capture_default_str();
    (*peer)->add_option("--frames", pe.frames, "requests to answer")->check(CLI::Range(1, 65535));
    (*peer)->add_option("--idle-timeout-ms", pe.idle_ms, "give up after this long without a request")->check(CLI::Range(1, 600000));
    *perf_peer = app.add_subcommand("perf-peer", "The peer side of 'perf' (started by it)");
    (*perf_peer)->add_option("--iface", pp.iface, "CAN interface");
    (*perf_peer)->add_option("--idle-timeout-ms", pp.idle_ms, "exit after this long without a SYNC")->check(CLI::Range(1, 600000));
    (*perf_peer)->add_option("--parent", pp.parent, "exit when this process dies");
    *tune = app.add_subcommand("tune",
        "PID gains from an integrator-plus-delay model G(s) = Kp e^(-ds)/s by the paper's eq. (23), and the phase "
        "margin of those (and of --kc/--taui/--taud) on that model; prints JSON");
    (*tune)->add_option("--kp", tu.kp, "integrator gain Kp (dimensionless)")->required()->check(CLI::Range(1e-9, 1e9));
    (*tune)->add_option("--delay", tu.delay, "delay d, s")->required()->check(CLI::Range(1e-9, 1e9));
    (*tune)->add_option("--beta", tu.beta, "performance parameter beta (closed-loop time constant beta*d)")
        ->capture_default_str()
        ->check(CLI::Range(1e-9, 1e9));
    (*tune)->add_option("--kc", tu.kc, "a PID's Kc to judge against the model too (with --taui, --taud)")->check(CLI::Range(1e-9, 1e9));
    (*tune)->add_option("--taui", tu.taui, "its integral time, s")->check(CLI::Range(1e-9, 1e9));
    (*tune)->add_option("--taud", tu.taud, "its derivative time, s")->check(CLI::Range(0.0, 1e9));
    return smoke;
}

// One job of a pooled sweep worker: `hilbench run ARGS` in this process,
// with its stdout and stderr in `console` (as the sweep gives a run of its
// own). The arguments go through the same parser as the command line, so a
// pooled run is the run an exec'd `hilbench run` would have been.
int worker_job(const std::vector<std::string>& fields) {
    const int con = ::open(fields[0].c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (con < 0) return 3;
    std::fflush(stdout);
    std::fflush(stderr);
    ::dup2(con, 1);
    ::dup2(con, 2);
    ::close(con);
    CLI::App app{"hilbench"};
    RunArgs ra;
    add_run(app, ra);
    std::vector<const char*> argv{"hilbench"};
    for (std::size_t i = 1; i < fields.size(); ++i) argv.push_back(fields[i].c_str());
    int code = 2;
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
        code = cmd_run(ra);
    } catch (const CLI::ParseError& e) {
        code = app.exit(e) == 0 ? 0 : 2;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    return code;
}

int cmd_schema(const std::string& kind) {
    const auto text = bench::schema_text(kind);
    if (!text) return 2;  // the option's check admits only known kinds
    std::fputs(text->c_str(), stdout);
    return 0;
}

CLI::App* add_channels(CLI::App& app, std::string& format) {
    auto* c = app.add_subcommand("channels", "Print the telemetry channels of signals.mcap and --live (docs/live.md)");
    c->add_option("--format", format, "markdown (docs/live.md's table) or json (with each channel's JSON Schema)")
        ->check(CLI::IsMember({"markdown", "json"}))
        ->capture_default_str();
    return c;
}

CLI::App* add_schema(CLI::App& app, std::string& kind) {
    auto* c = app.add_subcommand("schema", "Print the JSON Schema of a file the bench writes (summary: summary.json)");
    c->add_option("kind", kind, "which file")->required()->check(CLI::IsMember(bench::schema_kinds()));
    return c;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"hilbench: hardware-in-the-loop bench for multirotor attitude controllers over CAN"};
    app.require_subcommand(1);
    SmokeArgs sm;
    PeerArgs pe;
    PerfPeerArgs pp;
    TuneArgs tu;
    RunArgs ra;
    SweepArgs sa;
    PerfArgs pa;
    CLI::App *peer = nullptr, *perf_peer = nullptr, *tune = nullptr;
    auto* smoke = add_small(app, sm, pe, pp, tu, &peer, &perf_peer, &tune);
    auto* version = app.add_subcommand("version", "Print versions");
    // Hidden: started by `hilbench sweep` (bench/src/sweep.cpp), one per worker.
    auto* sweep_worker = app.add_subcommand("sweep-worker", "")->group("");
    std::string worker_of;
    bool frugal_logs = false;
    sweep_worker->add_option("--for", worker_of, "the sweep's output folder (shown by ps; nothing else)");
    sweep_worker->add_flag("--frugal-logs", frugal_logs, "the log keeper naps 1 ms after records (workers take every CPU)");
    auto* run = add_run(app, ra);
    auto* sweep = add_sweep(app, sa);
    CampaignArgs cg;
    CLI::App *sweep_plan = nullptr, *sweep_chunk = nullptr, *sweep_aggregate = nullptr;
    add_campaign(app, cg, &sweep_plan, &sweep_chunk, &sweep_aggregate);
    auto* perf = add_perf(app, pa);
    CalibrateArgs ca;
    auto* calibrate = add_calibrate(app, ca);
    std::string schema_kind;
    auto* schema = add_schema(app, schema_kind);
    std::string channels_format = "markdown";
    auto* channels = add_channels(app, channels_format);
    // The command as typed, for the written file's comment, without the
    // options that change where or how loudly it ran and not what it fitted.
    for (int i = 0; i < argc; ++i) {
        const std::string word = i == 0 ? std::string("hilbench") : std::string(argv[i]);
        if (word == "--work-dir") {
            ++i;
            continue;
        }
        if (word == "--quiet" || word == "--force" || word.rfind("--work-dir=", 0) == 0) continue;
        ca.co.command_line += (i == 0 ? "" : " ") + word;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 exits 0 for --help and 106/109... for errors; map every error to 2.
        return app.exit(e) == 0 ? 0 : 2;
    }
    if (*version) {
        std::printf("hilbench %s, plant model %s\n", HILBENCH_VERSION, plant::model_version());
        return 0;
    }
    if (*run) return cmd_run(ra);
    if (*sweep_worker) {
        if (frugal_logs) mapped_log::Log::set_keeper_pace(mapped_log::Log::Pace::kFrugal);
        return bench::run_sweep_worker(worker_job);
    }
    if (*sweep) return cmd_sweep(sa);
    if (*sweep_chunk) {
        cg.so.hilbench_exe = self_executable();
        cg.so.progress = false;
        return bench::run_campaign_chunk(cg.dir, cg.chunk, cg.so, stop_signal::install());
    }
    if (*sweep_aggregate) return bench::aggregate_campaign(cg.dir, cg.so);
    if (*sweep_plan) return cmd_sweep_plan(cg);
    if (*perf_peer) return bench::perf_peer(pp.iface, pp.idle_ms, pp.parent);
    if (*perf) return cmd_perf(pa);
    if (*tune) return cmd_tune(tu);
    if (*calibrate) return cmd_calibrate(ca);
    if (*schema) return cmd_schema(schema_kind);
    if (*channels) {
        std::fputs(bench::telemetry_channels(channels_format == "markdown").c_str(), stdout);
        return 0;
    }
    if (*peer) return bench::smoke_peer(pe.iface, pe.frames, pe.idle_ms);
    if (*smoke) return cmd_smoke(sm);
    return 2;
}
