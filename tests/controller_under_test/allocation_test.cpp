// Control allocation from the airframe's geometry (mixer.hpp): B P = I on
// the unconstrained set for every kind of frame, the pseudo-inverse against
// closed forms worked out by hand, the paper's eqs. (4)-(6) against the
// pseudo-inverse of the same six rotors, and the constraint handling (yaw
// given up first, roll and pitch scaled together) on each frame. The
// frames are written out here, independently of common/airframe.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hilbench/controller/mixer.hpp"

namespace c = hilbench::controller;

namespace {

constexpr double kIdentityTol = 1e-12;  // B P against I: a 4 x 4 solve in double
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kD_m = 0.0166;  // yaw moment arm k_m / k_f

struct Named {
    const char* name;
    c::MixerModel model;
};

c::MixerModel ring(int n, double first_deg, double l) {
    // n rotors from first_deg every 360/n deg clockwise seen from above,
    // odd rotors (1, 3, ...) counter-clockwise.
    c::MixerModel m;
    m.allocation = c::Allocation::kPseudoInverse;
    m.rotor_count = n;
    for (int i = 0; i < n; ++i) {
        const double az = (first_deg + 360.0 * i / n) * kDeg;
        m.rotor[i] = {l * std::cos(az), l * std::sin(az), i % 2 == 0 ? kD_m : -kD_m};
    }
    return m;
}

c::MixerModel quad_x(double l) {
    // PX4's order: 1 front right, 2 rear left (ccw), 3 front left, 4 rear right (cw).
    const double a = l / std::sqrt(2.0);
    c::MixerModel m;
    m.allocation = c::Allocation::kPseudoInverse;
    m.rotor_count = 4;
    m.rotor[0] = {a, a, kD_m};
    m.rotor[1] = {-a, -a, kD_m};
    m.rotor[2] = {a, -a, -kD_m};
    m.rotor[3] = {-a, a, -kD_m};
    return m;
}

c::MixerModel y6(double l) {
    // Arms at 60, 180, 300 deg; upper rotors 1-3 ccw, lower 4-6 cw.
    c::MixerModel m;
    m.allocation = c::Allocation::kPseudoInverse;
    m.rotor_count = 6;
    const double az[3] = {60 * kDeg, 180 * kDeg, 300 * kDeg};
    for (int i = 0; i < 3; ++i) {
        m.rotor[i] = {l * std::cos(az[i]), l * std::sin(az[i]), kD_m};
        m.rotor[i + 3] = {l * std::cos(az[i]), l * std::sin(az[i]), -kD_m};
    }
    return m;
}

std::vector<Named> frames() {
    return {{"quad_x", quad_x(0.25)}, {"hex_x", ring(6, 210, 0.275)}, {"octo_x", ring(8, 202.5, 0.35)}, {"y6", y6(0.3)}};
}

}  // namespace

TEST(Allocation, EffectivenessTimesAllocationIsTheIdentity) {
    for (const auto& f : frames()) {
        c::Mixer mix;
        ASSERT_TRUE(mix.set_model(f.model)) << f.name;
        // Rows: thrust, roll, pitch, yaw; columns: the torque axes. Row 0
        // must be zero (the allocation leaves the total thrust alone).
        for (int r = 0; r < 4; ++r) {
            for (int a = 0; a < 3; ++a) {
                double s = 0;
                for (int i = 0; i < mix.motor_count(); ++i) s += mix.effectiveness(r, i) * mix.allocation(i, a);
                EXPECT_NEAR(s, r == a + 1 ? 1.0 : 0.0, kIdentityTol) << f.name << " row " << r << " axis " << a;
            }
        }
    }
}

TEST(Allocation, QuadXAndHexXMatchTheirClosedForms) {
    // Quad X: B's rows (1, -y_i, x_i, s_i d) are orthogonal, with squared
    // norms 4, 4 a^2, 4 a^2, 4 d^2 (a = l/sqrt 2), so B^+ = B^T diag(1/4,
    // 1/(4a^2), 1/(4a^2), 1/(4d^2)): rotor i takes -y_i/(4a^2) of roll,
    // x_i/(4a^2) of pitch, s_i/(4d) of yaw. Front right: (-1/(4a), 1/(4a),
    // 1/(4d)).
    {
        const double l = 0.25, a = l / std::sqrt(2.0);
        c::Mixer mix;
        ASSERT_TRUE(mix.set_model(quad_x(l)));
        const double want[4][3] = {{-1 / (4 * a), 1 / (4 * a), 1 / (4 * kD_m)},
                                   {1 / (4 * a), -1 / (4 * a), 1 / (4 * kD_m)},
                                   {1 / (4 * a), 1 / (4 * a), -1 / (4 * kD_m)},
                                   {-1 / (4 * a), -1 / (4 * a), -1 / (4 * kD_m)}};
        for (int i = 0; i < 4; ++i) {
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(mix.allocation(i, k), want[i][k], kIdentityTol * 100) << i << k;
        }
    }
    // Hex X (rotors at 210 + 60 k deg, alternating spin): sum cos^2 = sum
    // sin^2 = 3, the cross sums and the spin-weighted sines vanish (an
    // alternating sum over six 60-deg steps), so the rows are orthogonal with
    // squared norms 6, 3 l^2, 3 l^2, 6 d^2: rotor i takes -sin(az_i)/(3 l)
    // of roll, cos(az_i)/(3 l) of pitch, s_i/(6 d) of yaw.
    {
        const double l = 0.275;
        c::Mixer mix;
        ASSERT_TRUE(mix.set_model(ring(6, 210, l)));
        for (int i = 0; i < 6; ++i) {
            const double az = (210 + 60.0 * i) * kDeg;
            EXPECT_NEAR(mix.allocation(i, 0), -std::sin(az) / (3 * l), 1e-11) << i;
            EXPECT_NEAR(mix.allocation(i, 1), std::cos(az) / (3 * l), 1e-11) << i;
            EXPECT_NEAR(mix.allocation(i, 2), (i % 2 == 0 ? 1 : -1) / (6 * kD_m), 1e-10) << i;
        }
    }
}

TEST(Allocation, ThePapersEquationsAreThePseudoInverseOfItsSixRotors) {
    // hex_plus, the paper's layout, as rotors: the pseudo-inverse gives
    // u_bar_{i+3} = -u_bar_i (the pairs' columns are opposite) and
    // u_bar_1..3 as eq. (6) does.
    c::MixerModel paper;  // kPaperHexacopter, l 0.275, d 0.0166
    c::Mixer p;
    ASSERT_TRUE(p.set_model(paper));
    c::Mixer g;
    ASSERT_TRUE(g.set_model(ring(6, 180, paper.arm_length_m)));
    const double taus[][3] = {{0.3, 0, 0}, {0, -0.4, 0}, {0, 0, 0.05}, {0.2, 0.25, -0.03}};
    for (const auto& tau : taus) {
        double u3[3], u6[6];
        p.u_bar_from_torque(tau, u3);
        g.u_bar_from_torque(tau, u6);
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(u6[i], u3[i], kIdentityTol);
            EXPECT_NEAR(u6[i + 3], -u3[i], kIdentityTol);
        }
        const c::MixResult a = p.mix(tau, 0.5), b = g.mix(tau, 0.5);
        for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.motor[i], b.motor[i], kIdentityTol) << i;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.tau_Nm[k], b.tau_Nm[k], kIdentityTol) << k;
    }
    // Constraint 2's limits are the same numbers (the rows' L1 norms).
    double la[3], lb[3];
    p.torque_limits(2.0, la);
    g.torque_limits(2.0, lb);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(la[k], lb[k], 1e-12) << k;
}

TEST(Allocation, EachFrameGivesUpYawFirstAndKeepsRollPitchDirection) {
    for (const auto& f : frames()) {
        c::MixerModel m = f.model;
        m.thrust_per_esc_N = 10.0;
        m.u_max_N = 1.0;
        c::Mixer mix;
        ASSERT_TRUE(mix.set_model(m)) << f.name;
        double lim[3];
        mix.torque_limits(1.0, lim);
        // 1. A roll and pitch request inside the box with an impossible yaw:
        //    roll and pitch are met exactly, yaw is cut and flagged.
        const double small[3] = {0.1 * lim[0], -0.1 * lim[1], 10.0};
        const c::MixResult a = mix.mix(small, 0.5);
        EXPECT_NEAR(a.tau_Nm[0], small[0], 1e-9) << f.name;
        EXPECT_NEAR(a.tau_Nm[1], small[1], 1e-9) << f.name;
        EXPECT_LT(a.tau_Nm[2], lim[2]) << f.name;
        EXPECT_GT(a.tau_Nm[2], 0.0) << f.name << ": the yaw left over is used";
        EXPECT_EQ(a.saturation[0], 0) << f.name;
        EXPECT_EQ(a.saturation[1], 0) << f.name;
        EXPECT_EQ(a.saturation[2], 1) << f.name;
        // 2. Roll and pitch beyond the box: yaw is given up entirely and
        //    roll and pitch are scaled together, their ratio kept.
        const double big[3] = {0.9 * lim[0], 0.6 * lim[1], 0.5 * lim[2]};
        const c::MixResult b = mix.mix(big, 0.5);
        EXPECT_NEAR(b.tau_Nm[2], 0.0, 1e-12) << f.name;
        EXPECT_NEAR(b.tau_Nm[0] / b.tau_Nm[1], big[0] / big[1], 1e-9) << f.name;
        EXPECT_LT(b.tau_Nm[0], big[0]) << f.name;
        EXPECT_EQ(b.saturation[0], 1) << f.name;
        // Every rotor within its box and the ESC range, in both cases.
        for (const c::MixResult* r : {&a, &b}) {
            ASSERT_EQ(r->motor_count, m.rotor_count);
            for (int i = 0; i < r->motor_count; ++i) {
                EXPECT_LE(std::abs(r->u_bar_N[i]), 1.0 + 1e-12) << f.name << " rotor " << i + 1;
                EXPECT_GE(r->motor[i], 0.0);
                EXPECT_LE(r->motor[i], 1.0);
            }
        }
    }
}

TEST(Allocation, IrisRollTorqueHasTheSignsOfAQuadX) {
    // The iris (plant_model/vehicles/iris.yaml): a positive roll torque
    // (right side down) needs more thrust on the left pair (y < 0: rotor 2
    // rear left, 3 front left) and less on the right (1 front right, 4 rear
    // right); the front pair sits 0.22 m off the centre line and the rear
    // 0.20 m, so their shares differ, but B P = I holds.
    c::MixerModel m;
    m.allocation = c::Allocation::kPseudoInverse;
    m.rotor_count = 4;
    m.rotor[0] = {0.13, 0.22, 0.06};
    m.rotor[1] = {-0.13, -0.20, 0.06};
    m.rotor[2] = {0.13, -0.22, -0.06};
    m.rotor[3] = {-0.13, 0.20, -0.06};
    c::Mixer mix;
    ASSERT_TRUE(mix.set_model(m));
    const double roll[3] = {0.2, 0, 0};
    double u[4];
    mix.u_bar_from_torque(roll, u);
    EXPECT_LT(u[0], 0.0);
    EXPECT_GT(u[1], 0.0);
    EXPECT_GT(u[2], 0.0);
    EXPECT_LT(u[3], 0.0);
    double tau[3];
    mix.torque_from_u_bar(u, tau);
    EXPECT_NEAR(tau[0], 0.2, kIdentityTol);
    EXPECT_NEAR(tau[1], 0.0, kIdentityTol);
    EXPECT_NEAR(tau[2], 0.0, kIdentityTol);
    EXPECT_NEAR(u[0] + u[1] + u[2] + u[3], 0.0, kIdentityTol) << "the total thrust is left alone";
}

TEST(Allocation, AnAirframeThatCannotFlyIsRefusedSafely) {
    // Every rotor counter-clockwise: yaw is a multiple of thrust (rank 3).
    c::MixerModel m = quad_x(0.25);
    for (int i = 0; i < 4; ++i) m.rotor[i].yaw_per_thrust_m = kD_m;
    c::Mixer mix;
    EXPECT_FALSE(mix.set_model(m));
    const double tau[3] = {0.1, 0.1, 0.1};
    const c::MixResult r = mix.mix(tau, 0.5);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(r.motor[i], m.esc_min) << "idle, not NaN";
    c::MixerModel three = quad_x(0.25);
    three.rotor_count = 3;
    EXPECT_FALSE(mix.set_model(three));
}
