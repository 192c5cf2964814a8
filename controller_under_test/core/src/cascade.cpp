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
    out.motor_count = r.motor_count;
    for (int i = 0; i < r.motor_count; ++i) {
        out.motor[i] = r.motor[i];
    }
    for (int a = 0; a < 3; ++a) {
        out.tau_applied_Nm[a] = r.tau_Nm[a];
        sat[a] = r.saturation[a];
        out.saturated = out.saturated || r.saturation[a] != 0;
    }
}

}  // namespace

void SmcDobInnerLoop::configure(const Config& c) {
    const Scalar inertia[3] = {c.common.model.Ixx_kgm2, c.common.model.Iyy_kgm2, c.common.model.Izz_kgm2};
    const SmcDobGains* g[3] = {&c.roll, &c.pitch, &c.yaw};
    for (int a = 0; a < 3; ++a) {
        axis_[a].set_gains(*g[a]);
        axis_[a].set_b(Scalar(1) / inertia[a]);  // b = 1/I (eq. 8)
        axis_[a].set_dt(c.common.dt_s);
    }
}

void SmcDobInnerLoop::reset(const Measurement& m) {
    const Scalar rates[3] = {m.p_radps, m.q_radps, m.r_radps};
    for (int a = 0; a < 3; ++a) axis_[a].reset(rates[a]);
}

void SmcDobInnerLoop::update(const Scalar (&rates_radps)[3], const int (&)[3], Command& out) {
    for (int a = 0; a < 3; ++a) {
        const SmcDobOutput o = axis_[a].update(rates_radps[a], out.rate_ref_radps[a]);
        out.tau_request_Nm[a] = o.u;
        out.d_hat_Nm[a] = o.d_hat;
    }
}

void SmcDobInnerLoop::applied(const Command& out) {
    for (int a = 0; a < 3; ++a) axis_[a].applied(out.tau_applied_Nm[a]);
}

void PidInnerLoop::configure(const Config& c) {
    for (int a = 0; a < 3; ++a) {
        axis_[a].set_gains(a == 2 ? c.yaw : c.inner);
        axis_[a].set_dt(c.common.dt_s);
    }
}

void PidInnerLoop::reset(const Measurement&) {
    for (auto& p : axis_) p.reset(0);
}

void PidInnerLoop::update(const Scalar (&rates_radps)[3], const int (&sat)[3], Command& out) {
    for (int a = 0; a < 3; ++a) {
        axis_[a].set_downstream_saturation(sat[a]);
        out.tau_request_Nm[a] = axis_[a].update(out.rate_ref_radps[a] - rates_radps[a]);
    }
}

template <class InnerLoop>
void CascadeController<InnerLoop>::configure(const Config& c) {
    c_ = c;
    inner_.configure(c);
    for (auto& o : outer_) {
        o.set_gains(c.outer);
        o.set_dt(c.common.dt_s);
    }
    mixer_.set_model(c.common.model.mixer);
    reset(Measurement{});
}

template <class InnerLoop>
void CascadeController<InnerLoop>::reset(const Measurement& m) {
    inner_.reset(m);
    for (int& s : sat_) s = 0;
    for (auto& o : outer_) o.reset(0);
}

template <class InnerLoop>
Command CascadeController<InnerLoop>::update(const Measurement& m, const Setpoint& sp) {
    return step(m, sp, nullptr, 0);
}

template <class InnerLoop>
Command CascadeController<InnerLoop>::update_with_roll_rate_ref(const Measurement& m, const Setpoint& sp, Scalar p_ref) {
    return step(m, sp, &p_ref, 1);
}

template <class InnerLoop>
Command CascadeController<InnerLoop>::update_with_rate_ref(const Measurement& m, const Setpoint& sp,
                                                           const Scalar (&rate_ref_radps)[3]) {
    return step(m, sp, rate_ref_radps, 3);
}

template <class InnerLoop>
Command CascadeController<InnerLoop>::step(const Measurement& m, const Setpoint& sp, const Scalar* rate_override,
                                           int n_override) {
    Command out;
    outer_loop(outer_, c_.common, m, sp, sat_, rate_override, n_override, out);  // -> p*, q*, r*
    const Scalar rates[3] = {m.p_radps, m.q_radps, m.r_radps};
    inner_.update(rates, sat_, out);  // p*, q*, r*, rates -> torque requests
    finish(mixer_, sp, out, sat_);    // torque requests -> motors, applied torques, saturation
    inner_.applied(out);              // applied torques -> the inner loop's observer
    return out;
}

template class CascadeController<SmcDobInnerLoop>;
template class CascadeController<PidInnerLoop>;

}  // namespace hilbench::controller
