// CVODE integration: convergence, methods, statistics and the singularity stop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "hilbench/plant_model/plant.hpp"

using namespace hilbench::plant;

namespace {

// The default vehicle: the paper's hexacopter.
constexpr int kHexRotors = 6;


// A trajectory that exercises every part of the model: unequal rotor
// commands that change every period, a disturbance torque, a payload.
std::vector<State> run(const SolverOptions& o, int periods, double dt = 0.008) {
    VehicleParameters p;
    Plant plant(p, o);
    Payload pl;
    pl.mass_kg = 0.2;
    pl.offset_B_m = Vec3(0.02, -0.01, 0.03);
    plant.model().set_payload(pl);
    const State s = hover_state(p);
    plant.reset(s);
    std::vector<State> out;
    for (int k = 0; k < periods; ++k) {
        const double t = k * dt;
        Inputs in;
        for (int i = 0; i < kHexRotors; ++i) {
            in.esc_cmd(i) = 0.55 + 0.05 * std::sin(2.0 * t + i);
        }
        in.disturbance_torque_B_Nm = Vec3(0.02 * std::cos(3 * t), -0.01, 0.005);
        const auto r = plant.step(dt, in);
        EXPECT_EQ(r.status, StepStatus::kOk);
        out.push_back(r.state);
    }
    return out;
}

double max_error(const std::vector<State>& a, const std::vector<State>& b) {
    double e = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        e = std::max(e, max_attitude_error(a[k], b[k]));
    }
    return e;
}

}  // namespace

// The reference for both paths is the restart path at rtol 1e-12: twelve
// states, every period started afresh, so it shares neither the continuous
// path's closed-form motors nor its run across period boundaries.
const std::vector<State>& restart_reference(int periods) {
    static std::vector<State> ref;
    if (static_cast<int>(ref.size()) != periods) {
        SolverOptions o;
        o.integration = Integration::kRestart;
        o.rtol = 1e-12;
        o.atol = 1e-14;
        ref = run(o, periods);
    }
    return ref;
}

struct Convergence {
    Integration integration;
    bool split_angles;  // kContinuous: the Euler angles' held part in closed form too
    const char* name;
    // Decades of accuracy that rtol 1e-4 -> 1e-10 must buy at least, and the
    // error (rad, rad/s) at rtol 1e-10. The continuous path converges more
    // slowly at tight tolerances: the inputs step every period, which puts a
    // jump into the third derivative of the Euler angles that its multistep
    // history runs across (measured: 1e-4 -> 1e-10 gives 3.6 decades).
    double min_decades;
    double max_error_tightest;
};

class PlantConvergence : public ::testing::TestWithParam<Convergence> {};

TEST_P(PlantConvergence, ErrorFallsAsToleranceTightens) {
    constexpr int kPeriods = 250;  // 2 s
    const auto& reference = restart_reference(kPeriods);
    double previous = 1e9;
    double first = 0.0;
    for (const double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
        SolverOptions o;
        o.integration = GetParam().integration;
        o.split_angles = GetParam().split_angles;
        o.rtol = rtol;
        o.atol = rtol * 1e-3;
        const double e = max_error(run(o, kPeriods), reference);
        EXPECT_LT(e, previous) << "rtol " << rtol;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3e", e);
        RecordProperty(std::string(GetParam().name) + "_max_error_rtol_1e-" +
                           std::to_string(static_cast<int>(std::lround(-std::log10(rtol)))),
                       buf);
        std::printf("%s rtol %.0e: max error %.3e\n", GetParam().name, rtol, e);
        first = first == 0.0 ? e : first;
        previous = e;
    }
    EXPECT_LT(previous, first * std::pow(10.0, -GetParam().min_decades));
    EXPECT_LT(previous, GetParam().max_error_tightest);
}

INSTANTIATE_TEST_SUITE_P(Paths, PlantConvergence,
                         ::testing::Values(Convergence{Integration::kRestart, false, "restart", 5.0, 1e-7},
                                           Convergence{Integration::kContinuous, true, "continuous", 3.0, 1e-6},
                                           Convergence{Integration::kContinuous, false, "continuous_rate", 3.0, 1e-6}),
                         [](const ::testing::TestParamInfo<Convergence>& tp) { return std::string(tp.param.name); });

// The continuous path at the default tolerances is no less
// accurate than the restart path at the same tolerances, against the same
// independent reference, and it does not restart.
TEST(PlantIntegration, ContinuousAtDefaultsIsAsAccurateAsRestart) {
    constexpr int kPeriods = 250;
    const auto& reference = restart_reference(kPeriods);
    SolverOptions restart;
    restart.integration = Integration::kRestart;
    const double e_restart = max_error(run(restart, kPeriods), reference);
    const double e_continuous = max_error(run(SolverOptions{}, kPeriods), reference);
    std::printf("defaults: restart %.3e, continuous %.3e\n", e_restart, e_continuous);
    EXPECT_LE(e_continuous, e_restart);

    VehicleParameters p;
    Plant plant(p);
    const State s = hover_state(p);
    plant.reset(s);
    Inputs in;
    for (int k = 0; k < 50; ++k) {
        in.esc_cmd = RotorVec::Constant(k % 2 == 0 ? 0.3 : 0.8);  // a step every period
        in.disturbance_torque_B_Nm = Vec3(0.01 * (k % 3), 0.0, 0.0);
        plant.step(0.008, in);
    }
    EXPECT_EQ(plant.total_stats().restarts, 1);  // the first step only
}

// The closed forms of one segment (plant.hpp, MotorSegment): the folded
// held_at gives the same rate as omega_held_at's rotor-by-rotor sum, and its
// angle is that rate's integral, here against composite Simpson quadrature
// of omega_held_at (an independent route: no closed-form integral).
TEST(PlantIntegration, HeldAngleIsTheIntegralOfTheHeldRate) {
    Plant::MotorSegment m;
    m.t0_s = 0.25;
    m.omega_held0_B_radps = Vec3(0.3, -1.2, 2.5);
    m.theta_held0_B_rad = Vec3(0.01, 0.2, -0.3);
    m.disturbance_accel_B_radps2 = Vec3(0.5, -0.25, 1.0);
    m.rotor_count = kHexRotors;
    for (int i = 0; i < kHexRotors; ++i) {
        m.w0_radps(i) = 400.0 + 60.0 * i;
        m.target_radps(i) = i % 2 == 0 ? 900.0 - 30.0 * i : 250.0 + 10.0 * i;
        // Spin-up and spin-down rates, as the lag gives them, and one rotor
        // with a third rate (a group of its own).
        m.rate_per_s(i) = i == 5 ? 7.5 : (m.target_radps(i) > m.w0_radps(i) ? 25.0 : 12.5);
        m.accel_per_w2[static_cast<std::size_t>(i)] = Vec3(1e-5 * (i - 2.5), -2e-5 * std::cos(i), 3e-6 * (i % 3 - 1));
    }
    m.fold();
    EXPECT_EQ(m.group_count, 3);
    // Relative agreement of two sums of the same terms in another order.
    constexpr double kRateTol_radps = 1e-12;
    // Simpson with 2000 intervals over at most 8 ms: its error is far below
    // this (the integrand is a few exponentials with rates under 50/s).
    constexpr double kAngleTol_rad = 1e-12;
    for (const double dt : {0.0, 1e-7, 1e-4, 0.002, 0.008}) {
        const double t = m.t0_s + dt;
        Vec3 omega;
        Vec3 theta;
        m.held_at(t, omega, theta);
        const Vec3 rate_sum = m.omega_held_at(t);
        EXPECT_LT((omega - rate_sum).cwiseAbs().maxCoeff(), kRateTol_radps * rate_sum.cwiseAbs().maxCoeff()) << dt;
        constexpr int kIntervals = 2000;
        const double h = dt / kIntervals;
        Vec3 integral = m.omega_held_at(m.t0_s) + m.omega_held_at(t);
        for (int k = 1; k < kIntervals; ++k) {
            integral += (k % 2 == 1 ? 4.0 : 2.0) * m.omega_held_at(m.t0_s + k * h);
        }
        integral *= h / 3.0;
        EXPECT_LT((theta - m.theta_held0_B_rad - integral).cwiseAbs().maxCoeff(), kAngleTol_rad) << dt;
        // Asked again at the same time (the cached answer): the same.
        Vec3 omega2;
        Vec3 theta2;
        m.held_at(t, omega2, theta2);
        EXPECT_EQ(omega2, omega);
        EXPECT_EQ(theta2, theta);
    }
}

TEST(PlantIntegration, ContinuousRestartsOnResetAndOnAModelChange) {
    VehicleParameters p;
    Plant plant(p);
    const State s = hover_state(p);
    plant.reset(s);
    Inputs in;
    in.esc_cmd = RotorVec::Constant(0.5);
    EXPECT_EQ(plant.step(0.008, in).stats.restarts, 1);
    EXPECT_EQ(plant.step(0.008, in).stats.restarts, 0);
    RotorHealth h;
    h.efficiency[2] = 0.5;  // a thrust loss: the dynamics jump
    plant.model().set_health(h);
    EXPECT_EQ(plant.step(0.008, in).stats.restarts, 1);
    EXPECT_EQ(plant.step(0.008, in).stats.restarts, 0);
    plant.reset(s);
    EXPECT_EQ(plant.step(0.008, in).stats.restarts, 1);
}

// The split omega_B = z + omega_held_B is re-based before omega_held_B
// grows past its bound: a yaw torque held for seconds spins the vehicle up
// (no drag about z), and the body rate must stay what the restart path says.
TEST(PlantIntegration, ContinuousRebasesALongHeldTorque) {
    VehicleParameters p;
    SolverOptions restart;
    restart.integration = Integration::kRestart;
    restart.rtol = 1e-10;
    restart.atol = 1e-13;
    long restarts_of[2] = {0, 0};
    for (const bool split_angles : {false, true}) {
        SolverOptions o;
        o.split_angles = split_angles;
        Plant a(p, o), b(p, restart);
        const State s = hover_state(p);
        a.reset(s);
        b.reset(s);
        Inputs in;
        in.esc_cmd = RotorVec::Constant(p.hover_speed_radps() / p.rotor_speed_per_cmd_radps);
        in.disturbance_torque_B_Nm = Vec3(0.0, 0.0, 0.05);  // 1.1 rad/s^2 about z_B
        long restarts = 0;
        for (int k = 0; k < 625; ++k) {  // 5 s: r reaches about 5.6 rad/s
            restarts += a.step(0.008, in).stats.restarts;
            b.step(0.008, in);
        }
        EXPECT_GE(restarts, 2) << split_angles;  // the first step, then at least one re-base
        restarts_of[split_angles ? 1 : 0] = restarts;
        const double r = b.state().omega_B_radps.z();
        EXPECT_GT(r, 4.0);
        // Relative tolerance 1e-6 of a 5 rad/s rate, with margin.
        EXPECT_NEAR(a.state().omega_B_radps.z(), r, 1e-4) << split_angles;
        EXPECT_LT(max_attitude_error(a.state(), b.state()), 1e-3) << split_angles;
        // The yaw angle itself (about 14 rad by now), which the angle split
        // carries in theta_held between its re-bases.
        EXPECT_NEAR(a.state().euler_rad.z(), b.state().euler_rad.z(), 1e-3) << split_angles;
        EXPECT_GT(b.state().euler_rad.z(), 10.0);
    }
    // The held yaw angle passes its 0.5 rad bound long before the held rate
    // passes 4 rad/s: the angle split re-bases more often.
    EXPECT_GT(restarts_of[1], restarts_of[0]);
}

TEST(PlantIntegration, BdfAgreesWithAdams) {
    for (const auto integration : {Integration::kRestart, Integration::kContinuous}) {
        SolverOptions adams;
        adams.integration = integration;
        adams.rtol = 1e-10;
        adams.atol = 1e-12;
        SolverOptions bdf = adams;
        bdf.method = Method::kBdf;
        // The continuous path at tight tolerances is bounded by its slower
        // convergence (PlantConvergence): 1e-6 there, 1e-7 on restart.
        EXPECT_LT(max_error(run(adams, 125), run(bdf, 125)), integration == Integration::kRestart ? 1e-7 : 1e-6);
    }
}

TEST(PlantIntegration, ExposesSolverStatistics) {
    VehicleParameters p;
    Plant plant(p);
    plant.reset(State{});
    Inputs in;
    in.esc_cmd = RotorVec::Constant(0.5);
    const auto r = plant.step(0.008, in);
    EXPECT_GT(r.stats.steps, 0);
    EXPECT_GE(r.stats.rhs_evals, r.stats.steps);
    EXPECT_GE(r.stats.error_test_failures, 0);
    plant.step(0.008, in);
    EXPECT_GE(plant.total_stats().steps, r.stats.steps + 1);
}

TEST(PlantIntegration, SingularityApproachEndsTheStepCleanly) {
    VehicleParameters p;
    SolverOptions o;
    o.max_abs_pitch_rad = 80.0 * std::numbers::pi / 180.0;
    Plant plant(p, o);
    const State s = hover_state(p);
    plant.reset(s);
    Inputs in;
    in.esc_cmd = s.rotor_speed_radps / p.rotor_speed_per_cmd_radps;
    in.disturbance_torque_B_Nm = Vec3(0.0, 0.5, 0.0);  // strong pitch-up torque
    StepResult r;
    int k = 0;
    for (; k < 1000; ++k) {
        r = plant.step(0.008, in);
        if (r.status != StepStatus::kOk) {
            break;
        }
    }
    ASSERT_EQ(r.status, StepStatus::kSingularityApproach) << "pitch never reached the bound";
    EXPECT_NEAR(std::abs(r.state.euler_rad(1)), o.max_abs_pitch_rad, 1e-6);
    EXPECT_TRUE(r.state.euler_rad.allFinite());
    EXPECT_TRUE(r.state.omega_B_radps.allFinite());
    // Further steps refuse to integrate through it, and still give no NaN.
    const auto again = plant.step(0.008, in);
    EXPECT_EQ(again.status, StepStatus::kSingularityApproach);
    EXPECT_TRUE(again.state.euler_rad.allFinite());
}

TEST(PlantIntegration, RejectsBadOptionsAndSteps) {
    VehicleParameters p;
    SolverOptions bad;
    bad.rtol = -1;
    EXPECT_THROW(Plant(p, bad), std::invalid_argument);
    Plant plant(p);
    plant.reset(State{});
    EXPECT_THROW(plant.step(0.0, Inputs{}), std::invalid_argument);
    EXPECT_THROW(plant.step(std::nan(""), Inputs{}), std::invalid_argument);
}

TEST(PlantIntegration, TooFewMaxStepsIsANamedSundialsError) {
    VehicleParameters p;
    SolverOptions o;
    o.max_steps = 1;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    Plant plant(p, o);
    plant.reset(State{});
    Inputs in;
    in.esc_cmd = RotorVec::Constant(1.0);
    try {
        plant.step(0.5, in);
        FAIL() << "expected a SundialsError";
    } catch (const SundialsError& e) {
        EXPECT_NE(std::string(e.what()).find("CVode"), std::string::npos) << e.what();
        EXPECT_EQ(e.code(), -1);  // CV_TOO_MUCH_WORK
    }
}
