// The plant on other airframes, against the PX4 Gazebo iris's own numbers
// (plant_model/vehicles/iris.yaml cites them) and invariants worked out by
// hand: the trimmed hover, the signs of a roll and a yaw torque, and
// hexacopter-only code paths that an airframe of 4 or 8 rotors must not take.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hilbench/plant_model/plant.hpp"
#include "hilbench/plant_model/vehicle.hpp"

using namespace hilbench::plant;

namespace {

VehicleParameters shipped_vehicle(const std::string& name) {
    return load_vehicle(std::string(HILBENCH_VEHICLES_DIR) + "/" + name + ".yaml");
}

}  // namespace

TEST(AirframePlant, IrisHoversAtItsSourcesSpeed) {
    // Hover: m g / 4 = 1.545 * 9.80665 / 4 = 3.7878 N per rotor, so
    // w = sqrt(3.7878 / 5.84e-6) = 805.36 rad/s, 73 % of 1100 rad/s; the
    // rotors balance at equal thrust (sum of y T and of x T are 0 for
    // (0.13, 0.22), (-0.13, -0.20), (0.13, -0.22), (-0.13, 0.20), and two
    // cw against two ccw), so all four turn at that speed.
    constexpr double kHoverTol_radps = 0.5;
    constexpr double kThrustTol_N = 1e-9;
    constexpr double kBalanceTol_Nm = 1e-12;
    const VehicleParameters p = shipped_vehicle("iris");
    ASSERT_EQ(p.rotor_count(), 4);
    const RotorVec w = p.hover_speeds_radps();
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w(i), 805.4, kHoverTol_radps) << "rotor " << i + 1;
    EXPECT_NEAR(p.hover_speed_radps(), 805.4, kHoverTol_radps);
    MultirotorModel m(p);
    const State s = hover_state(p);
    const Outputs o = m.outputs(s, Vec3::Zero());
    double sum = 0;
    for (int i = 0; i < 4; ++i) sum += o.thrust_N(i);
    EXPECT_NEAR(sum, 1.545 * 9.80665, kThrustTol_N);  // 15.15 N
    EXPECT_NEAR(o.rotor_torque_B_Nm.norm(), 0.0, kBalanceTol_Nm);
}

TEST(AirframePlant, IrisRollsAndYawsTheWayItsGeometrySays) {
    // From hover, more thrust on the left pair (rotors 2 rear left and 3
    // front left, y < 0) than on the right pair: r x (0, 0, -T) gives
    // tau_x = -sum y_i T_i > 0, a positive roll (right side down). The
    // counter-clockwise rotors 1 and 2 faster than the clockwise 3 and 4:
    // their drag pushes the body +z_B, a positive yaw rate (clockwise seen
    // from above, NED).
    const VehicleParameters p = shipped_vehicle("iris");
    const double hover = p.hover_speed_radps() / p.rotor_speed_per_cmd_radps;
    constexpr double kStep = 0.02;  // ESC units
    for (const bool yaw : {false, true}) {
        Plant plant(p);
        plant.reset(hover_state(p));
        Inputs in;
        const double delta[4] = {yaw ? kStep : -kStep, kStep, yaw ? -kStep : kStep, -kStep};
        for (int i = 0; i < 4; ++i) in.esc_cmd(i) = hover + delta[i];
        StepResult r;
        for (int k = 0; k < 25; ++k) r = plant.step(0.008, in);  // 0.2 s
        ASSERT_EQ(r.status, StepStatus::kOk);
        if (yaw) {
            EXPECT_GT(r.state.omega_B_radps(2), 0.0) << "yaw rate";
            EXPECT_GT(r.state.euler_rad(2), 0.0) << "yaw angle";
            // The same thrust step dT on every rotor with the signs (+, +,
            // -, -) rolls the iris too: tau_x = -sum y_i dT_i = -(0.22 -
            // 0.20 + 0.22 - 0.20) dT = -0.04 dT, since its front pair sits
            // further out than its rear pair; pitch is sum x_i dT_i = 0.
            // (A pure yaw torque takes the allocation, tests/controller_
            // under_test/allocation_test.cpp.)
            EXPECT_LT(r.state.omega_B_radps(0), 0.0) << "the asymmetric arms' roll";
            // The torque itself, from the rotor speeds alone: pitch exactly
            // balanced, roll -0.04 m times the thrust step (the rates above
            // also carry the gyroscopic coupling).
            const MultirotorModel m(p);
            RotorVec w = p.hover_speeds_radps();
            const double w0 = w(0), w1 = w0 + 10.0;  // rad/s
            for (int i = 0; i < 4; ++i) w(i) = delta[i] > 0 ? w1 : w0 - (w1 - w0);
            const Vec3 tau = m.rotor_torque_B_Nm(w);
            const double dT_up = p.thrust_coeff_N_per_radps2 * (w1 * w1 - w0 * w0);
            const double dT_down = p.thrust_coeff_N_per_radps2 * ((2 * w0 - w1) * (2 * w0 - w1) - w0 * w0);
            EXPECT_NEAR(tau(0), -(0.22 * dT_up - 0.20 * dT_up - 0.22 * dT_down + 0.20 * dT_down), 1e-12);
            EXPECT_NEAR(tau(1), 0.13 * dT_up - 0.13 * dT_up + 0.13 * dT_down - 0.13 * dT_down, 1e-12);
            EXPECT_GT(tau(2), 0.0);
        } else {
            EXPECT_GT(r.state.omega_B_radps(0), 0.0) << "roll rate";
            EXPECT_GT(r.state.euler_rad(0), 0.0) << "roll angle";
        }
    }
}

TEST(AirframePlant, EveryRotorOfAnOctocopterIsIntegrated) {
    // Eight rotors, each commanded differently, on both integration paths:
    // the closed-form motor lag and the (6 + 8)-state restart path agree on
    // every rotor's speed (the lag's exact solution, to the integrator's
    // tolerance), and rotor 8's command reaches rotor 8 alone.
    constexpr double kSpeedTol_radps = 1e-3;
    const VehicleParameters p = shipped_vehicle("octo_x");
    ASSERT_EQ(p.rotor_count(), 8);
    SolverOptions restart;
    restart.integration = Integration::kRestart;
    Plant a(p), b(p, restart);
    a.reset(hover_state(p));
    b.reset(hover_state(p));
    Inputs in;
    for (int i = 0; i < 8; ++i) in.esc_cmd(i) = 0.5 + 0.01 * i;
    StepResult ra, rb;
    for (int k = 0; k < 10; ++k) {
        ra = a.step(0.008, in);
        rb = b.step(0.008, in);
    }
    for (int i = 0; i < 8; ++i) {
        EXPECT_NEAR(ra.state.rotor_speed_radps(i), rb.state.rotor_speed_radps(i), kSpeedTol_radps) << "rotor " << i + 1;
        // The lag toward 800 * cmd after 80 ms of a 40 ms time constant.
        const double w0 = p.hover_speed_radps(), target = 800.0 * in.esc_cmd(i);
        EXPECT_NEAR(ra.state.rotor_speed_radps(i), target + (w0 - target) * std::exp(-0.08 / 0.04), kSpeedTol_radps)
            << "rotor " << i + 1;
    }
}

TEST(AirframePlant, AnX8TrimsItsWeakerLowerRotors) {
    // The X8's lower rotors have 0.8 of the upper ones' k_f and k_m: equal
    // thrusts (m g / 8 each) balance it, so each lower rotor turns
    // sqrt(1 / 0.8) = 1.118 times faster, and the drag torques still cancel
    // (k_m w^2 = (k_m/k_f) T is the same for both).
    constexpr double kBalanceTol_Nm = 1e-12;
    const VehicleParameters p = shipped_vehicle("x8");
    ASSERT_EQ(p.rotor_count(), 8);
    const RotorVec w = p.hover_speeds_radps();
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w(i + 4) / w(i), std::sqrt(1.0 / 0.8), 1e-9) << "arm " << i + 1;
    EXPECT_TRUE(std::isnan(p.hover_speed_radps())) << "no common hover speed";
    MultirotorModel m(p);
    EXPECT_NEAR(m.outputs(hover_state(p), Vec3::Zero()).rotor_torque_B_Nm.norm(), 0.0, kBalanceTol_Nm);
}
