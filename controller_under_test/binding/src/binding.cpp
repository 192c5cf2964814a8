#include "hilbench/controller_binding/binding.hpp"

#include <limits>

namespace hilbench::binding {

// The core's failsafe flags are the status frame's fault bits (DBC value
// table of ST_Faults); the core does not depend on the codec, so the two
// definitions are tied together here, where both are in view.
static_assert(static_cast<int>(controller::kFlagInputNonFinite) == static_cast<int>(can::kFaultInputNonFinite));
static_assert(static_cast<int>(controller::kFlagInputStale) == static_cast<int>(can::kFaultInputStale));
static_assert(static_cast<int>(controller::kFlagInputOutOfRange) == static_cast<int>(can::kFaultInputOutOfRange));
static_assert(static_cast<int>(controller::kFlagFailsafeHold) == static_cast<int>(can::kFaultFailsafeHold));
static_assert(static_cast<int>(controller::kFlagFailsafeIdle) == static_cast<int>(can::kFaultFailsafeIdle));
static_assert(static_cast<int>(controller::kFlagOutputSaturated) == static_cast<int>(can::kFaultOutputSaturated));
static_assert(static_cast<int>(can::CodecStatus::kCounterJump) < kCodecStatusCount);

using can::CodecStatus;
using can::Frame;

const char* kind_name(ControllerKind k) noexcept {
    return k == ControllerKind::kSmcDobPid ? "smc_dob_pid" : "cascade_pid";
}

void Binding::configure(const BindingConfig& c) {
    c_ = c;
    smc_.configure(c_.smc);
    pid_.configure(c_.pid);
    fs_smc_.configure(c_.failsafe);
    fs_pid_.configure(c_.failsafe);
    controller::RelayConfig rc;
    rc.dt_s = c_.common().dt_s;
    tuner_.configure(rc);
}

bool Binding::on_frame(const Frame& f, std::int64_t now_ns) {
    run_started_ = false;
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
        run_started_ = true;
    }
    const auto i = static_cast<unsigned>(slot);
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
        case Slot::kSync: sync_ = msg.sync; break;
        case Slot::kAttitude: att_ = msg.attitude; break;
        case Slot::kRates: rates_ = msg.rates; break;
        case Slot::kSetpoint: sp_ = msg.setpoint; break;
        case Slot::kRateSetpoint: rate_sp_ = msg.rate_setpoint; break;
        case Slot::kNone: break;
    }
    counters_[i] = msg.counter;
    return slot == Slot::kSync;
}

Binding::Slot Binding::slot_of(can::Msg m) {
    switch (m) {
        case can::Msg::kBenchSync: return Slot::kSync;
        case can::Msg::kBenchAttitude: return Slot::kAttitude;
        case can::Msg::kBenchRates: return Slot::kRates;
        case can::Msg::kBenchSetpoint: return Slot::kSetpoint;
        case can::Msg::kBenchRateSetpoint: return Slot::kRateSetpoint;
        default: return Slot::kNone;
    }
}

bool Binding::set_complete() const {
    const Slot sp = sync_.mode == can::Mode::kRate ? Slot::kRateSetpoint : Slot::kSetpoint;
    const int step = counters_[static_cast<unsigned>(Slot::kSync)];
    return step >= 0 && counters_[static_cast<unsigned>(Slot::kAttitude)] == step &&
           counters_[static_cast<unsigned>(Slot::kRates)] == step && counters_[static_cast<unsigned>(sp)] == step;
}

controller::Command Binding::compute(bool fresh, std::uint8_t& flags) {
    // The codec carries doubles; the core runs in its own Scalar (float on
    // the firmware), so every value is converted here, once.
    using S = controller::Scalar;
    const controller::Measurement m{S(att_.roll_rad), S(att_.pitch_rad), S(att_.yaw_rad),
                                    S(rates_.p_radps), S(rates_.q_radps), S(rates_.r_radps)};
    controller::Setpoint sp;
    sp.roll_rad = S(sp_.roll_ref_rad);
    sp.pitch_rad = S(sp_.pitch_ref_rad);
    sp.yaw_rate_radps = S(sp_.yaw_rate_ref_radps);
    sp.throttle = S(sync_.throttle);
    flags = 0;
    const can::Mode requested = sync_.mode;
    if (requested != mode_) {
        // Entering run or autotune from idle/disarm starts from clean state.
        smc_.reset(m);
        pid_.reset(m);
        tuner_.reset();
        mode_ = requested;
    }
    const bool smc = c_.kind == ControllerKind::kSmcDobPid;
    if (mode_ == can::Mode::kIdle || mode_ == can::Mode::kDisarm) {
        controller::Command idle;
        for (auto& motor : idle.motor) {
            motor = c_.common().model.mixer.esc_min;
        }
        return idle;
    }
    if (mode_ == can::Mode::kRelayAutotune) {
        const std::uint8_t bad = controller::check_inputs(m, sp, c_.failsafe) | (fresh ? 0 : controller::kFlagInputStale);
        if (bad != 0) {
            flags = bad | controller::kFlagFailsafeIdle;
            controller::Command idle;
            for (auto& motor : idle.motor) {
                motor = c_.failsafe.idle_esc;
            }
            return idle;
        }
        const controller::Scalar p_ref = tuner_.update(m.roll_rad);
        return smc ? smc_.update_with_roll_rate_ref(m, sp, p_ref) : pid_.update_with_roll_rate_ref(m, sp, p_ref);
    }
    if (mode_ == can::Mode::kRate) {
        const controller::Scalar rr[3] = {S(rate_sp_.p_ref_radps), S(rate_sp_.q_ref_radps), S(rate_sp_.r_ref_radps)};
        return smc ? fs_smc_.update(smc_, m, sp, fresh, flags, &rr) : fs_pid_.update(pid_, m, sp, fresh, flags, &rr);
    }
    return smc ? fs_smc_.update(smc_, m, sp, fresh, flags) : fs_pid_.update(pid_, m, sp, fresh, flags);
}

void Binding::step(bool fresh) {
    cmd_ = compute(fresh, flags_);
    ++stats_.steps;
    if (!fresh) {
        ++stats_.stale_steps;
    }
}

bool Binding::encode_reply(std::uint16_t compute_time_us, Reply& out) {
    out.count = 0;
    std::uint8_t flags = flags_;
    if (e2e_fault_) {
        flags |= can::kFaultE2E;
        e2e_fault_ = false;
    }
    const std::uint8_t counter = can::counter_for_step(sync_.step_index);
    Frame* f = out.frames;
    int n = 0;
    // The airframe's rotors, three to a frame (A, B, then C and D for more
    // than six); the slots past the last rotor carry no_rotor (NaN). The
    // core keeps every motor within [esc_min, esc_max] within [0, 1], so
    // these encodes cannot fail; a failure would be a bug worth surfacing.
    const int rotors = motor_count();
    bool ok = true;
    for (int g = 0; g < can::motor_frames(rotors); ++g) {
        can::Motors mo;
        for (int k = 0; k < can::kMotorsPerFrame; ++k) {
            const int i = g * can::kMotorsPerFrame + k;
            mo.cmd[k] = i < rotors ? double(cmd_.motor[i]) : std::numeric_limits<double>::quiet_NaN();
        }
        ok = can::encode_motors(mo, g, counter, f[n++]) == CodecStatus::kOk && ok;
    }
    can::Status s;
    s.mode = mode_;
    s.faults = flags;
    s.step_echo = sync_.step_index & 0xFFFFFFu;
    s.compute_time_us = compute_time_us;
    ok = can::encode(s, counter, f[n++]) == CodecStatus::kOk && ok;
    if (c_.kind == ControllerKind::kSmcDobPid) {
        can::DobEstimate dob;
        for (int k = 0; k < 3; ++k) {
            // The DBC range of DOB_* is +-3 N*m.
            dob.d_Nm[k] = double(controller::clamp(cmd_.d_hat_Nm[k], controller::Scalar(-3), controller::Scalar(3)));
        }
        if (can::encode(dob, counter, f[n]) == CodecStatus::kOk) {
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
            at.Kp = double(r.model.Kp);
            at.delay_s = double(r.model.delay_s);
            at.period_s = double(r.period_s);
        }
        if (can::encode(at, counter, f[n]) != CodecStatus::kOk) {
            at = can::AutotuneReport{can::AutotuneState::kFailed, 0, 0, 0};
            ok = can::encode(at, counter, f[n]) == CodecStatus::kOk && ok;
        }
        ++n;
    }
    out.count = n;
    return ok;
}

bool Binding::encode_boot(Frame& out) { return can::encode_boot_announcement(out) == CodecStatus::kOk; }

}  // namespace hilbench::binding
