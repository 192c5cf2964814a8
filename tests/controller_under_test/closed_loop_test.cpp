// In-process closed loop: each controller against the nonlinear plant
// (plant_model), with the controller's own vehicle model. Roll, pitch and
// yaw-rate steps must settle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "hilbench/controller/autotune.hpp"
#include "hilbench/controller/cascade.hpp"
#include "hilbench/plant_model/plant.hpp"

namespace c = hilbench::controller;
namespace p = hilbench::plant;

namespace {

constexpr double kDt = 0.008;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Trace {
    double max_abs_err_late = 0;  // over the last second
    double mean_abs_err_late = 0;
    double max_motor = 0, min_motor = 1;
    bool finite = true;
};

template <typename Ctrl>
Trace run_step(Ctrl& ctrl, int axis, double step, double seconds) {
    p::VehicleParameters vp;
    p::Plant plant(vp);
    const p::State s = p::hover_state(vp);
    plant.reset(s);
    const double hover_cmd = vp.hover_speed_radps() / vp.rotor_speed_per_cmd_radps;
    p::Inputs in;
    in.esc_cmd = p::RotorVec::Constant(hover_cmd);
    Trace t;
    const int n = static_cast<int>(seconds / kDt);
    int late = 0;
    for (int k = 0; k < n; ++k) {
        const auto& st = plant.state();
        c::Measurement m{st.euler_rad(0), st.euler_rad(1), st.euler_rad(2),
                         st.omega_B_radps(0), st.omega_B_radps(1), st.omega_B_radps(2)};
        c::Setpoint sp;
        sp.throttle = hover_cmd;
        const bool on = k * kDt >= 0.5;
        if (axis == 0) sp.roll_rad = on ? step : 0;
        if (axis == 1) sp.pitch_rad = on ? step : 0;
        if (axis == 2) sp.yaw_rate_radps = on ? step : 0;
        const c::Command cmd = ctrl.update(m, sp);
        for (int i = 0; i < 6; ++i) {
            in.esc_cmd(i) = cmd.motor[i];
            t.max_motor = std::max(t.max_motor, cmd.motor[i]);
            t.min_motor = std::min(t.min_motor, cmd.motor[i]);
            t.finite = t.finite && std::isfinite(cmd.motor[i]);
        }
        const auto r = plant.step(kDt, in);
        EXPECT_EQ(r.status, p::StepStatus::kOk);
        const double y = axis == 2 ? r.state.omega_B_radps(2) : r.state.euler_rad(axis);
        if (k * kDt >= seconds - 1.0) {
            const double e = std::abs(y - step);
            t.max_abs_err_late = std::max(t.max_abs_err_late, e);
            t.mean_abs_err_late += e;
            ++late;
        }
    }
    t.mean_abs_err_late /= late;
    return t;
}

}  // namespace

// Both controllers of the paper, one test: the proposal settles within 4 s,
// the slower cascade PID within 6 s; both keep every motor command in range.
template <class Ctrl>
struct Settling;
template <>
struct Settling<c::SmcDobPidController> {
    static constexpr double kSeconds = 4.0;
    static constexpr const char* kName = "SMC-DOB/PID";
};
template <>
struct Settling<c::CascadePidController> {
    static constexpr double kSeconds = 6.0;
    static constexpr const char* kName = "cascade PID";
};

template <class Ctrl>
class ClosedLoopSteps : public ::testing::Test {};
using Controllers = ::testing::Types<c::SmcDobPidController, c::CascadePidController>;
TYPED_TEST_SUITE(ClosedLoopSteps, Controllers);

TYPED_TEST(ClosedLoopSteps, SettleRollPitchAndYawRateStepsWithMotorsInRange) {
    using S = Settling<TypeParam>;
    for (int axis = 0; axis < 3; ++axis) {
        TypeParam ctrl;
        ctrl.configure(typename TypeParam::Config{});
        const double step = axis == 2 ? 0.5 : 10 * kDeg;
        const Trace t = run_step(ctrl, axis, step, S::kSeconds);
        std::printf("%s axis %d: late max |e| %.4f, mean |e| %.4f (%s), motors [%.3f, %.3f]\n", S::kName, axis,
                    t.max_abs_err_late, t.mean_abs_err_late, axis == 2 ? "rad/s" : "rad", t.min_motor, t.max_motor);
        EXPECT_TRUE(t.finite);
        // Settled: within 1 deg (attitude) or 0.05 rad/s (yaw rate) on
        // average over the last second; the SMC chatters by design (sign()).
        EXPECT_LT(t.mean_abs_err_late, axis == 2 ? 0.05 : 1.0 * kDeg) << "axis " << axis;
        EXPECT_GE(t.min_motor, 0.0);
        EXPECT_LE(t.max_motor, 1.0);
    }
}

TEST(ClosedLoop, RelayAutotuneOnTheFullPlantGivesSensibleGains) {
    // Inner loop: the SMC-DOB rate controllers; outer loop on roll replaced by
    // the relay test with Kt = 1, amplitude 30 deg, hysteresis 15 deg (paper 4.2).
    c::SmcDobPidConfig cfg;
    c::SmcDob inner[3];
    const double inertia[3] = {cfg.common.model.Ixx_kgm2, cfg.common.model.Iyy_kgm2, cfg.common.model.Izz_kgm2};
    const c::SmcDobGains gains[3] = {cfg.roll, cfg.pitch, cfg.yaw};
    for (int a = 0; a < 3; ++a) {
        inner[a].set_gains(gains[a]);
        inner[a].set_b(1.0 / inertia[a]);
        inner[a].set_dt(kDt);
        inner[a].reset(0);
    }
    c::Mixer mixer;
    mixer.set_model(cfg.common.model.mixer);
    c::RelayAutotuner tuner;
    tuner.configure(c::RelayConfig{});
    p::VehicleParameters vp;
    p::Plant plant(vp);
    const p::State s = p::hover_state(vp);
    plant.reset(s);
    const double hover_cmd = vp.hover_speed_radps() / vp.rotor_speed_per_cmd_radps;
    p::Inputs in;
    int k = 0;
    for (; k < 5000 && tuner.state() == c::AutotuneState::kRunning; ++k) {
        const auto& st = plant.state();
        const double rate_ref[3] = {tuner.update(st.euler_rad(0)), -2.0 * st.euler_rad(1), 0.0};
        double tau[3];
        for (int a = 0; a < 3; ++a) {
            tau[a] = inner[a].update(st.omega_B_radps(a), rate_ref[a]).u;
        }
        const c::MixResult r = mixer.mix(tau, hover_cmd);
        for (int a = 0; a < 3; ++a) {
            inner[a].applied(r.tau_Nm[a]);
        }
        for (int i = 0; i < 6; ++i) {
            in.esc_cmd(i) = r.motor[i];
        }
        ASSERT_EQ(plant.step(kDt, in).status, p::StepStatus::kOk);
    }
    ASSERT_EQ(tuner.state(), c::AutotuneState::kDone) << "after " << k * kDt << " s";
    const auto& res = tuner.result();
    std::printf("relay autotune on the plant after %.2f s: period %.3f s, T = %.4f%+.4fi, G = %.4f%+.4fi, "
                "Kp = %.4f, d = %.4f s -> Kc = %.3f, tauI = %.3f s, tauD = %.4f s\n",
                k * kDt, res.period_s, res.T.re, res.T.im, res.G.re, res.G.im, res.model.Kp, res.model.delay_s,
                res.gains.Kc, res.gains.tauI_s, res.gains.tauD_s);
    // The figures docs/controller.md (item 9) and docs/paper_reproduction.md
    // quote for this run: period 2.33 s, Kp 0.961, d 0.041 s, Kc 9.49. The
    // run is deterministic (no noise), so the bounds are the docs' rounding;
    // a change that moves them must update the docs.
    EXPECT_NEAR(res.period_s, 2.33, 0.005);
    EXPECT_NEAR(res.model.Kp, 0.961, 0.0005);
    EXPECT_NEAR(res.model.delay_s, 0.041, 0.0005);
    EXPECT_NEAR(res.gains.Kc, 9.49, 0.005);
    EXPECT_TRUE(std::isfinite(res.gains.Kc) && std::isfinite(res.gains.tauI_s) && std::isfinite(res.gains.tauD_s));
}

TEST(ClosedLoop, Eq17VariantsCompared) {
    // Same roll step (10 deg at 0.5 s, back to 0 at 2.5 s) with a constant
    // 0.1 N*m roll disturbance torque, for the consistent readout
    // d_hat = z_hat + K2 y and the paper's printed d_hat = z_hat + K2 (y - y*).
    double mse_deg2[2] = {0, 0};
    double dhat_err_rms[2] = {0, 0};
    double dhat_late[2] = {0, 0};
    for (int v = 0; v < 2; ++v) {
        c::SmcDobPidConfig cfg;
        const auto variant = v == 0 ? c::DobVariant::kConsistent : c::DobVariant::kPaperEq17;
        cfg.roll.variant = cfg.pitch.variant = cfg.yaw.variant = variant;
        c::SmcDobPidController ctrl;
        ctrl.configure(cfg);
        p::VehicleParameters vp;
        p::Plant plant(vp);
        const p::State s = p::hover_state(vp);
        plant.reset(s);
        const double hover_cmd = vp.hover_speed_radps() / vp.rotor_speed_per_cmd_radps;
        p::Inputs in;
        in.disturbance_torque_B_Nm = p::Vec3(0.1, 0, 0);
        const int n = static_cast<int>(4.0 / kDt);
        int late = 0;
        for (int k = 0; k < n; ++k) {
            const auto& st = plant.state();
            c::Measurement m{st.euler_rad(0), st.euler_rad(1), st.euler_rad(2),
                             st.omega_B_radps(0), st.omega_B_radps(1), st.omega_B_radps(2)};
            c::Setpoint sp;
            sp.throttle = hover_cmd;
            const double t = k * kDt;
            sp.roll_rad = (t >= 0.5 && t < 2.5) ? 10 * kDeg : 0.0;
            const c::Command cmd = ctrl.update(m, sp);
            for (int i = 0; i < 6; ++i) in.esc_cmd(i) = cmd.motor[i];
            plant.step(kDt, in);
            const double e_deg = (plant.state().euler_rad(0) - sp.roll_rad) / kDeg;
            mse_deg2[v] += e_deg * e_deg;
            dhat_err_rms[v] += (cmd.d_hat_Nm[0] - 0.1) * (cmd.d_hat_Nm[0] - 0.1);
            if (t >= 3.5) {
                dhat_late[v] += cmd.d_hat_Nm[0];
                ++late;
            }
        }
        mse_deg2[v] /= n;
        dhat_err_rms[v] = std::sqrt(dhat_err_rms[v] / n);
        dhat_late[v] /= late;
    }
    std::printf("eq. (17) comparison, roll steps with a 0.1 N*m disturbance over 4 s:\n"
                "  consistent: MSE %.4f deg^2, d_hat rms error %.4f N*m, d_hat (last 0.5 s) %.4f N*m\n"
                "  paper eq17: MSE %.4f deg^2, d_hat rms error %.4f N*m, d_hat (last 0.5 s) %.4f N*m\n",
                mse_deg2[0], dhat_err_rms[0], dhat_late[0], mse_deg2[1], dhat_err_rms[1], dhat_late[1]);
    char buf[160];
    std::snprintf(buf, sizeof buf, "consistent %.4f / paper %.4f", mse_deg2[0], mse_deg2[1]);
    RecordProperty("mse_deg2", buf);
    // Both readouts estimate the injected torque once settled, within 20 %
    // (the plant's rotor torques are not the controller's linear model):
    // measured 0.1074 (consistent) and 0.0976 N*m (eq. 17 as printed). They
    // differ by -K2 y* (SmcDob.PaperEq17ReadoutDiffersByK2TimesTheReference),
    // and y* is not zero while the outer loop holds the attitude against the
    // torque, so they do not agree at rest: by 9 % here.
    EXPECT_NEAR(dhat_late[0], 0.1, 0.02);
    EXPECT_NEAR(dhat_late[1], 0.1, 0.02);
    EXPECT_LT(mse_deg2[0], 10.0);
    EXPECT_LT(mse_deg2[1], 10.0);
}
