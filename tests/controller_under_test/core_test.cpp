// The portable controller core against ideal plants and independent
// references. Tolerances are named with their reasons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hilbench/controller/autotune.hpp"
#include "hilbench/controller/cascade.hpp"
#include "hilbench/controller/failsafe.hpp"

using namespace hilbench::controller;

namespace {
constexpr double kDt = 0.008;
}

TEST(Observer, ConvergesWithTheDiscreteTimeConstantOfK2b) {
    // Ideal plant y' = b (u + d), exact for piecewise-constant u over dt.
    const double b = 1.0 / 0.0227;
    const double d = 0.12;  // N*m, constant
    SmcDob smc;
    SmcDobGains g;
    g.K1 = 0.0;  // observer alone (u = -d_hat)
    g.K2 = 0.2;
    smc.set_gains(g);
    smc.set_b(b);
    smc.set_dt(kDt);
    smc.reset(0.0);
    double y = 0.0;
    // Derivation (docs/controller.md): d_hat[k+1] - d = (1 - K2 b dt)(d_hat[k] - d).
    const double lambda = 1.0 - g.K2 * b * kDt;
    double err0 = 0.0;
    for (int k = 0; k < 200; ++k) {
        const auto o = smc.update(y, 0.0);
        const double err = o.d_hat - d;
        if (k == 0) {
            err0 = err;
        } else {
            // Exact geometric decay, up to round-off.
            EXPECT_NEAR(err, err0 * std::pow(lambda, k), 1e-12) << "k = " << k;
        }
        y += b * (o.u + d) * kDt;
    }
    // Continuous-time constant 1/(K2 b) = 0.1135 s for the paper's roll gains.
    EXPECT_NEAR(1.0 / (g.K2 * b), 0.1135, 1e-4);
}

TEST(Smc, ErrorEntersAndStaysInTheK1bDtBand) {
    const double b = 1.0 / 0.0227;
    SmcDob smc;
    smc.set_gains(SmcDobGains{0.5, 0.2, 0.0, DobVariant::kConsistent});
    smc.set_b(b);
    smc.set_dt(kDt);
    smc.reset(0.0);
    double y = 0.0;
    const double y_ref = 1.0;  // rad/s
    const double d = -0.05;    // N*m
    const double band = 0.5 * b * kDt;  // one switching step of the rate
    int entered = -1;
    for (int k = 0; k < 1000; ++k) {
        const auto o = smc.update(y, y_ref);
        y += b * (o.u + d) * kDt;
        if (entered < 0 && std::abs(y - y_ref) <= band) {
            entered = k;
        }
        if (entered >= 0 && k > entered + 60) {  // after the observer has converged
            ASSERT_LE(std::abs(y - y_ref), band * 1.05) << "left the band at k = " << k;
        }
    }
    ASSERT_GE(entered, 0);
    EXPECT_LT(entered, 20);
}

TEST(Pid, VelocityFormEqualsPositionalFormWhileUnsaturated) {
    PidGains g{3.61, 0.2, 0.0019, 10, -1e9, 1e9};
    VelocityPid vel;
    vel.set_gains(g);
    vel.set_dt(kDt);
    vel.reset(0);
    // Positional reference, written out from the documented equations.
    const double tauF = g.tauD_s / g.deriv_filter_N;
    double I = 0, D = 0, e1 = 0, p0 = 0;
    bool first = true;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0, 0.2);
    for (int k = 0; k < 5000; ++k) {
        const double e = n(rng);
        if (first) {
            e1 = e;
            first = false;
        }
        I += g.Kc * kDt / g.tauI_s * e;
        D = tauF / (tauF + kDt) * D + g.Kc * g.tauD_s / (tauF + kDt) * (e - e1);
        // The velocity form starts from u = 0 at the first error, so the
        // positional form's first P term is its offset.
        if (k == 0) p0 = g.Kc * e;
        const double u_pos = g.Kc * e + I + D - p0;
        e1 = e;
        const double u_vel = vel.update(e);
        ASSERT_NEAR(u_vel, u_pos, 1e-9 * (1 + std::abs(u_pos))) << "k = " << k;
    }
}

TEST(Pid, NoWindupUnderSaturation) {
    PidGains g{1.9, 0.7037, 0.0, 10, -1.0, 1.0};
    VelocityPid vel;
    vel.set_gains(g);
    vel.set_dt(kDt);
    vel.reset(0);
    // 5 s of a large positive error: output pinned at the limit.
    for (int k = 0; k < 625; ++k) {
        vel.update(2.0);
    }
    EXPECT_DOUBLE_EQ(vel.output(), 1.0);
    EXPECT_TRUE(vel.saturated());
    // Error reverses: a wound-up integrator (5 s * 2 * Kc/tauI = 27 units of
    // excess) would hold the output at +1 for seconds. Velocity form leaves
    // the limit on the first sample.
    const double u = vel.update(-0.5);
    EXPECT_LT(u, 1.0);
    // Positional form with an unbounded integral, for contrast.
    double I = 0;
    for (int k = 0; k < 625; ++k) I += g.Kc * kDt / g.tauI_s * 2.0;
    int samples_stuck = 0;
    while (std::min(1.0, g.Kc * -0.5 + I) >= 1.0 && samples_stuck < 100000) {
        I += g.Kc * kDt / g.tauI_s * -0.5;
        ++samples_stuck;
    }
    EXPECT_GT(samples_stuck, 1000) << "the wound-up reference would be stuck for > 8 s";
    // Downstream saturation withholds the integral increment.
    VelocityPid held;
    held.set_gains(PidGains{1.0, 0.5, 0.0, 10, -10, 10});
    held.set_dt(kDt);
    held.reset(0);
    held.update(1.0);
    held.set_downstream_saturation(+1);
    const double before = held.output();
    for (int k = 0; k < 100; ++k) held.update(1.0);
    EXPECT_DOUBLE_EQ(held.output(), before) << "no integration into a downstream limit";
}

namespace {
MixerModel mixer_model() { return MixerModel{}; }
}  // namespace

TEST(Mixer, RoundTripIsExactAndPairConstraintHolds) {
    Mixer m;
    m.set_model(mixer_model());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int k = 0; k < 10000; ++k) {
        const double tau[3] = {u(rng), u(rng), u(rng) * 0.1};
        double ub[3], back[3];
        m.u_bar_from_torque(tau, ub);
        m.torque_from_u_bar(ub, back);
        for (int a = 0; a < 3; ++a) {
            ASSERT_NEAR(back[a], tau[a], 1e-12);
        }
    }
    const double small[3] = {0.2, -0.1, 0.01};
    const MixResult r = m.mix(small, 0.55);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(r.motor[i] - 0.55, -(r.motor[i + 3] - 0.55), 1e-15) << "pair " << i + 1;
        EXPECT_EQ(r.saturation[i], 0);
        EXPECT_NEAR(r.tau_Nm[i], small[i], 1e-12);
    }
}

TEST(Mixer, SaturatedRequestsRespectTauMax) {
    Mixer m;
    m.set_model(mixer_model());
    const double throttle = 0.55;
    double tau_max[3];
    const MixResult probe = m.mix(std::array<double, 3>{0, 0, 0}.data(), throttle);
    m.torque_limits(probe.u_lim_N, tau_max);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-50, 50);
    for (int k = 0; k < 20000; ++k) {
        const double tau[3] = {u(rng), u(rng), u(rng)};
        const MixResult r = m.mix(tau, throttle);
        for (int a = 0; a < 3; ++a) {
            ASSERT_LE(std::abs(r.tau_Nm[a]), tau_max[a] * (1 + 1e-12));
            // The saturation flag points the way the request was cut.
            if (r.saturation[a] != 0) {
                ASSERT_EQ(r.saturation[a] > 0, tau[a] > r.tau_Nm[a]);
            }
        }
        for (int i = 0; i < 3; ++i) {
            ASSERT_LE(std::abs(r.u_bar_N[i]), r.u_lim_N * (1 + 1e-12));
        }
    }
}

TEST(Mixer, TorqueLimitsAreTheReachableBounds) {
    // Pinned by hand for l = 0.275 m, d = 0.0166 m, u = 3 N: 2 sqrt(3) l u =
    // 2.857884..., 4 l u = 3.3, 6 d u = 0.2988 N*m (the plant test
    // TorqueLimitsOfEquation5UnderPairConstraint finds the same from the
    // plant's own torque model).
    Mixer m;
    m.set_model(mixer_model());
    ASSERT_EQ(m.model().arm_length_m, 0.275);
    ASSERT_EQ(m.model().yaw_moment_arm_m, 0.0166);
    double tau_max[3];
    m.torque_limits(3.0, tau_max);
    EXPECT_NEAR(tau_max[0], 2.8578838324886475, 1e-12);
    EXPECT_NEAR(tau_max[1], 3.3, 1e-12);
    EXPECT_NEAR(tau_max[2], 0.2988, 1e-12);
    // A pure request far beyond them: roll and yaw are cut to exactly their
    // bounds (pure torques at vertices of the box). Pitch's 4 l u comes only
    // with 2 d u of yaw (vertex (-u, -u, +u)); a pure pitch torque reaches
    // 3 l u = 2.475 N*m (|u_bar_1| = 2 tau / (6 l) hits u first), and the
    // mixer's step 3 scales the request to it.
    const double want[3] = {2.8578838324886475, 2.475, 0.2988};
    for (int a = 0; a < 3; ++a) {
        double tau[3] = {0, 0, 0};
        tau[a] = 100.0;
        const MixResult r = m.mix(tau, 0.55);
        EXPECT_NEAR(r.tau_Nm[a], want[a], 1e-9) << "axis " << a;
        EXPECT_EQ(r.saturation[a], 1) << "axis " << a;
    }
}

TEST(SmcDob, PaperEq17ReadoutDiffersByK2TimesTheReference) {
    // From the same state, eq. (17) as printed reads d_hat = z_hat + K2 (y -
    // y*), the consistent inverse of eq. (15) z_hat + K2 y: they differ by
    // exactly -K2 y*; with y* = 0 throughout they are the same observer.
    SmcDobGains g;
    SmcDob cons, paper;
    cons.set_gains(g);
    g.variant = DobVariant::kPaperEq17;
    paper.set_gains(g);
    cons.reset(0.1);
    paper.reset(0.1);
    const double y = 0.3, y_ref = 0.5;
    const SmcDobOutput a = cons.update(y, y_ref), b = paper.update(y, y_ref);
    EXPECT_NEAR(b.d_hat - a.d_hat, -g.K2 * y_ref, 1e-15);
    SmcDob c2, p2;
    c2.set_gains(SmcDobGains{});
    p2.set_gains(g);
    c2.reset(0.0);
    p2.reset(0.0);
    for (int k = 0; k < 200; ++k) {
        const double yk = 0.2 * std::sin(0.1 * k);
        const SmcDobOutput x = c2.update(yk, 0.0), z = p2.update(yk, 0.0);
        ASSERT_EQ(x.d_hat, z.d_hat) << "step " << k;
        ASSERT_EQ(x.u, z.u) << "step " << k;
    }
}

TEST(SmcDob, BoundaryLayerIsLinearInsideAndTheSignOutside) {
    // u + d_hat = -K1 sat(e / Phi): the boundary layer (gains file
    // boundary_layer_radps) in place of eq. (18)'s sign(e); Phi = 0 is the
    // paper's law.
    for (const double phi : {0.0, 1.0}) {
        SmcDobGains g;
        g.K1 = 0.5;
        g.boundary_layer = phi;
        for (const double e : {-3.0, -0.2, 0.0, 0.5, 0.999, 3.0}) {
            SmcDob s;
            s.set_gains(g);
            s.reset(0.0);
            const SmcDobOutput o = s.update(e, 0.0);
            const double sat = phi > 0 ? std::clamp(e / phi, -1.0, 1.0) : (e > 0 ? 1.0 : e < 0 ? -1.0 : 0.0);
            EXPECT_NEAR(o.u + o.d_hat, -0.5 * sat, 1e-15) << "Phi " << phi << ", e " << e;
        }
    }
}

TEST(Mixer, EscRangeNeverExceededOverRandomInputs) {
    Mixer m;
    m.set_model(mixer_model());
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1e6, 1e6);
    std::uniform_real_distribution<double> thr(-0.5, 1.5);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 100000; ++k) {
        double tau[3] = {u(rng), u(rng), u(rng)};
        if (k % 7 == 0) tau[k % 3] = nan;
        if (k % 11 == 0) tau[(k + 1) % 3] = -inf;
        const double throttle = k % 13 == 0 ? nan : thr(rng);
        const MixResult r = m.mix(tau, throttle);
        for (double c : r.motor) {
            ASSERT_TRUE(c >= 0.0 && c <= 1.0) << c;
        }
    }
}

TEST(Tune, PaperWorkedCheck) {
    const PidTuning t = tune_from_ipd(IpdModel{0.9675, 0.108}, 4.0);
    EXPECT_NEAR(t.Kc, 3.61, 0.005);        // Table 2: 3.61
    EXPECT_NEAR(t.tauI_s, 0.9912, 0.0005); // paper prints 0.2
    EXPECT_NEAR(t.tauD_s, 0.01850, 0.00005);  // paper prints 0.0019
}

TEST(Tune, PaperFrequencyResponsesHaveTheirLabelsSwapped) {
    // The paper prints T = -0.1029 - 0.3324i and G = 0.0198 - 0.3631i. Read
    // the other way round, eq. (19) holds: G = -0.1029 - 0.3324i gives
    // T = G / (1 + G) = 0.0199 - 0.3632i, the printed "G" to within its
    // 4-digit rounding, and eq. (20) takes that T back to G.
    constexpr double kPrintTol = 2e-4;  // the paper prints 4 decimals
    const Complex printed_T_is_G{-0.1029, -0.3324};
    const double den = (1 + printed_T_is_G.re) * (1 + printed_T_is_G.re) + printed_T_is_G.im * printed_T_is_G.im;
    const double t_re = (printed_T_is_G.re * (1 + printed_T_is_G.re) + printed_T_is_G.im * printed_T_is_G.im) / den;
    const double t_im = printed_T_is_G.im / den;
    EXPECT_NEAR(t_re, 0.0198, kPrintTol);
    EXPECT_NEAR(t_im, -0.3631, kPrintTol);
    const Complex G = open_loop_from_closed(Complex{0.0198, -0.3631}, 1.0);
    EXPECT_NEAR(G.re, -0.1029, 3 * kPrintTol);  // rounding of T grows through 1/(1 - T)
    EXPECT_NEAR(G.im, -0.3324, 3 * kPrintTol);
    // Through eqs. (21)-(22) that G gives the paper's model at one period,
    // 2.26 s: Kp = 0.9675 needs w = 2.7805 rad/s, d = 0.108 s needs
    // w = 2.7797 rad/s.
    const IpdModel m = ipd_from_response(printed_T_is_G, 2.0 * 3.14159265358979 / 2.26);
    EXPECT_NEAR(m.Kp, 0.9675, 0.9675 * 0.01);    // 1 %
    EXPECT_NEAR(m.delay_s, 0.108, 0.108 * 0.01);  // 1 %
}

// Phase margin against closed forms and independent figures.
TEST(PhaseMargin, ProportionalOnAnIntegratorCrossesAtKcKpWithNinetyDegreesLessTheDelay) {
    // tauI very long and tauD 0: C = Kc, L = Kc Kp e^(-jwd) / (jw), so
    // |L| = 1 at w = Kc Kp and the phase is -90 deg - w d.
    const IpdModel m{0.9675, 0.108};
    const LoopMargin r = phase_margin(m, PidTuning{2.0, 1e9, 0.0});
    constexpr double kTolDeg = 1e-6, kTolRadps = 1e-9;
    ASSERT_TRUE(r.found);
    EXPECT_NEAR(r.crossover_radps, 2.0 * 0.9675, kTolRadps);
    EXPECT_NEAR(r.phase_margin_deg, 90.0 - 2.0 * 0.9675 * 0.108 * 180.0 / 3.14159265358979323846, kTolDeg);
}

TEST(PhaseMargin, TableTwoAgainstEquationTwentyThreeOnThePapersModel) {
    // Independent reference: |L(jw)| = 1 solved by bisection in Python's
    // complex arithmetic on the same loop (Kc (1 + 1/(jw tauI) + jw tauD)
    // Kp e^(-jwd) / (jw)), not by this code: 14.3514 deg at 4.9441 rad/s for
    // Table 2's tauI 0.2 s, tauD 0.0019 s; 55.6856 deg at 3.5716 rad/s for
    // eq. (23)'s gains rounded to Kc 3.608, tauI 0.991 s, tauD 0.0185 s.
    constexpr double kTolDeg = 1e-3, kTolRadps = 1e-3;
    const IpdModel m{0.9675, 0.108};
    const LoopMargin t2 = phase_margin(m, PidTuning{3.61, 0.2, 0.0019});
    ASSERT_TRUE(t2.found);
    EXPECT_NEAR(t2.phase_margin_deg, 14.3514, kTolDeg);
    EXPECT_NEAR(t2.crossover_radps, 4.9441, kTolRadps);
    const LoopMargin e23 = phase_margin(m, PidTuning{3.608, 0.991, 0.0185});
    ASSERT_TRUE(e23.found);
    EXPECT_NEAR(e23.phase_margin_deg, 55.6856, kTolDeg);
    EXPECT_NEAR(e23.crossover_radps, 3.5716, kTolRadps);
}

TEST(PhaseMargin, NoCrossingAndInvalidGainsAreReportedAsNotFound) {
    const IpdModel m{1.0, 0.1};
    // |L| -> Kc Kp tauD = 2 at high frequency: it never falls through 1.
    EXPECT_FALSE(phase_margin(m, PidTuning{20.0, 1.0, 0.1}).found);
    EXPECT_FALSE(phase_margin(m, PidTuning{0.0, 1.0, 0.0}).found);
    EXPECT_FALSE(phase_margin(m, PidTuning{1.0, 0.0, 0.0}).found);
}

TEST(Autotuner, RecoversIntegratorPlusDelayWithin5Percent) {
    // Simulated plant G(s) = Kp e^{-ds}/s, run at 1 ms with the controller's
    // 8 ms zero-order hold on its input.
    for (const auto& truth : {IpdModel{0.9675, 0.108}, IpdModel{1.4, 0.06}, IpdModel{0.6, 0.2}}) {
        RelayAutotuner tuner;
        RelayConfig cfg;
        tuner.configure(cfg);
        const double h = 0.001;
        const int sub = 8;
        const int delay_steps = static_cast<int>(std::lround(truth.delay_s / h));
        std::vector<double> pipe(static_cast<std::size_t>(delay_steps) + 1, 0.0);
        std::size_t head = 0;
        double y = 0.0;
        double u = 0.0;
        for (int k = 0; k < 20000 && tuner.state() == AutotuneState::kRunning; ++k) {
            u = tuner.update(y);
            for (int s = 0; s < sub; ++s) {
                pipe[head] = u;
                head = (head + 1) % pipe.size();
                y += truth.Kp * pipe[head] * h;  // the input from delay_s ago
            }
        }
        ASSERT_EQ(tuner.state(), AutotuneState::kDone);
        const auto& r = tuner.result();
        // The estimator removes the 8 ms ZOH's half-sample delay (4 ms).
        EXPECT_NEAR(r.model.Kp / truth.Kp, 1.0, 0.05) << "Kp " << r.model.Kp;
        EXPECT_NEAR(r.model.delay_s / truth.delay_s, 1.0, 0.05) << "d " << r.model.delay_s;
        EXPECT_GT(r.gains.Kc, 0.0);
    }
}

TEST(Failsafe, NonFiniteStaleAndOutOfRangeHoldThenIdle) {
    SmcDobPidController ctrl;
    ctrl.configure(SmcDobPidConfig{});
    Failsafe<SmcDobPidController> fs;
    FailsafeConfig fc;
    fc.hold_periods = 3;
    fs.configure(fc);
    Measurement good;
    Setpoint sp;
    sp.throttle = 0.55;
    std::uint8_t flags = 0;
    const Command ok = fs.update(ctrl, good, sp, true, flags);
    EXPECT_EQ(flags & ~kFlagOutputSaturated, 0);
    Measurement bad = good;
    bad.p_radps = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 3; ++k) {
        const Command c = fs.update(ctrl, bad, sp, true, flags);
        EXPECT_TRUE(flags & kFlagInputNonFinite);
        EXPECT_TRUE(flags & kFlagFailsafeHold);
        for (int i = 0; i < 6; ++i) EXPECT_EQ(c.motor[i], ok.motor[i]);
    }
    Command c = fs.update(ctrl, bad, sp, true, flags);
    EXPECT_TRUE(flags & kFlagFailsafeIdle);
    for (double m : c.motor) EXPECT_EQ(m, 0.0);
    // Stale and out-of-range inputs are failsafe causes too.
    fs.update(ctrl, good, sp, false, flags);
    EXPECT_TRUE(flags & kFlagInputStale);
    Measurement wild = good;
    wild.roll_rad = 3.0;
    fs.update(ctrl, wild, sp, true, flags);
    EXPECT_TRUE(flags & kFlagInputOutOfRange);
    // Recovery: valid inputs bring it back, finite commands.
    c = fs.update(ctrl, good, sp, true, flags);
    EXPECT_EQ(flags & ~kFlagOutputSaturated, 0);
    for (double m : c.motor) EXPECT_TRUE(std::isfinite(m));
}
