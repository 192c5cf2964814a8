#include "hilbench/controller_node/node.hpp"

#include <time.h>

#include <algorithm>

#include "hilbench/common/clock.hpp"

namespace hilbench::node {

// The core's failsafe flags are the status frame's fault bits (DBC value
// table of ST_Faults); the core does not depend on the codec, so the two
// definitions are tied together here, where both are in view.
static_assert(static_cast<int>(controller::kFlagInputNonFinite) == static_cast<int>(can::kFaultInputNonFinite));
static_assert(static_cast<int>(controller::kFlagInputStale) == static_cast<int>(can::kFaultInputStale));
static_assert(static_cast<int>(controller::kFlagInputOutOfRange) == static_cast<int>(can::kFaultInputOutOfRange));
static_assert(static_cast<int>(controller::kFlagFailsafeHold) == static_cast<int>(can::kFaultFailsafeHold));
static_assert(static_cast<int>(controller::kFlagFailsafeIdle) == static_cast<int>(can::kFaultFailsafeIdle));
static_assert(static_cast<int>(controller::kFlagOutputSaturated) == static_cast<int>(can::kFaultOutputSaturated));

namespace {

using can::CodecStatus;
using can::Frame;
using can::TransportStatus;
using namespace std::chrono_literals;

std::int64_t mono_ns() { return clock::monotonic_ns(); }

}  // namespace

ControllerNode::ControllerNode(const GainsFile& gains) : g_(gains) {
    smc_.configure(g_.smc);
    pid_.configure(g_.pid);
    fs_smc_.configure(g_.failsafe);
    fs_pid_.configure(g_.failsafe);
    controller::RelayConfig rc;
    rc.dt_s = g_.common().dt_s;
    tuner_.configure(rc);
}

bool ControllerNode::on_frame(const Frame& f, std::int64_t now_ns) {
    can::Message msg;
    const CodecStatus st = can::decode(f, msg);
    if (st == CodecStatus::kNotOurFrame) {
        ++stats_.foreign;
        return false;
    }
    if (st != CodecStatus::kOk) {
        ++stats_.errors[static_cast<int>(st)];
        e2e_fault_ = true;
        return false;
    }
    const Slot slot = slot_of(msg.msg);
    if (slot == Slot::kNone) {
        return false;  // a controller frame (another node, or our own echo)
    }
    if (slot == Slot::kSync && msg.sync.step_index == 0 && msg.sync.mode != sync_.mode) {
        // StepIndex 0 in a new mode starts a run (the bench probes readiness
        // with idle SYNCs first): every bench stream re-synchronises on it. A
        // duplicate of that SYNC has the same mode and stays a repeat.
        for (auto& r : rx_) {
            r.reset();
        }
    }
    const auto i = static_cast<std::size_t>(slot);
    const can::E2EResult e = rx_[i].check(msg.counter, now_ns);
    if (e.status == CodecStatus::kCounterRepeat) {
        ++stats_.errors[static_cast<int>(e.status)];
        e2e_fault_ = true;
        return false;  // a duplicate is never used twice
    }
    if (e.status == CodecStatus::kCounterJump) {
        ++stats_.errors[static_cast<int>(e.status)];
        e2e_fault_ = true;  // used, but reported
    }
    ++stats_.frames_rx;
    switch (slot) {
        case Slot::kSync:
            sync_ = msg.sync;
            last_sync_ns_ = now_ns;
            break;
        case Slot::kAttitude: att_ = msg.attitude; break;
        case Slot::kRates: rates_ = msg.rates; break;
        case Slot::kSetpoint: sp_ = msg.setpoint; break;
        case Slot::kRateSetpoint: rate_sp_ = msg.rate_setpoint; break;
        case Slot::kNone: break;
    }
    counters_[i] = msg.counter;
    return slot == Slot::kSync;
}

ControllerNode::Slot ControllerNode::slot_of(can::Msg m) {
    switch (m) {
        case can::Msg::kBenchSync: return Slot::kSync;
        case can::Msg::kBenchAttitude: return Slot::kAttitude;
        case can::Msg::kBenchRates: return Slot::kRates;
        case can::Msg::kBenchSetpoint: return Slot::kSetpoint;
        case can::Msg::kBenchRateSetpoint: return Slot::kRateSetpoint;
        default: return Slot::kNone;
    }
}

bool ControllerNode::set_complete() const {
    const Slot sp = sync_.mode == can::Mode::kRate ? Slot::kRateSetpoint : Slot::kSetpoint;
    const int step = counters_[static_cast<std::size_t>(Slot::kSync)];
    return counters_[static_cast<std::size_t>(Slot::kAttitude)] == step &&
           counters_[static_cast<std::size_t>(Slot::kRates)] == step && counters_[static_cast<std::size_t>(sp)] == step;
}

controller::Command ControllerNode::compute(bool fresh, std::uint8_t& flags) {
    const controller::Measurement m{att_.roll_rad, att_.pitch_rad, att_.yaw_rad,
                                    rates_.p_radps, rates_.q_radps, rates_.r_radps};
    controller::Setpoint sp;
    sp.roll_rad = sp_.roll_ref_rad;
    sp.pitch_rad = sp_.pitch_ref_rad;
    sp.yaw_rate_radps = sp_.yaw_rate_ref_radps;
    sp.throttle = sync_.throttle;
    flags = 0;
    const can::Mode requested = sync_.mode;
    if (requested != mode_) {
        // Entering run or autotune from idle/disarm starts from clean state.
        smc_.reset(m);
        pid_.reset(m);
        tuner_.reset();
        mode_ = requested;
    }
    if (mode_ == can::Mode::kIdle || mode_ == can::Mode::kDisarm) {
        controller::Command idle;
        for (auto& motor : idle.motor) {
            motor = g_.common().model.mixer.esc_min;
        }
        return idle;
    }
    if (mode_ == can::Mode::kRelayAutotune) {
        const std::uint8_t bad = controller::check_inputs(m, sp, g_.failsafe) | (fresh ? 0 : controller::kFlagInputStale);
        if (bad != 0) {
            flags = bad | controller::kFlagFailsafeIdle;
            controller::Command idle;
            for (auto& motor : idle.motor) {
                motor = g_.failsafe.idle_esc;
            }
            return idle;
        }
        const controller::Scalar p_ref = tuner_.update(m.roll_rad);
        return g_.kind == ControllerKind::kSmcDobPid ? smc_.update_with_roll_rate_ref(m, sp, p_ref)
                                                      : pid_.update_with_roll_rate_ref(m, sp, p_ref);
    }
    if (mode_ == can::Mode::kRate) {
        const controller::Scalar rr[3] = {rate_sp_.p_ref_radps, rate_sp_.q_ref_radps, rate_sp_.r_ref_radps};
        return g_.kind == ControllerKind::kSmcDobPid ? fs_smc_.update(smc_, m, sp, fresh, flags, &rr)
                                                      : fs_pid_.update(pid_, m, sp, fresh, flags, &rr);
    }
    return g_.kind == ControllerKind::kSmcDobPid ? fs_smc_.update(smc_, m, sp, fresh, flags)
                                                  : fs_pid_.update(pid_, m, sp, fresh, flags);
}

bool ControllerNode::answer(can::Transport& bus, bool fresh) {
    const std::int64_t t0 = mono_ns();
    std::uint8_t flags = 0;
    const controller::Command cmd = compute(fresh, flags);
    const std::int64_t t1 = mono_ns();
    if (!fresh) {
        ++stats_.stale_steps;
    }
    if (e2e_fault_) {
        flags |= can::kFaultE2E;
        e2e_fault_ = false;
    }
    const std::uint8_t counter = can::counter_for_step(sync_.step_index);
    Frame out[5];
    int n = 0;
    can::Motors a{{cmd.motor[0], cmd.motor[1], cmd.motor[2]}};
    can::Motors b{{cmd.motor[3], cmd.motor[4], cmd.motor[5]}};
    // The core keeps every motor within [esc_min, esc_max] within [0, 1], so
    // these encodes cannot fail; a failure would be a bug worth surfacing.
    bool ok = can::encode_motors(a, false, counter, out[n++]) == CodecStatus::kOk;
    ok = can::encode_motors(b, true, counter, out[n++]) == CodecStatus::kOk && ok;
    can::Status s;
    s.mode = mode_;
    s.faults = flags;
    s.step_echo = sync_.step_index & 0xFFFFFFu;
    s.compute_time_us =
        report_compute_time_ ? static_cast<std::uint16_t>(std::min<std::int64_t>((t1 - t0) / 1000, 65535)) : 0;
    ok = can::encode(s, counter, out[n++]) == CodecStatus::kOk && ok;
    if (g_.kind == ControllerKind::kSmcDobPid) {
        can::DobEstimate dob;
        for (int k = 0; k < 3; ++k) {
            dob.d_Nm[k] = std::clamp(cmd.d_hat_Nm[k], -3.0, 3.0);  // the DBC range of DOB_*
        }
        if (can::encode(dob, counter, out[n]) == CodecStatus::kOk) {
            ++n;
        }
    }
    if (mode_ == can::Mode::kRelayAutotune) {
        // The identified model (eqs. 19-22) travels back every period; the
        // bench derives the gains by eq. (23). Values beyond the frame's
        // ranges are reported as a failed identification, never clipped.
        can::AutotuneReport at;
        const auto st = tuner_.state();
        const auto& r = tuner_.result();
        at.state = st == controller::AutotuneState::kDone     ? can::AutotuneState::kDone
                   : st == controller::AutotuneState::kFailed ? can::AutotuneState::kFailed
                                                              : can::AutotuneState::kRunning;
        if (at.state == can::AutotuneState::kDone) {
            at.Kp = r.model.Kp;
            at.delay_s = r.model.delay_s;
            at.period_s = r.period_s;
        }
        if (can::encode(at, counter, out[n]) != CodecStatus::kOk) {
            at = can::AutotuneReport{can::AutotuneState::kFailed, 0, 0, 0};
            ok = can::encode(at, counter, out[n]) == CodecStatus::kOk && ok;
        }
        ++n;
    }
    if (!ok) {
        error_ = "internal: a reply frame failed to encode";
        return false;
    }
    for (int i = 0; i < n; ++i) {
        if (bus.send(out[i]) == TransportStatus::kOk) {
            ++stats_.frames_tx;
        } else {
            ++stats_.send_failures;
            error_ = "send failed";
            return false;
        }
    }
    ++stats_.steps;
    return true;
}

bool ControllerNode::announce_boot(can::Transport& bus) {
    Frame f;
    if (can::encode_boot_announcement(f) != CodecStatus::kOk) {
        error_ = "internal: the boot announcement failed to encode";
        return false;
    }
    if (bus.send(f) != TransportStatus::kOk) {
        ++stats_.send_failures;
        error_ = "send failed";
        return false;
    }
    ++stats_.frames_tx;
    return true;
}

int ControllerNode::run_lockstep(can::Transport& bus, const std::atomic<bool>& stop, long max_steps) {
    if (!announce_boot(bus)) {
        return 3;
    }
    Frame f;
    can::RxMeta meta;
    while (!stop.load() && (max_steps < 0 || static_cast<long>(stats_.steps) < max_steps)) {
        const TransportStatus st = bus.receive(f, meta, 20ms);
        if (st == TransportStatus::kTimeout || st == TransportStatus::kErrorFrame) {
            continue;
        }
        if (st != TransportStatus::kOk) {
            error_ = "receive failed";
            return 3;
        }
        if (on_frame(f, mono_ns())) {
            // A complete set: every part carries the SYNC's counter.
            const bool fresh = set_complete();
            if (!answer(bus, fresh)) {
                return 3;
            }
        }
    }
    return 0;
}

int ControllerNode::run_free(can::Transport& bus, const std::atomic<bool>& stop, long max_steps) {
    report_compute_time_ = true;
    if (!announce_boot(bus)) {
        return 3;
    }
    const auto period_ns = static_cast<std::int64_t>(g_.common().dt_s * 1e9);
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    Frame f;
    can::RxMeta meta;
    while (!stop.load() && (max_steps < 0 || static_cast<long>(stats_.steps) < max_steps)) {
        next.tv_nsec += period_ns;
        while (next.tv_nsec >= 1'000'000'000L) {
            next.tv_nsec -= 1'000'000'000L;
            ++next.tv_sec;
        }
        // Absolute deadline: no drift; EINTR (a signal) just re-checks stop.
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
            if (stop.load()) {
                return 0;
            }
        }
        // Drain what arrived during the period.
        for (;;) {
            const TransportStatus st = bus.receive(f, meta, 0us);
            if (st == TransportStatus::kTimeout) {
                break;
            }
            if (st == TransportStatus::kOk) {
                on_frame(f, mono_ns());
            } else if (st != TransportStatus::kErrorFrame) {
                error_ = "receive failed";
                return 3;
            }
        }
        const bool fresh = last_sync_ns_ != 0 && mono_ns() - last_sync_ns_ <= g_.stale_periods * period_ns;
        if (last_sync_ns_ == 0) {
            continue;  // nothing to answer yet
        }
        if (!answer(bus, fresh)) {
            return 3;
        }
    }
    return 0;
}

}  // namespace hilbench::node
