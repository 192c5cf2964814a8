// run_plain: inputs, output folder, the controller, then the run loop
// (run_loop.cpp) period by period, and the outputs (report.cpp).
#include "run/plain_run.hpp"

#include "report/live.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "run/controller_host.hpp"
#include "run/inputs.hpp"
#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/common/run_dir.hpp"
#include "hilbench/config/config_error.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/plant_model/vehicle.hpp"
#include "run/link_info.hpp"
#include "report/report.hpp"
#include "run/run_loop.hpp"

namespace hilbench::bench {
namespace {

// summary.json or signals.csv in a folder: it holds a run, never overwritten.
constexpr const char* kRunMarkers[] = {"summary.json", "signals.csv", nullptr};

bool out_dir_free(const std::string& dir, std::string& error) {
    if (run_dir::holds_run(dir, kRunMarkers)) {
        error = "output directory " + dir + " already holds a run; choose another --out";
        return false;
    }
    return true;
}

// SCHED_FIFO, mlockall and CPU affinity for realtime runs, each only when
// asked for; the result of each (used, or why not) goes into the summary.
std::vector<std::pair<std::string, std::string>> apply_realtime_options(const RunOptions& o) {
    std::vector<std::pair<std::string, std::string>> r;
    auto outcome = [](bool ok, const std::string& used) { return ok ? used : std::string("not permitted: ") + std::strerror(errno); };
    if (o.rt_priority > 0) {
        sched_param sp{};
        sp.sched_priority = o.rt_priority;
        r.emplace_back("sched_fifo", outcome(sched_setscheduler(0, SCHED_FIFO, &sp) == 0,
                                             "used, priority " + std::to_string(o.rt_priority)));
    } else {
        r.emplace_back("sched_fifo", "not requested (--rt-priority)");
    }
    if (o.mlock) {
        r.emplace_back("mlockall", outcome(mlockall(MCL_CURRENT | MCL_FUTURE) == 0, "used"));
    } else {
        r.emplace_back("mlockall", "not requested (--mlockall)");
    }
    if (o.cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(static_cast<std::size_t>(o.cpu), &set);
        r.emplace_back("cpu_affinity", outcome(sched_setaffinity(0, sizeof set, &set) == 0, "used, CPU " + std::to_string(o.cpu)));
    } else {
        r.emplace_back("cpu_affinity", "not requested (--cpu)");
    }
    return r;
}

// A run refused before anything was written.
RunResult refused(int exit_code, const std::string& why) {
    RunResult r;
    r.exit_code = exit_code;
    r.cause = why;
    return r;
}

}  // namespace

namespace {

// The firmware's binding speaks the bench protocol over SLCAN, which carries
// classic frames only; "" when the scenario's protocol suits the controller.
std::string firmware_protocol_problem(const Scenario& s, const RunOptions& o) {
    if (!o.firmware()) return "";
    if (s.protocol == Scenario::Protocol::kFd) {
        return s.path + ": protocol: fd is not available with --controller firmware (the emulated board's SLCAN link "
                        "carries classic CAN frames only)";
    }
    if (s.protocol == Scenario::Protocol::kDroneCan) {
        return s.path + ": protocol: dronecan is not available with --controller firmware (the firmware speaks the "
                        "bench protocol; the DroneCAN flight controller is the node's --protocol dronecan)";
    }
    return "";
}

// What the run's options ask that this scenario cannot do; "" when nothing.
std::string option_problem(const Scenario& s, const RunOptions& o) {
    if (std::string p = firmware_protocol_problem(s, o); !p.empty()) return p;
    if (o.pace > 0 && s.mode == Scenario::Mode::kRealtime) {
        return s.path + ": --pace is for lockstep runs (a realtime run already flies at wall-clock speed)";
    }
    if (o.live_wait_s > 0 && o.live.empty()) return "--live-wait needs --live";
    return "";
}

OutputContext output_context(const RunOptions& o, live::Server* live) {
    OutputContext oc{o.out_dir, o.iface, enum_name(kControllerProcessNames, o.controller), o.plots};
    oc.csv = o.log_format != LogFormat::kMcap;
    oc.mcap = o.log_format != LogFormat::kCsv;
    oc.live = live;
    if (live != nullptr && o.progress) {
        std::fprintf(stderr, "[hilbench] live: ws://%s (Foxglove: open connection, Foxglove WebSocket)\n",
                     live->summary().address.c_str());
    }
    return oc;
}

// --live-wait: a client subscribed before the first period, or a warning.
void wait_for_viewer(live::Server* live, const RunOptions& o, const std::atomic<bool>& stop, RunRecord& rec) {
    if (live == nullptr || o.live_wait_s <= 0 || live->wait_for_subscriber(o.live_wait_s, stop)) return;
    rec.warnings.push_back("--live-wait: no client subscribed within " + std::to_string(o.live_wait_s) +
                           " s; flown without one");
}

}  // namespace

RunResult run_plain(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop) {
    Inputs in;
    std::string err = load_inputs(s, in);
    if (err.empty()) err = option_problem(s, o);
    if (err.empty()) out_dir_free(o.out_dir, err);
    // --live binds before anything else happens: a port in use is refused
    // like any other option, with nothing written.
    std::unique_ptr<live::Server> live_server;
    if (err.empty() && !o.live.empty()) live_server = live::Server::start(o.live, s.name, err);
    if (!err.empty()) return refused(2, err);
    // The interface is opened (and the node started) before anything is
    // written: a missing interface leaves --out untouched.
    auto host = ControllerHost::open(host_config(s, o, in), err);
    if (!host) return refused(3, err);
    if (!run_dir::create(o.out_dir, err) || !run_dir::create(o.out_dir, err, "plots")) return refused(2, err);
    RunResult res;
    res.wrote_outputs = true;
    Report report(s, output_context(o, live_server.get()));
    report.record().link = link_start(*host, o);
    report.write_incomplete_summary();
    // Infrastructure failures: exit 3, outputs kept and marked incomplete.
    auto infra = [&](const std::string& why) {
        res.exit_code = 3;
        res.verdict = "incomplete";
        res.cause = why;
        report.finish_incomplete(res.exit_code, res.cause);
        return res;
    };
    if (err = host->wait_ready(o.ready_timeout_s, 0.3, stop); !err.empty()) {
        host->stop();
        return infra(err);
    }
    wait_for_viewer(live_server.get(), o, stop, report.record());
    auto log = can::CandumpWriter::create(o.out_dir + "/bus.log", false, err);
    if (!log) return infra(err);

    RunLoop loop(s, in.vehicle, in.gains, host->bus(), log.get(), report, o);
    if (s.mode == Scenario::Mode::kRealtime) report.record().realtime_options = apply_realtime_options(o);
    loop.prepare();
    bool interrupted = false;
    for (long k = 0; k < loop.steps(); ++k) {
        if (stop.load()) {
            // SIGINT/SIGTERM: stop here, keep everything up to this period,
            // and mark the run incomplete.
            interrupted = true;
            res.cause = "interrupted (signal) at t = " + std::to_string(static_cast<double>(k) * s.dt_s) + " s";
            break;
        }
        const RunLoop::Outcome out = loop.step(k);
        if (out == RunLoop::Outcome::kInfrastructure) {
            // What was sent and received up to the failure is in bus.log; the
            // summary's counts match it.
            report.record().frames_tx = loop.frames_tx();
            report.record().frames_rx = loop.frames_rx();
            // The link's end state (controller state, error counters, full
            // TX queue waits) is what explains such a failure: kept too.
            link_finish(*host, o, report.record());
            host->stop();
            return infra(loop.cause());
        }
        if (out == RunLoop::Outcome::kStop) break;
    }
    loop.finish();
    link_finish(*host, o, report.record());
    host->stop();
    log.reset();
    if (interrupted) {
        res.exit_code = 1;
        res.verdict = "incomplete";
        report.finish_incomplete(res.exit_code, res.cause);
        return res;
    }
    res.early_stop = loop.cause();
    const Verdict v = report.finish(loop.cause());
    res.exit_code = v.exit_code;
    res.verdict = v.verdict;
    res.cause = v.cause;
    return res;
}

}  // namespace hilbench::bench
