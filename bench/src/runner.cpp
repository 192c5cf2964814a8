#include "hilbench/bench/runner.hpp"

#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "faults.hpp"
#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/socketcan.hpp"
#include "hilbench/can_protocol/virtual_bus.hpp"
#include "hilbench/controller_node/node.hpp"
#include "hilbench/plant_model/config_error.hpp"
#include "hilbench/plant_model/plant.hpp"
#include "hilbench/plant_model/vehicle.hpp"
#include "report.hpp"

extern char** environ;

namespace hilbench::bench {
namespace {

using namespace std::chrono_literals;
constexpr double kRad2Deg = 180.0 / std::numbers::pi;

std::int64_t realtime_ns() {
    timespec t{};
    clock_gettime(CLOCK_REALTIME, &t);
    return t.tv_sec * 1'000'000'000LL + t.tv_nsec;
}
double mono_s() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

bool prepare_out_dir(const std::string& dir, std::string& error) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
            error = dir + " exists and is not a directory";
            return false;
        }
        // An existing run directory is never overwritten silently.
        std::string probe = dir + "/summary.json";
        if (::access(probe.c_str(), F_OK) == 0 || ::access((dir + "/signals.csv").c_str(), F_OK) == 0) {
            error = "output directory " + dir + " already holds a run; choose another --out";
            return false;
        }
    } else {
        // mkdir -p
        std::string acc;
        for (std::size_t i = 0; i <= dir.size(); ++i) {
            if (i == dir.size() || dir[i] == '/') {
                acc = dir.substr(0, i);
                if (!acc.empty() && ::mkdir(acc.c_str(), 0755) != 0 && errno != EEXIST) {
                    error = "cannot create " + acc + ": " + std::strerror(errno);
                    return false;
                }
            }
        }
    }
    if (::mkdir((dir + "/plots").c_str(), 0755) != 0 && errno != EEXIST) {
        error = "cannot create " + dir + "/plots: " + std::strerror(errno);
        return false;
    }
    return true;
}

// SCHED_FIFO, mlockall and CPU affinity for realtime runs, each only when
// asked for; the result of each (used, or why not) goes into the summary.
std::vector<std::pair<std::string, std::string>> apply_realtime_options(const RunOptions& o) {
    std::vector<std::pair<std::string, std::string>> r;
    if (o.rt_priority > 0) {
        sched_param sp{};
        sp.sched_priority = o.rt_priority;
        r.emplace_back("sched_fifo", sched_setscheduler(0, SCHED_FIFO, &sp) == 0
                                         ? "used, priority " + std::to_string(o.rt_priority)
                                         : std::string("not permitted: ") + std::strerror(errno));
    } else {
        r.emplace_back("sched_fifo", "not requested (--rt-priority)");
    }
    if (o.mlock) {
        r.emplace_back("mlockall", mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? "used"
                                                                           : std::string("not permitted: ") + std::strerror(errno));
    } else {
        r.emplace_back("mlockall", "not requested (--mlockall)");
    }
    if (o.cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(static_cast<std::size_t>(o.cpu), &set);
        r.emplace_back("cpu_affinity", sched_setaffinity(0, sizeof set, &set) == 0
                                           ? "used, CPU " + std::to_string(o.cpu)
                                           : std::string("not permitted: ") + std::strerror(errno));
    } else {
        r.emplace_back("cpu_affinity", "not requested (--cpu)");
    }
    return r;
}

// Wraps a signed angle into [-pi, pi] for the ATTITUDE frame's yaw.
double wrap_pi(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

RunResult run_scenario(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop) {
    RunResult res;
    std::string err;
    // --- inputs ---------------------------------------------------------
    plant::VehicleParameters vp;
    node::GainsFile gains;
    try {
        vp = plant::load_vehicle(s.vehicle_path);
        gains = node::load_gains(s.gains_path);
    } catch (const config::ConfigError& e) {
        res.exit_code = 2;
        res.cause = e.what();
        return res;
    }
    if (s.controller_kind != node::kind_name(gains.kind)) {
        res.exit_code = 2;
        res.cause = s.path + ": controller kind '" + s.controller_kind + "' does not match the gains file (" +
                    node::kind_name(gains.kind) + ")";
        return res;
    }
    if (std::abs(gains.common().dt_s - s.dt_s) > 1e-12) {
        res.exit_code = 2;
        res.cause = s.path + ": control_period_s differs from the gains file's dt_s";
        return res;
    }
    if (!prepare_out_dir(o.out_dir, err)) {
        res.exit_code = 2;
        res.cause = err;
        return res;
    }
    Report report(s, o);
    report.write_summary_incomplete();

    // --- transport and controller ----------------------------------------
    std::unique_ptr<can::Transport> raw;
    std::shared_ptr<can::VirtualBus> vbus;
    std::unique_ptr<can::VirtualPort> node_port;
    std::unique_ptr<node::ControllerNode> inproc;
    std::thread node_thread;
    std::atomic<bool> node_stop{false};
    pid_t child = -1;
    auto cleanup = [&] {
        node_stop = true;
        if (node_thread.joinable()) node_thread.join();
        if (child > 0) {
            ::kill(child, SIGTERM);
            int st = 0;
            for (int i = 0; i < 200 && ::waitpid(child, &st, WNOHANG) == 0; ++i) std::this_thread::sleep_for(10ms);
            if (::waitpid(child, &st, WNOHANG) == 0) {
                ::kill(child, SIGKILL);
                ::waitpid(child, &st, 0);
            }
            child = -1;
        }
    };
    can::LoggedTransport* logged_ptr = nullptr;  // set once the log is open
    auto infra = [&](const std::string& why) {
        if (logged_ptr != nullptr) {
            // What was sent and received up to the failure is in bus.log; the
            // summary's counts must match it.
            report.frames_tx = logged_ptr->frames_tx();
            report.frames_rx = logged_ptr->frames_rx();
        }
        cleanup();
        res.exit_code = 3;
        res.verdict = "incomplete";
        res.cause = why;
        report.finish_incomplete(res);
        return res;
    };
    const std::string iface_name = o.iface == "virtual" ? "vbus0" : o.iface;
    if (o.iface == "virtual") {
        vbus = can::VirtualBus::create("vbus0");
        raw = vbus->attach({{can::kControllerIdBase, can::kIdGroupMask}});
        node_port = vbus->attach({{can::kBenchIdBase, can::kIdGroupMask}});
        inproc = std::make_unique<node::ControllerNode>(gains);
        node_thread = std::thread([&] { inproc->run_lockstep(*node_port, node_stop); });
    } else {
        can::SocketCanOptions so;
        so.interface_name = o.iface;
        so.filters = {{can::kControllerIdBase, can::kIdGroupMask}};  // the controller's frames only; all else is dropped by the kernel
        can::TransportStatus st{};
        auto sock = can::SocketCan::open(so, st, err);
        if (!sock) {
            return infra(err);
        }
        raw = std::move(sock);
        if (o.controller == "spawn") {
            std::vector<std::string> args{o.node_exe, "--iface", o.iface, "--gains", s.gains_path, "--mode", "lockstep",
                                          "--exit-with-parent", std::to_string(::getpid())};
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            if (const int rc = posix_spawn(&child, o.node_exe.c_str(), nullptr, nullptr, argv.data(), environ); rc != 0) {
                child = -1;
                return infra("cannot start the controller node " + o.node_exe + ": " + std::strerror(rc));
            }
        }
    }

    // Readiness: idle SYNCs (steps 0, 1, ...) until the controller answers.
    // They are not logged; the run proper starts again at step 0, which the
    // node takes as the start of a run.
    {
        const double until = mono_s() + o.ready_timeout_s;
        bool up = false;
        can::Frame f;
        can::RxMeta m;
        for (std::uint32_t probe = 0; !up && mono_s() < until && !stop.load(); ++probe) {
            can::encode(can::BenchSync{probe, can::Mode::kIdle, 0.0}, f);
            raw->send(f);
            const double wait_until = mono_s() + 0.1;
            while (mono_s() < wait_until) {
                if (raw->receive(f, m, 20ms) == can::TransportStatus::kOk) {
                    up = true;
                }
            }
            if (child > 0) {
                int st = 0;
                if (::waitpid(child, &st, WNOHANG) == child) {
                    child = -1;
                    return infra("the controller node exited during start-up (status " + std::to_string(st) + ")");
                }
            }
        }
        if (!up) {
            return infra(stop.load() ? "interrupted before the controller came up"
                                     : "the controller did not answer within " + std::to_string(o.ready_timeout_s) +
                                           " s on " + iface_name);
        }
        // Let the answers to the last probes arrive before the log opens:
        // the run's bus.log must start at step 0 to be reproducible.
        while (raw->receive(f, m, 300ms) == can::TransportStatus::kOk) {
        }
    }

    auto log = can::CandumpWriter::create(o.out_dir + "/bus.log", false, err);
    if (!log) {
        return infra(err);
    }
    can::LoggedTransport logged(*raw, *log);
    logged_ptr = &logged;
    FaultInjector bus(logged, s.can_faults);

    // --- plant ----------------------------------------------------------
    plant::Plant plant(vp);
    plant::State x0;
    x0.rotor_speed_radps = plant::RotorVec::Constant(vp.hover_speed_radps());
    plant.reset(x0);
    plant::DisturbanceGenerator dist(s.dt_s);
    for (const auto& [axis, c] : s.disturbances) dist.add(axis, c);
    plant::SensorModel sensors(s.sensors);
    std::vector<bool> fault_applied(s.plant_faults.size(), false);
    plant::RotorHealth health;
    const double hover_cmd = vp.hover_speed_radps() / vp.rotor_speed_per_cmd_radps;
    plant::Inputs in;
    in.esc_cmd = plant::RotorVec::Constant(hover_cmd);

    const int expected_frames = (gains.kind == node::ControllerKind::kSmcDobPid ? 4 : 3) +
                                (s.control == "relay_autotune" ? 1 : 0);
    const long n_steps = std::lround(s.duration_s / s.dt_s);
    const double t_wall0 = mono_s();
    // Realtime: each period ends at an absolute CLOCK_MONOTONIC deadline
    // (steady_clock), whatever the controller does; lockstep: a period ends
    // when its answer is in, or at answer_timeout_s.
    const bool realtime = s.mode == "realtime";
    const auto period = std::chrono::nanoseconds(static_cast<long long>(s.dt_s * 1e9));
    if (realtime) {
        report.realtime_options = apply_realtime_options(o);
    }
    auto period_end = std::chrono::steady_clock::now();
    double next_progress = t_wall0 + 2.0;
    int consecutive = 0;
    double dhat[3] = {0, 0, 0};
    std::uint8_t last_faults = 0;
    std::uint64_t flood_seq = 0;
    bool interrupted = false;
    plant::Measurement frozen;
    bool frozen_valid = false;
    const can::Mode run_mode = s.control == "rate"             ? can::Mode::kRate
                               : s.control == "relay_autotune" ? can::Mode::kRelayAutotune
                                                               : can::Mode::kRun;

    for (long k = 0; k < n_steps; ++k) {
        if (stop.load()) {
            // SIGINT/SIGTERM: stop here, keep everything up to this period,
            // and mark the run incomplete (below, after the counts).
            interrupted = true;
            res.cause = "interrupted (signal) at t = " + std::to_string(static_cast<double>(k) * s.dt_s) + " s";
            break;
        }
        const double t = static_cast<double>(k) * s.dt_s;
        bus.set_time(t);
        if (realtime) {
            period_end += period;
            const auto now = std::chrono::steady_clock::now();
            // How late this period started against its CLOCK_MONOTONIC
            // deadline: the bench's own period jitter.
            report.period_lateness_us.push_back(
                std::chrono::duration<double, std::micro>(now - (period_end - period)).count());
            if (now > period_end) {
                report.deadline_misses++;  // the bench itself overran this period
            }
        }
        for (std::size_t i = 0; i < s.plant_faults.size(); ++i) {
            const auto& pf = s.plant_faults[i];
            if (fault_applied[i] || t < pf.at_s) continue;
            fault_applied[i] = true;
            switch (pf.kind) {
                case PlantFault::Kind::kRotorEfficiency: health.efficiency[static_cast<std::size_t>(pf.rotor)] = pf.efficiency; break;
                case PlantFault::Kind::kRotorFailure: health.failed[static_cast<std::size_t>(pf.rotor)] = true; break;
                case PlantFault::Kind::kPayload: plant.model().set_payload(plant::Payload{pf.mass_kg, pf.offset_m}); break;
                case PlantFault::Kind::kSensorBias: {
                    auto sp = sensors.parameters();
                    sp.angle_bias_rad = pf.angle_bias_rad;
                    sp.rate_bias_radps = pf.rate_bias_radps;
                    sensors.set_parameters(sp);
                    break;
                }
                case PlantFault::Kind::kSensorNan:
                case PlantFault::Kind::kSensorFreeze: break;  // applied to each measurement below
            }
            plant.model().set_health(health);
        }
        plant::Measurement meas = sensors.measure(plant.state());
        // Sensor faults act on what the controller is sent, not on the plant.
        for (std::size_t i = 0; i < s.plant_faults.size(); ++i) {
            const auto& pf = s.plant_faults[i];
            const bool on = t >= pf.at_s && t < pf.at_s + pf.duration_s;
            if (pf.kind == PlantFault::Kind::kSensorFreeze) {
                if (!on) {
                    frozen_valid = false;
                } else if (!frozen_valid) {
                    frozen = meas;  // the value at the fault's start is held
                    frozen_valid = true;
                } else {
                    meas = frozen;
                }
            } else if (pf.kind == PlantFault::Kind::kSensorNan && on) {
                (pf.signal < 3 ? meas.euler_rad(pf.signal) : meas.omega_B_radps(pf.signal - 3)) =
                    std::numeric_limits<double>::quiet_NaN();
            }
        }
        const double lim = s.reference_limit_rad;
        const double roll_ref = std::clamp(reference_at(s.roll_ref, t), -lim, lim);
        const double pitch_ref = std::clamp(reference_at(s.pitch_ref, t), -lim, lim);
        const double yaw_rate_ref = std::clamp(reference_at(s.yaw_rate_ref, t), -10.0, 10.0);
        const double roll_rate_ref = std::clamp(reference_at(s.roll_rate_ref, t), -10.0, 10.0);
        const double pitch_rate_ref = std::clamp(reference_at(s.pitch_rate_ref, t), -10.0, 10.0);
        const double throttle = s.throttle_hover ? hover_cmd : reference_at(s.throttle_ref, t);
        in.disturbance_torque_B_Nm = dist.sample(t);

        // Sensor set for step k; values beyond the DBC ranges are clipped to
        // them (the plant's true values stay in signals.csv).
        const auto step = static_cast<std::uint32_t>(k);
        const std::uint8_t ctr = can::counter_for_step(step);
        can::Frame frames[4];
        can::CodecStatus enc[4];
        // std::clamp keeps a NaN a NaN: a non-finite sensor value is refused
        // by the encoder (kNonFinite) and that frame is not sent.
        auto clip = [](double v, double a) { return std::clamp(v, -a, a); };
        enc[0] = can::encode(can::Attitude{clip(meas.euler_rad(0), 3.1416), clip(meas.euler_rad(1), 1.5708),
                                           clip(wrap_pi(meas.euler_rad(2)), 3.1416)}, ctr, frames[0]);
        enc[1] = can::encode(can::Rates{clip(meas.omega_B_radps(0), 30), clip(meas.omega_B_radps(1), 30),
                                        clip(meas.omega_B_radps(2), 30)}, ctr, frames[1]);
        if (run_mode == can::Mode::kRate) {
            enc[2] = can::encode(can::RateSetpoint{roll_rate_ref, pitch_rate_ref, yaw_rate_ref}, ctr, frames[2]);
        } else {
            enc[2] = can::encode(can::Setpoint{roll_ref, pitch_ref, yaw_rate_ref}, ctr, frames[2]);
        }
        enc[3] = can::encode(can::BenchSync{step, run_mode, std::clamp(throttle, 0.0, 1.0)}, frames[3]);
        const std::int64_t t_send = realtime_ns();
        for (int fi = 0; fi < 4; ++fi) {
            const auto& f = frames[fi];
            if (enc[fi] != can::CodecStatus::kOk) {
                report.on_unencodable(t, fi, enc[fi]);
                continue;
            }
            if (bus.send(f) != can::TransportStatus::kOk) {
                return infra("send failed on " + iface_name + ": " + bus.last_error() + " at t = " + std::to_string(t) + " s");
            }
        }
        for (int j = 0; j < bus.flood_frames(); ++j) {
            can::Frame ff;
            ff.id = 0x7E0 + static_cast<std::uint32_t>(flood_seq++ % 16);  // foreign IDs
            ff.len = 8;
            logged.send(ff);
            report.foreign_sent++;
        }

        // Wait for this step's answer: MOTORS_A, MOTORS_B, STATUS (+ DOB).
        bool got_a = false, got_b = false;
        int got = 0;
        std::int64_t t_answer = 0;
        double motors[6];
        for (int i = 0; i < 6; ++i) motors[i] = in.esc_cmd(i);
        const auto deadline = realtime ? period_end
                                       : std::chrono::steady_clock::now() +
                                             std::chrono::microseconds(static_cast<long>(s.answer_timeout_s * 1e6));
        while (realtime || got < expected_frames) {
            const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) break;
            can::Frame f;
            can::RxMeta m;
            const can::TransportStatus st = bus.receive(f, m, left);
            if (st == can::TransportStatus::kTimeout) break;
            if (st == can::TransportStatus::kErrorFrame) {
                report.error_frames++;
                continue;
            }
            if (st != can::TransportStatus::kOk) {
                return infra("receive failed on " + iface_name + ": " + bus.last_error());
            }
            can::Decoded d;
            const can::CodecStatus cs = can::decode(f, d);
            if (cs == can::CodecStatus::kNotOurFrame) {
                report.foreign_rx++;
                continue;
            }
            if (cs != can::CodecStatus::kOk) {
                report.codec_errors[static_cast<int>(cs)]++;
                continue;
            }
            const auto& def = *d.def;
            // The 4-bit counter repeats every 16 steps: a backlog of answers
            // (a controller that was stopped, then resumed) can carry this
            // step's counter. A frame stamped before this step's sensor set
            // was sent cannot answer it.
            const bool before_send = m.timestamp_ns > 0 && m.timestamp_ns < t_send;
            if (d.counter != ctr || before_send) {
                report.late_frames++;  // an answer to an earlier step
                // Realtime applies the latest commands whatever step they answer (ZOH).
                if (realtime && (&def == &can::message(can::Msg::kCtrlMotorsA) || &def == &can::message(can::Msg::kCtrlMotorsB))) {
                    const int base = &def == &can::message(can::Msg::kCtrlMotorsA) ? 0 : 3;
                    for (int i = 0; i < 3; ++i) motors[base + i] = d.values[i];
                    for (int i = 0; i < 3; ++i) in.esc_cmd(base + i) = d.values[i];
                }
                continue;
            }
            if (&def == &can::message(can::Msg::kCtrlMotorsA) || &def == &can::message(can::Msg::kCtrlMotorsB)) {
                const int base = &def == &can::message(can::Msg::kCtrlMotorsA) ? 0 : 3;
                bool& flag = base == 0 ? got_a : got_b;
                if (flag) {
                    report.duplicates++;
                    continue;
                }
                flag = true;
                for (int i = 0; i < 3; ++i) motors[base + i] = d.values[i];
                t_answer = std::max(t_answer, m.timestamp_ns > 0 ? m.timestamp_ns : realtime_ns());
                ++got;
            } else if (&def == &can::message(can::Msg::kCtrlStatus)) {
                if (static_cast<std::uint32_t>(d.values[2]) != (step & 0xFFFFFFu)) {
                    // The status echoes the step it answers: this whole answer
                    // (and the motor frames before it) is for an older step.
                    report.late_frames += 1u + (got_a ? 1u : 0u) + (got_b ? 1u : 0u);
                    got_a = got_b = false;
                    got = 0;
                    for (int i = 0; i < 6; ++i) motors[i] = in.esc_cmd(i);
                    t_answer = 0;
                    continue;
                }
                last_faults = static_cast<std::uint8_t>(d.values[1]);
                report.on_status(t, last_faults, static_cast<std::uint16_t>(d.values[3]));
                ++got;
            } else if (&def == &can::message(can::Msg::kCtrlDob)) {
                for (int i = 0; i < 3; ++i) dhat[i] = d.values[i];
                ++got;
            } else if (&def == &can::message(can::Msg::kCtrlAutotune)) {
                report.on_autotune(t, static_cast<int>(d.values[0]), d.values[1], d.values[2], d.values[3]);
                ++got;
            }
        }
        const bool answered = got_a && got_b;
        if (answered) {
            for (int i = 0; i < 6; ++i) in.esc_cmd(i) = motors[i];
            consecutive = 0;
            report.latency_us.push_back(static_cast<double>(t_answer - t_send) / 1e3);
        } else {
            // Zero-order hold: the previous (or, in realtime, the latest late)
            // commands stay applied.
            report.missing_answers++;
            if (!realtime) report.deadline_misses++;
            report.max_consecutive_lost = std::max(report.max_consecutive_lost, ++consecutive);
            if (consecutive >= s.silence_limit_periods) {
                res.cause = "controller silent: no answer for " + std::to_string(consecutive) + " periods, since t = " +
                            std::to_string(t - (consecutive - 1) * s.dt_s) + " s";
            }
        }
        const plant::StepResult r = plant.step(s.dt_s, in);
        Row row;
        row.t_s = t + s.dt_s;
        row.ref_deg[0] = roll_ref * kRad2Deg;
        row.ref_deg[1] = pitch_ref * kRad2Deg;
        row.ref_deg[2] = yaw_rate_ref * kRad2Deg;
        row.rate_ref_dps[0] = roll_rate_ref * kRad2Deg;
        row.rate_ref_dps[1] = pitch_rate_ref * kRad2Deg;
        for (int i = 0; i < 3; ++i) {
            row.euler_deg[i] = r.state.euler_rad(i) * kRad2Deg;
            row.rate_dps[i] = r.state.omega_B_radps(i) * kRad2Deg;
            row.dist_Nm[i] = in.disturbance_torque_B_Nm(i);
            row.dhat_Nm[i] = dhat[i];
        }
        for (int i = 0; i < 6; ++i) {
            row.motor[i] = in.esc_cmd(i);
            row.rotor_radps[i] = r.state.rotor_speed_radps(i);
        }
        row.answered = answered;
        row.faults = last_faults;
        report.add_row(row);
        log->flush();  // a killed bench loses at most this period
        if (r.status == plant::StepStatus::kSingularityApproach) {
            res.cause = "the plant reached the pitch singularity bound at t = " + std::to_string(r.t_s) + " s";
            break;
        }
        if (!res.cause.empty()) {
            break;
        }
        if (o.progress && mono_s() > next_progress) {
            next_progress = mono_s() + 2.0;
            std::fprintf(stderr, "[hilbench] t = %.1f / %.1f s (%.0f %%), %.0fx real time\n", t, s.duration_s,
                         100.0 * t / s.duration_s, t / (mono_s() - t_wall0));
        }
    }
    // Frames still held back by a delay or reorder fault go out now, so the
    // log and the counts hold everything that was sent.
    bus.flush();
    report.wall_s = mono_s() - t_wall0;
    report.frames_tx = logged.frames_tx();
    report.frames_rx = logged.frames_rx();
    report.fault_start_s = bus.first_fault_start_s();
    for (const auto& pf : s.plant_faults) {
        if (pf.kind == PlantFault::Kind::kSensorNan || pf.kind == PlantFault::Kind::kSensorFreeze) {
            report.fault_start_s = std::min(report.fault_start_s, pf.at_s);
        }
    }
    if (report.duplicates > bus.duplicated) {
        // Two answers to one step that the bench did not duplicate itself:
        // a second controller (or an orphaned node) is answering on this bus.
        report.warnings.push_back(std::to_string(report.duplicates - bus.duplicated) +
                                  " duplicate motor frames that no fault injected: is a second controller answering on " +
                                  iface_name + "?");
    }
    report.injected = {bus.dropped, bus.duplicated, bus.corrupted, bus.silenced, bus.delayed, bus.reordered};
    cleanup();
    log.reset();
    if (interrupted) {
        res.exit_code = 1;
        res.verdict = "incomplete";
        report.finish_incomplete(res);
        return res;
    }
    res = report.finish(res.cause);
    return res;
}

}  // namespace hilbench::bench
