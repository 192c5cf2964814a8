#include "hilbench/can_protocol/container.hpp"
#include "run/run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

#include "hilbench/common/clock.hpp"
#include "run/replay.hpp"

namespace hilbench::bench {
namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;
constexpr int kMaxReplays = 16;  // boots of the controller within one step before the run gives up

std::unique_ptr<ExchangePolicy> make_policy(const Scenario& s) {
    if (s.mode == Scenario::Mode::kRealtime) return std::make_unique<RealtimePolicy>();
    if (s.on_missing_answer == Scenario::OnMissingAnswer::kHold) return std::make_unique<LockstepPolicy>(s.answer_timeout_s);
    return std::make_unique<LockstepWaitPolicy>(s.silence_timeout_s);
}

can::Mode mode_for(Scenario::Control c) {
    switch (c) {
        case Scenario::Control::kRate: return can::Mode::kRate;
        case Scenario::Control::kRelayAutotune: return can::Mode::kRelayAutotune;
        case Scenario::Control::kAttitude: break;
    }
    return can::Mode::kRun;
}

plant::SolverOptions solver_options(const RunOptions& o) {
    plant::SolverOptions so;
    so.integration = o.plant_integration == PlantIntegration::kRestart ? plant::Integration::kRestart : plant::Integration::kContinuous;
    // continuous-rate: the split of the body rate alone (the default until
    // the Euler angles' held part was split off too).
    so.split_angles = o.plant_integration != PlantIntegration::kContinuousRate;
    so.rtol = o.plant_rtol;
    so.atol = o.plant_rtol * 1e-3;
    so.fixed_length_vector_ops = o.plant_vector_ops != VectorOps::kSerial;
    return so;
}

// /sensors is published when what the controller is sent can differ from
// the plant's state: a sensor path, noise, bias or quantisation, or a
// sensor fault.
bool measurement_can_differ(const Scenario& s, const plant::SensorPath& path) {
    const plant::SensorParameters& p = s.sensors;
    const bool differs = path.enabled() || p.angle_noise_std_rad > 0 || p.rate_noise_std_radps > 0 ||
                   !p.angle_bias_rad.isZero() || !p.rate_bias_radps.isZero() || p.angle_lsb_rad > 0 ||
                   p.rate_lsb_radps > 0;
    return differs || std::any_of(s.plant_faults.begin(), s.plant_faults.end(),
                                  [](const PlantFault& f) { return f.touches_sensors(); });
}

}  // namespace

double wrap_pi(double a) { return std::remainder(a, 2 * std::numbers::pi); }

RunLoop::RunLoop(const Scenario& s, const plant::VehicleParameters& vp, const node::GainsFile& gains,
                 can::Transport& raw, can::CandumpWriter* log, Report& report, const RunOptions& o)
    : s_(s),
      o_(o),
      report_(report),
      rec_(report.record()),
      log_(log),
      raw_(raw),
      logged_(raw, log),
      bus_(logged_, s.can_faults),
      policy_(make_policy(s)),
      collector_(*policy_, bus_, report.record()),
      plant_(vp, solver_options(o)),
      dist_(s.dt_s),
      path_(vp, s.sensors.seed),
      sensors_(s.sensors),
      plant_faults_(s.plant_faults),
      sensor_faults_(s.plant_faults) {
    telemetry_ = report.telemetry();
    if (telemetry_ != nullptr) logged_.set_observer(this);
    sensed_channel_ = measurement_can_differ(s, path_);
    const plant::State x0 = plant::hover_state(vp);
    plant_.reset(x0);
    path_.reset(x0, 0.0);
    for (std::size_t i = 0; i < s.disturbances.size(); ++i) {
        plant::DisturbanceComponent c = s.disturbances[i].second;
        for (const std::size_t k : s.vehicle_sigma_disturbances) {
            if (k == i) c.sigma_Nm = vp.turbulence_sigma_Nm;
        }
        dist_.add(s.disturbances[i].first, c);
    }
    // The trimmed hover's commands: one for all rotors when they balance at
    // equal thrust (the base throttle the controller is sent), else per
    // rotor, with their mean as the base throttle.
    rotors_ = plant_.model().rotor_count();
    const plant::RotorVec w_hover = vp.hover_speeds_radps();
    in_.esc_cmd = plant::RotorVec::Zero();
    double cmd_sum = 0.0;
    for (int i = 0; i < rotors_; ++i) {
        in_.esc_cmd(i) = plant_.model().cmd_for_speed(w_hover(i));
        cmd_sum += in_.esc_cmd(i);
    }
    const double w_common = vp.hover_speed_radps();
    hover_cmd_ = std::isfinite(w_common) ? plant_.model().cmd_for_speed(w_common) : cmd_sum / rotors_;
    // The mixer's box |u_bar| <= u_max around the base throttle (mixer.hpp).
    const auto& mix = gains.common().model.mixer;
    band_half_ = mix.u_max_N / mix.thrust_per_esc_N;
    esc_lo_ = mix.esc_min;
    esc_hi_ = mix.esc_max;
    // The motor frames of the airframe's rotors (MOTORS_A, B, then C, D) and
    // STATUS always; DOB from the SMC-DOB controller; AUTOTUNE during the
    // relay test.
    expects_dob_ = gains.kind == node::ControllerKind::kSmcDobPid;
    expected_frames_ = can::motor_frames(rotors_) + 1 + (expects_dob_ ? 1 : 0) +
                       (s.control == Scenario::Control::kRelayAutotune ? 1 : 0);
    if (s.protocol == Scenario::Protocol::kDroneCan) {
        dronecan_ = std::make_unique<DroneCanVehicle>(s, vp, bus_, rec_);
    }
    n_steps_ = std::lround(s.duration_s / s.dt_s);
    realtime_ = s.mode == Scenario::Mode::kRealtime;
    period_ = std::chrono::nanoseconds(static_cast<long long>(s.dt_s * 1e9));
    run_mode_ = mode_for(s.control);
    // Known before the first period, so that fault detection is measured as
    // the statuses stream.
    rec_.fault_start_s = std::min(bus_.first_fault_start_s(), sensor_faults_.first_start_s());
}

void RunLoop::prepare() {
    t_wall0_ = clock::monotonic_s();
    next_progress_ = t_wall0_ + 2.0;
    period_end_ = SteadyClock::now();
}

void RunLoop::realtime_tick() {
    // Each period ends at an absolute CLOCK_MONOTONIC deadline (steady_clock),
    // whatever the controller does.
    period_end_ += period_;
    const auto now = SteadyClock::now();
    // How late this period started against its deadline: the bench's own jitter.
    last_lateness_us_ = std::chrono::duration<double, std::micro>(now - (period_end_ - period_)).count();
    rec_.period_lateness_us.add(last_lateness_us_);
    if (now > period_end_) rec_.deadline_misses++;  // the bench itself overran this period
}

plant::Measurement RunLoop::sense(double t) {
    plant_faults_.apply_due(t, plant_, sensors_);
    // The sensor path's output (filtered, delayed) gets the scenario's noise,
    // bias and quantisation; the true values stay the plant's.
    plant::Measurement meas = sensors_.measure(path_.output(plant_.state()));
    meas.true_euler_rad = plant_.state().euler_rad;
    meas.true_omega_B_radps = plant_.state().omega_B_radps;
    sensor_faults_.apply(t, meas);
    return meas;
}

RunLoop::References RunLoop::references(double t) const {
    const double lim = s_.reference_limit_rad;
    References r;
    r.roll = std::clamp(reference_at(s_.roll_ref, t), -lim, lim);
    r.pitch = std::clamp(reference_at(s_.pitch_ref, t), -lim, lim);
    r.yaw_rate = std::clamp(reference_at(s_.yaw_rate_ref, t), -10.0, 10.0);
    r.roll_rate = std::clamp(reference_at(s_.roll_rate_ref, t), -10.0, 10.0);
    r.pitch_rate = std::clamp(reference_at(s_.pitch_rate_ref, t), -10.0, 10.0);
    r.throttle = s_.throttle_hover ? hover_cmd_ : reference_at(s_.throttle_ref, t);
    return r;
}

// Sensor set for the step; values beyond the DBC ranges are clipped to them
// (the plant's true values stay in signals.csv). std::clamp keeps a NaN a
// NaN: the encoder refuses a non-finite value (kNonFinite) and that frame is
// not sent.
bool RunLoop::send_sensor_set(StepRequest& req, const plant::Measurement& meas, const References& ref) {
    if (dronecan_) {
        VehicleReference vr;
        vr.rate_mode = run_mode_ == can::Mode::kRate;
        vr.mode = run_mode_;
        vr.roll_rad = ref.roll;
        vr.pitch_rad = ref.pitch;
        vr.yaw_rate_radps = ref.yaw_rate;
        vr.roll_rate_radps = ref.roll_rate;
        vr.pitch_rate_radps = ref.pitch_rate;
        vr.throttle = ref.throttle;
        if (!dronecan_->publish(req, meas, vr, plant_.state(), in_.esc_cmd, cause_)) {
            cause_ += " at t = " + std::to_string(req.t_s) + " s";
            return false;
        }
        return true;
    }
    auto clip = [](double v, double a) { return std::clamp(v, -a, a); };
    const std::uint8_t ctr = req.counter;
    can::Frame frames[4];
    can::CodecStatus enc[4];
    enc[0] = can::encode(can::Attitude{clip(meas.euler_rad(0), 3.1416), clip(meas.euler_rad(1), 1.5708),
                                       clip(wrap_pi(meas.euler_rad(2)), 3.1416)},
                         ctr, frames[0]);
    enc[1] = can::encode(can::Rates{clip(meas.omega_B_radps(0), 30), clip(meas.omega_B_radps(1), 30),
                                    clip(meas.omega_B_radps(2), 30)},
                         ctr, frames[1]);
    if (run_mode_ == can::Mode::kRate) {
        enc[2] = can::encode(can::RateSetpoint{ref.roll_rate, ref.pitch_rate, ref.yaw_rate}, ctr, frames[2]);
    } else {
        enc[2] = can::encode(can::Setpoint{ref.roll, ref.pitch, ref.yaw_rate}, ctr, frames[2]);
    }
    enc[3] = can::encode(can::BenchSync{req.step, run_mode_, std::clamp(ref.throttle, 0.0, 1.0)}, frames[3]);
    req.t_send_ns = clock::realtime_ns();  // latency is measured from here
    if (s_.protocol == Scenario::Protocol::kFd) {
        // One CAN FD container for the whole set, SYNC in its last slot.
        can::Frame ok[4];
        std::size_t n = 0;
        for (int i = 0; i < 4; ++i) {
            if (enc[i] != can::CodecStatus::kOk) {
                rec_.on_unencodable(req.t_s);
                continue;
            }
            ok[n++] = frames[i];
        }
        can::Frame fd;
        if (can::pack_container(can::kBenchContainerId, ok, n, fd) != can::CodecStatus::kOk) {
            cause_ = "internal: the sensor set did not fit its CAN FD container at t = " + std::to_string(req.t_s) + " s";
            return false;
        }
        if (bus_.send(fd) != can::TransportStatus::kOk) {
            cause_ = "send failed on " + bus_.name() + ": " + bus_.last_error() + " at t = " + std::to_string(req.t_s) + " s";
            return false;
        }
        return true;
    }
    for (int i = 0; i < 4; ++i) {
        if (enc[i] != can::CodecStatus::kOk) {
            rec_.on_unencodable(req.t_s);
            continue;
        }
        if (bus_.send(frames[i]) != can::TransportStatus::kOk) {
            cause_ = "send failed on " + bus_.name() + ": " + bus_.last_error() + " at t = " + std::to_string(req.t_s) + " s";
            return false;
        }
    }
    return true;
}

void RunLoop::send_flood() {
    // Straight onto the bus (logged), past the fault injector: the flood is
    // the fault.
    for (int j = 0; j < bus_.flood_frames(); ++j) {
        logged_.send(flood_.next());
        rec_.foreign_sent++;
    }
}

bool RunLoop::collect(const StepRequest& req, StepAnswer& a) {
    if (dronecan_) {
        for (int i = 0; i < rotors_; ++i) a.motors[i] = in_.esc_cmd(i);
        return dronecan_->collect(*policy_, req, a, cause_);
    }
    // Bounded: a controller that reboots for ever ends as silent.
    for (int restarts = 0;; ++restarts) {
        if (!collector_.collect(req, in_.esc_cmd, a, cause_)) return false;
        if (!a.restarted) return true;
        a.restarted = false;
        if (restarts == kMaxReplays || !replay_to_restarted(req, a)) {
            if (cause_.empty()) cause_ = "the controller restarted " + std::to_string(restarts + 1) + " times at one step";
            a.gave_up = true;
            return true;
        }
    }
}

bool RunLoop::replay_to_restarted(const StepRequest& req, StepAnswer& a) {
    // The keeper writes bus.log (mapped_log.hpp): all of it must be in the
    // file before it is read back.
    if (log_ == nullptr) {
        cause_ = "the controller restarted at step " + std::to_string(req.step) +
                 ", and this run keeps no bus.log to replay to it";
        return false;
    }
    if (!log_->sync()) {
        cause_ = "cannot flush bus.log before replaying it to the restarted controller";
        return false;
    }
    const auto timeout = std::chrono::microseconds(static_cast<long>(s_.silence_timeout_s * 1e6));
    const ReplayResult r = replay_history(o_.out_dir + "/bus.log", log_->lines(), raw_, timeout);
    rec_.replayed_frames += r.frames_sent;
    rec_.replay_mismatches += r.answers_differed;
    if (r.rebooted) {
        a.restarted = true;  // another boot during the replay: collect() starts it again
        return true;
    }
    if (!r.error.empty()) {
        cause_ = "replaying the history to the restarted controller at step " + std::to_string(req.step) + ": " + r.error;
        return false;
    }
    if (r.silent) {
        cause_ = "controller silent: it restarted at step " + std::to_string(req.step) + " (t = " + std::to_string(req.t_s) +
                 " s) and did not answer the replay of the run's history within " + std::to_string(s_.silence_timeout_s) +
                 " s of wall time";
        return false;
    }
    return true;
}

void RunLoop::settle(const StepAnswer& a, double t) {
    if (a.gave_up) {
        // Pure lockstep: the plant does not advance without the answer; after
        // silence_timeout_s of wall time the run ends here. A failed replay
        // to a restarted controller has given its own cause already.
        if (cause_.empty()) {
            cause_ = "controller silent: no answer to step " + std::to_string(std::lround(t / s_.dt_s)) + " (t = " +
                     std::to_string(t) + " s) within " + std::to_string(s_.silence_timeout_s) + " s of wall time";
        }
        return;
    }
    if (a.status_seen) last_faults_ = a.faults;
    if (a.dob_seen) std::copy(a.dhat_Nm, a.dhat_Nm + 3, dhat_);
    if (a.answered()) {
        for (int i = 0; i < rotors_; ++i) in_.esc_cmd(i) = a.motors[i];
        consecutive_ = 0;
        silent_periods_ = 0;
        return;
    }
    // Zero-order hold: the previous commands stay applied, or, in realtime,
    // the latest late ones where they came.
    for (int i = 0; i < rotors_; ++i) {
        if (a.late_set[i]) in_.esc_cmd(i) = a.late_motors[i];
    }
    rec_.missing_answers++;
    if (!realtime_) rec_.deadline_misses++;
    rec_.max_consecutive_lost = std::max(rec_.max_consecutive_lost, ++consecutive_);
    // Silence is periods in which nothing at all came from the controller.
    // A controller whose answers all come late (a slow board, or a loaded
    // machine) is counted in missing_answers and late_answers, and the run
    // goes on: ending it as "silent" would name the wrong failure, and make
    // a realtime run's outcome depend on the machine's speed.
    silent_periods_ = a.heard ? 0 : silent_periods_ + 1;
    if (silent_periods_ >= s_.silence_limit_periods) {
        cause_ = "controller silent: no frame from it for " + std::to_string(silent_periods_) + " periods, since t = " +
                 std::to_string(t - (silent_periods_ - 1) * s_.dt_s) + " s";
    }
}

void RunLoop::pace(double t) {
    // Sleeps until wall time t / pace since the start: the results do not
    // change (lockstep), only when they are seen.
    const double due = t_wall0_ + t / o_.pace;
    const double wait = due - clock::monotonic_s();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
}

void RunLoop::on_frame(std::int64_t timestamp_us, bool tx, const can::Frame& frame, bool error_frame) {
    telemetry_->frame(t_now_, timestamp_us, tx, frame, error_frame);
}

void RunLoop::note_fault_edges(double t) {
    if (telemetry_ == nullptr) return;
    const double t1 = t + s_.dt_s;
    auto in_period = [&](double at) { return at >= t && at < t1; };
    for (const auto& f : s_.plant_faults) {
        if (in_period(f.at_s)) telemetry_->event(f.at_s, to_string(f.kind), true, "");
        if (f.duration_s < 1e299 && in_period(f.at_s + f.duration_s)) {
            telemetry_->event(f.at_s + f.duration_s, to_string(f.kind), false, "");
        }
    }
    for (const auto& f : s_.can_faults) {
        const std::string kind = std::string("can_") + to_string(f.kind);
        if (in_period(f.start_s)) telemetry_->event(f.start_s, kind, true, to_string(f.direction));
        if (in_period(f.end_s)) telemetry_->event(f.end_s, kind, false, to_string(f.direction));
    }
}

void RunLoop::record(double t, const References& ref, const plant::StepResult& r, const StepAnswer& a,
                     const StepRequest& req, const plant::Measurement& meas) {
    const bool answered = a.answered();
    Row row;
    row.t_s = t + s_.dt_s;
    row.ref_deg[0] = ref.roll * kRad2Deg;
    row.ref_deg[1] = ref.pitch * kRad2Deg;
    row.ref_deg[2] = ref.yaw_rate * kRad2Deg;
    row.rate_ref_dps[0] = ref.roll_rate * kRad2Deg;
    row.rate_ref_dps[1] = ref.pitch_rate * kRad2Deg;
    for (int i = 0; i < 3; ++i) {
        row.euler_deg[i] = r.state.euler_rad(i) * kRad2Deg;
        row.rate_dps[i] = r.state.omega_B_radps(i) * kRad2Deg;
        row.dist_Nm[i] = in_.disturbance_torque_B_Nm(i);
        row.dhat_Nm[i] = dhat_[i];
    }
    row.rotors = rotors_;
    for (int i = 0; i < rotors_; ++i) {
        row.motor[i] = in_.esc_cmd(i);
        row.rotor_radps[i] = r.state.rotor_speed_radps(i);
    }
    row.answered = answered;
    row.faults = last_faults_;
    row.band_lo = std::clamp(ref.throttle - band_half_, esc_lo_, esc_hi_);
    row.band_hi = std::clamp(ref.throttle + band_half_, esc_lo_, esc_hi_);
    telemetry::PeriodTelemetry tm;
    tm.answer_latency_us = answered ? static_cast<double>(a.t_answer_ns - req.t_send_ns) / 1e3 : std::nan("");
    tm.lateness_us = realtime_ ? last_lateness_us_ : std::nan("");
    tm.deadline_misses = rec_.deadline_misses;
    tm.deadline_missed = rec_.deadline_misses != misses_before_;
    if (telemetry_ != nullptr && sensed_channel_) {
        double euler_deg[3], rate_dps[3];
        for (int i = 0; i < 3; ++i) {
            euler_deg[i] = meas.euler_rad(i) * kRad2Deg;
            rate_dps[i] = meas.omega_B_radps(i) * kRad2Deg;
        }
        telemetry_->sensed(t, euler_deg, rate_dps);
    }
    report_.add_row(row, tm);
    if (log_ != nullptr) log_->flush();  // a killed bench loses at most this period
}

RunLoop::Outcome RunLoop::step(long k) {
    const double t = static_cast<double>(k) * s_.dt_s;
    t_now_ = t;
    misses_before_ = rec_.deadline_misses;
    bus_.set_time(t);
    if (realtime_) realtime_tick();
    if (o_.pace > 0 && !realtime_) pace(t);  // --pace: lockstep held to X times real time
    note_fault_edges(t);  // scenario faults -> signals.mcap /events
    const plant::Measurement meas = sense(t);
    const References ref = references(t);
    in_.disturbance_torque_B_Nm = dist_.sample(t);

    StepRequest req;
    req.t_s = t;
    req.step = static_cast<std::uint32_t>(k);
    req.counter = can::counter_for_step(req.step);
    req.expected_frames = expected_frames_;
    req.expects_dob = expects_dob_;
    req.expects_autotune = s_.control == Scenario::Control::kRelayAutotune;
    req.rotors = rotors_;
    req.period_end = period_end_;
    if (!send_sensor_set(req, meas, ref)) return Outcome::kInfrastructure;
    send_flood();

    StepAnswer a = StepAnswer::for_rotors(rotors_);
    if (!collect(req, a)) return Outcome::kInfrastructure;
    if (a.answered()) rec_.add_latency(static_cast<double>(a.t_answer_ns - req.t_send_ns) / 1e3);
    settle(a, t);
    if (a.gave_up) return Outcome::kStop;  // the plant stays at t: nothing is recorded for this step
    if (dronecan_) dronecan_->esc_timeouts(t, in_.esc_cmd);  // ESCs without a command for command_timeout_s stop

    path_.set_commands(in_.esc_cmd, s_.dt_s);
    const plant::StepResult r = plant_.step(s_.dt_s, in_, path_.enabled() ? &path_ : nullptr);
    ++periods_stepped_;
    // The row holds the response at t + dt; its reference is taken at the
    // same instant, so that an error compares samples of one time.
    record(t, references(t + s_.dt_s), r, a, req, meas);
    if (r.status == plant::StepStatus::kSingularityApproach) {
        cause_ = "the plant reached the pitch singularity bound at t = " + std::to_string(r.t_s) + " s";
    }
    if (!cause_.empty()) return Outcome::kStop;
    if (o_.progress && clock::monotonic_s() > next_progress_) {
        next_progress_ = clock::monotonic_s() + 2.0;
        std::fprintf(stderr, "[hilbench] t = %.1f / %.1f s (%.0f %%), %.0fx real time\n", t, s_.duration_s,
                     100.0 * t / s_.duration_s, t / (clock::monotonic_s() - t_wall0_));
    }
    return Outcome::kContinue;
}

ProtocolSummary RunLoop::protocol_summary() const {
    const bool fd = s_.protocol == Scenario::Protocol::kFd;
    const double sim_s = static_cast<double>(periods_stepped_) * s_.dt_s;
    const double wire_s = logged_.wire_seconds(s_.bitrate_bps, s_.data_bitrate_bps);
    ProtocolSummary p;
    p.kind = to_string(s_.protocol);
    if (dronecan_) p.dronecan = dronecan_->summary(sim_s);
    p.bitrate_bps = s_.bitrate_bps;
    if (fd) p.data_bitrate_bps = s_.data_bitrate_bps;
    p.frames = logged_.frames_tx() + logged_.frames_rx();
    p.fd_frames = logged_.fd_frames();
    p.frames_per_period =
        periods_stepped_ > 0 ? static_cast<double>(p.frames) / static_cast<double>(periods_stepped_) : 0.0;
    p.wire_s = wire_s;
    p.bus_load_percent = sim_s > 0 ? 100.0 * wire_s / sim_s : 0.0;
    p.stuffing = "worst case";
    return p;
}

void RunLoop::finish() {
    // Frames still held back by a delay or reorder fault go out now, so the
    // log and the counts hold everything that was sent.
    bus_.flush();
    // The run ends when its logs are in their files: the keeper formats them
    // on the other core (mapped_log.hpp), and what it still has to do
    // counts in the wall time.
    if (log_ != nullptr) log_->sync();
    report_.sync_signals();
    rec_.wall_s = clock::monotonic_s() - t_wall0_;
    rec_.frames_tx = logged_.frames_tx();
    rec_.frames_rx = logged_.frames_rx();
    // Every error frame bus.log holds, whichever read met it (the answer
    // collector, a drain, a replay): bus.log = frames_tx + frames_rx +
    // error_frames, line for line.
    rec_.error_frames = logged_.error_frames();
    rec_.fault_start_s = std::min(bus_.first_fault_start_s(), sensor_faults_.first_start_s());
    if (rec_.duplicates > bus_.duplicated) {
        // Two answers to one step that the bench did not duplicate itself:
        // a second controller (or an orphaned node) is answering on this bus.
        rec_.warnings.push_back(std::to_string(rec_.duplicates - bus_.duplicated) +
                                " duplicate motor frames that no fault injected: is a second controller answering on " +
                                bus_.name() + "?");
    }
    rec_.injected = bus_.counts();
    {
        const auto& t = plant_.total_stats();
        const auto& so = plant_.options();
        const double periods = static_cast<double>(std::max<long>(periods_stepped_, 1));
        PlantSolverSummary ps;
        ps.integrator = "CVODE Adams";
        ps.integration = so.integration == plant::Integration::kRestart ? "restart"
                         : so.split_angles                                ? "continuous"
                                                                          : "continuous-rate";
        ps.vector_ops = so.integration == plant::Integration::kRestart || !so.fixed_length_vector_ops ? "serial" : "fixed";
        ps.rtol = so.rtol;
        ps.atol = so.atol;
        ps.periods = periods_stepped_;
        ps.steps = t.steps;
        ps.rhs_evals = t.rhs_evals;
        ps.error_test_failures = t.error_test_failures;
        ps.restarts = t.restarts;
        ps.steps_per_period = static_cast<double>(t.steps) / periods;
        ps.rhs_evals_per_period = static_cast<double>(t.rhs_evals) / periods;
        rec_.plant_solver = ps;
    }
    rec_.protocol = protocol_summary();
    rec_.bus_load_percent = rec_.protocol->bus_load_percent;
    if (rec_.controller_restarts > 0) {
        std::string w = "the controller restarted " + std::to_string(rec_.controller_restarts) + " time(s)";
        if (policy_->pure_lockstep()) {
            w += "; " + std::to_string(rec_.replayed_frames) + " bench frames of the run's history were replayed to it";
            if (rec_.replay_mismatches > 0) {
                w += ", and " + std::to_string(rec_.replay_mismatches) +
                     " of its answers differed from its predecessor's: the controller is not deterministic, so the "
                     "run after the restart is not what an undisturbed run gives";
            }
        } else {
            w += "; with on_missing_answer: hold (or realtime) its lost state is not rebuilt";
        }
        rec_.warnings.push_back(w);
    }
}

}  // namespace hilbench::bench
