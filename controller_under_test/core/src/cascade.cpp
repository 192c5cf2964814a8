#include "hilbench/controller/cascade.hpp"

namespace hilbench::controller {
namespace {

// rate_override: nullptr, or n_override given rate references that replace
// the outer loop's output: 1 = p* only (relay autotune), 3 = p*, q*, r*
// (rate mode). An overridden outer PID is not updated, so it cannot wind up.
void outer_loop(VelocityPid (&outer)[2], const CommonConfig& c, const Measurement& m, const Setpoint& sp,
                const int (&sat)[3], const Scalar* rate_override, int n_override, Command& out) {
    const Scalar lim = c.attitude_ref_limit_rad;
    const Scalar ref[2] = {clamp(sp.roll_rad, -lim, lim), clamp(sp.pitch_rad, -lim, lim)};
    const Scalar meas[2] = {m.roll_rad, m.pitch_rad};
    const int n = rate_override != nullptr ? n_override : 0;
    for (int a = 0; a < 2; ++a) {
        if (a < n) {
            out.rate_ref_radps[a] = clamp(rate_override[a], -c.rate_ref_limit_radps, c.rate_ref_limit_radps);
            continue;
        }
        // The inner loop's torque limit on this axis from the last sample.
        outer[a].set_downstream_saturation(sat[a]);
        out.rate_ref_radps[a] = clamp(outer[a].update(ref[a] - meas[a]), -c.rate_ref_limit_radps, c.rate_ref_limit_radps);
    }
    out.rate_ref_radps[2] = clamp(n >= 3 ? rate_override[2] : sp.yaw_rate_radps, -Scalar(10), Scalar(10));
}

void finish(const Mixer& mixer, const Setpoint& sp, Command& out, int (&sat)[3]) {
    const MixResult r = mixer.mix(out.tau_request_Nm, sp.throttle);
    out.saturated = false;
    for (int i = 0; i < 6; ++i) {
        out.motor[i] = r.motor[i];
    }
    for (int a = 0; a < 3; ++a) {
        out.tau_applied_Nm[a] = r.tau_Nm[a];
        sat[a] = r.saturation[a];
        out.saturated = out.saturated || r.saturation[a] != 0;
    }
}

}  // namespace

void SmcDobPidController::configure(const SmcDobPidConfig& c) {
    c_ = c;
    const Scalar inertia[3] = {c.common.model.Ixx_kgm2, c.common.model.Iyy_kgm2, c.common.model.Izz_kgm2};
    const SmcDobGains* g[3] = {&c.roll, &c.pitch, &c.yaw};
    for (int a = 0; a < 3; ++a) {
        inner_[a].set_gains(*g[a]);
        inner_[a].set_b(Scalar(1) / inertia[a]);  // b = 1/I (eq. 8)
        inner_[a].set_dt(c.common.dt_s);
    }
    for (auto& o : outer_) {
        o.set_gains(c.outer);
        o.set_dt(c.common.dt_s);
    }
    mixer_.set_model(c.common.model.mixer);
    reset(Measurement{});
}

void SmcDobPidController::reset(const Measurement& m) {
    const Scalar rates[3] = {m.p_radps, m.q_radps, m.r_radps};
    for (int a = 0; a < 3; ++a) {
        inner_[a].reset(rates[a]);
        sat_[a] = 0;
    }
    for (auto& o : outer_) {
        o.reset(0);
    }
}

Command SmcDobPidController::update(const Measurement& m, const Setpoint& sp) { return step(m, sp, nullptr, 0); }

Command SmcDobPidController::update_with_roll_rate_ref(const Measurement& m, const Setpoint& sp, Scalar p_ref) {
    return step(m, sp, &p_ref, 1);
}

Command SmcDobPidController::update_with_rate_ref(const Measurement& m, const Setpoint& sp, const Scalar (&rate_ref_radps)[3]) {
    return step(m, sp, rate_ref_radps, 3);
}

Command SmcDobPidController::step(const Measurement& m, const Setpoint& sp, const Scalar* rate_override, int n_override) {
    Command out;
    outer_loop(outer_, c_.common, m, sp, sat_, rate_override, n_override, out);
    const Scalar rates[3] = {m.p_radps, m.q_radps, m.r_radps};
    for (int a = 0; a < 3; ++a) {
        const SmcDobOutput o = inner_[a].update(rates[a], out.rate_ref_radps[a]);
        out.tau_request_Nm[a] = o.u;
        out.d_hat_Nm[a] = o.d_hat;
    }
    finish(mixer_, sp, out, sat_);
    for (int a = 0; a < 3; ++a) {
        inner_[a].applied(out.tau_applied_Nm[a]);  // the observer sees what the plant got
    }
    return out;
}

void CascadePidController::configure(const CascadePidConfig& c) {
    c_ = c;
    for (int a = 0; a < 3; ++a) {
        inner_[a].set_gains(a == 2 ? c.yaw : c.inner);
        inner_[a].set_dt(c.common.dt_s);
    }
    for (auto& o : outer_) {
        o.set_gains(c.outer);
        o.set_dt(c.common.dt_s);
    }
    mixer_.set_model(c.common.model.mixer);
    reset(Measurement{});
}

void CascadePidController::reset(const Measurement&) {
    for (int a = 0; a < 3; ++a) {
        inner_[a].reset(0);
        sat_[a] = 0;
    }
    for (auto& o : outer_) {
        o.reset(0);
    }
}

Command CascadePidController::update(const Measurement& m, const Setpoint& sp) { return step(m, sp, nullptr, 0); }

Command CascadePidController::update_with_roll_rate_ref(const Measurement& m, const Setpoint& sp, Scalar p_ref) {
    return step(m, sp, &p_ref, 1);
}

Command CascadePidController::update_with_rate_ref(const Measurement& m, const Setpoint& sp, const Scalar (&rate_ref_radps)[3]) {
    return step(m, sp, rate_ref_radps, 3);
}

Command CascadePidController::step(const Measurement& m, const Setpoint& sp, const Scalar* rate_override, int n_override) {
    Command out;
    outer_loop(outer_, c_.common, m, sp, sat_, rate_override, n_override, out);
    const Scalar rates[3] = {m.p_radps, m.q_radps, m.r_radps};
    for (int a = 0; a < 3; ++a) {
        inner_[a].set_downstream_saturation(sat_[a]);
        out.tau_request_Nm[a] = inner_[a].update(out.rate_ref_radps[a] - rates[a]);
    }
    finish(mixer_, sp, out, sat_);
    return out;
}

}  // namespace hilbench::controller
