// The airframe table (common/airframe.hpp): the named frames' geometry
// against positions worked out by hand, and the check's refusals, each
// with the axis or rotor it names.
#include "hilbench/common/airframe.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace af = hilbench::airframe;

namespace {

// Positions are products of the arm length with sines and cosines.
constexpr double kPositionTol_m = 1e-15;

void expect_at(const af::Rotor& r, double x, double y, double z, int spin, int index) {
    EXPECT_NEAR(r.position_B_m[0], x, kPositionTol_m) << "rotor " << index + 1;
    EXPECT_NEAR(r.position_B_m[1], y, kPositionTol_m) << "rotor " << index + 1;
    EXPECT_NEAR(r.position_B_m[2], z, kPositionTol_m) << "rotor " << index + 1;
    EXPECT_EQ(r.spin, spin) << "rotor " << index + 1;
}

}  // namespace

TEST(Airframe, RotorCountsOfTheNamedFrames) {
    EXPECT_EQ(af::rotor_count(af::Frame::kQuadX), 4);
    EXPECT_EQ(af::rotor_count(af::Frame::kQuadPlus), 4);
    EXPECT_EQ(af::rotor_count(af::Frame::kHexPlus), 6);
    EXPECT_EQ(af::rotor_count(af::Frame::kHexX), 6);
    EXPECT_EQ(af::rotor_count(af::Frame::kY6), 6);
    EXPECT_EQ(af::rotor_count(af::Frame::kOctoX), 8);
    EXPECT_EQ(af::rotor_count(af::Frame::kOctoCoaxX8), 8);
}

TEST(Airframe, QuadXIsPx4sOrder) {
    // PX4's quadrotor X: 1 front right and 2 rear left counter-clockwise,
    // 3 front left and 4 rear right clockwise, at 45 deg: (+-l/sqrt2, +-l/sqrt2).
    const double l = 0.25, c = l / std::sqrt(2.0);
    const af::Airframe a = af::named(af::Frame::kQuadX, l, 0, 1e-5, 1e-7);
    ASSERT_EQ(a.count, 4);
    expect_at(a.rotors[0], c, c, 0, 1, 0);
    expect_at(a.rotors[1], -c, -c, 0, 1, 1);
    expect_at(a.rotors[2], c, -c, 0, -1, 2);
    expect_at(a.rotors[3], -c, c, 0, -1, 3);
}

TEST(Airframe, HexPlusIsThePapersLayout) {
    // Eq. (1)'s columns in FRD: rotor 1 aft, then every 60 deg clockwise
    // seen from above; odd rotors counter-clockwise.
    const double l = 0.275, s = l * std::sqrt(3.0) / 2;
    const af::Airframe a = af::named(af::Frame::kHexPlus, l, 0, 1e-5, 1e-7);
    ASSERT_EQ(a.count, 6);
    const double want[6][2] = {{-l, 0}, {-l / 2, -s}, {l / 2, -s}, {l, 0}, {l / 2, s}, {-l / 2, s}};
    for (int i = 0; i < 6; ++i) expect_at(a.rotors[i], want[i][0], want[i][1], 0, i % 2 == 0 ? 1 : -1, i);
}

TEST(Airframe, CoaxialFramesStackTheirPairs) {
    // X8: quad X's arms; upper rotors 1-4 at z = -h/2 with quad X's spins,
    // lower 5-8 below them at z = +h/2 with the opposite spin.
    const double l = 0.3, h = 0.08, c = l / std::sqrt(2.0);
    const af::Airframe x8 = af::named(af::Frame::kOctoCoaxX8, l, h, 1e-5, 1e-7);
    ASSERT_EQ(x8.count, 8);
    expect_at(x8.rotors[0], c, c, -h / 2, 1, 0);
    expect_at(x8.rotors[4], c, c, h / 2, -1, 4);
    expect_at(x8.rotors[3], -c, c, -h / 2, -1, 3);
    expect_at(x8.rotors[7], -c, c, h / 2, 1, 7);
    // Y6: arms at 60, 180 and 300 deg; upper ccw, lower cw.
    const af::Airframe y6 = af::named(af::Frame::kY6, l, h, 1e-5, 1e-7);
    ASSERT_EQ(y6.count, 6);
    expect_at(y6.rotors[1], -l, 0, -h / 2, 1, 1);
    expect_at(y6.rotors[4], -l, 0, h / 2, -1, 4);
    int bad = 0;
    EXPECT_EQ(af::check(x8, bad), "");
    EXPECT_EQ(af::check(y6, bad), "");
}

TEST(Airframe, EveryNamedFrameCanFly) {
    for (const auto& f : af::kFrameNames) {
        const af::Airframe a = af::named(f.value, 0.25, 0.08, 1e-5, 1.7e-7);
        int bad = 0;
        EXPECT_EQ(af::check(a, bad), "") << f.name;
    }
}

TEST(Airframe, CheckNamesWhatIsWrong) {
    int bad = 0;
    af::Airframe a = af::named(af::Frame::kQuadX, 0.25, 0, 1e-5, 1e-7);
    // A rotor where another one is: the second of the pair is named.
    af::Airframe dup = a;
    dup.rotors[2] = dup.rotors[0];
    EXPECT_NE(af::check(dup, bad).find("rotor 3 sits where rotor 1 does"), std::string::npos);
    EXPECT_EQ(bad, 2);
    // Every rotor the same way round: yaw is a multiple of thrust.
    af::Airframe same = a;
    for (int i = 0; i < 4; ++i) same.rotors[i].spin = 1;
    const std::string no_yaw = af::check(same, bad);
    EXPECT_NE(no_yaw.find("cannot produce yaw"), std::string::npos) << no_yaw;
    EXPECT_NE(no_yaw.find("rank 3 < 4"), std::string::npos) << no_yaw;
    // Rotors on the x axis only: no roll torque.
    af::Airframe line = a;
    for (int i = 0; i < 4; ++i) {
        line.rotors[i].position_B_m[0] = 0.1 * (i + 1) - 0.25;
        line.rotors[i].position_B_m[1] = 0;
    }
    const std::string no_roll = af::check(line, bad);
    EXPECT_NE(no_roll.find("cannot produce roll"), std::string::npos) << no_roll;
    EXPECT_EQ(no_roll.rfind("the rotors cannot produce roll independently", 0), 0u) << "roll alone is missing";
    // Counts outside 4-12.
    af::Airframe three = a;
    three.count = 3;
    EXPECT_EQ(af::check(three, bad), "expected 4 to 12 rotors, got 3");
    af::Airframe thirteen = a;
    thirteen.count = 13;
    EXPECT_EQ(af::check(thirteen, bad), "expected 4 to 12 rotors, got 13");
}

TEST(Airframe, EffectivenessIsTheTorqueOfEachRotorsThrust) {
    // r x (0, 0, -T) = (-y T, x T, 0) and the drag torque s k_m about z_B.
    const af::Airframe a = af::named(af::Frame::kQuadX, 0.25, 0, 2e-5, 3e-7);
    double e[4][af::kMaxRotors];
    af::effectiveness(a, e);
    const double c = 0.25 / std::sqrt(2.0) * 2e-5;
    EXPECT_DOUBLE_EQ(e[0][0], 2e-5);
    EXPECT_NEAR(e[1][0], -c, 1e-20);  // front right: +thrust rolls left (negative roll)
    EXPECT_NEAR(e[2][0], c, 1e-20);   // and pitches up (positive pitch)
    EXPECT_DOUBLE_EQ(e[3][0], 3e-7);
    EXPECT_DOUBLE_EQ(e[3][2], -3e-7);
    EXPECT_EQ(e[0][4], 0.0);  // past the rotor count
}
