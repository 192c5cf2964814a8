// The IMU-only attitude estimate (attitude_estimator.hpp) against
// invariants and the complementary filter's closed-form response.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hilbench/controller/attitude_estimator.hpp"

namespace c = hilbench::controller;

namespace {

constexpr double kStandardGravity_mps2 = 9.80665;
constexpr double kImuPeriod_s = 0.008;

// What an accelerometer at rest reads at roll phi, pitch theta (FRD).
c::ImuSample at_rest(double phi, double theta, const double rate[3] = nullptr) {
    c::ImuSample s;
    s.interval_s = kImuPeriod_s;
    s.accel_mps2[0] = kStandardGravity_mps2 * std::sin(theta);
    s.accel_mps2[1] = -kStandardGravity_mps2 * std::sin(phi) * std::cos(theta);
    s.accel_mps2[2] = -kStandardGravity_mps2 * std::cos(phi) * std::cos(theta);
    for (int i = 0; i < 3 && rate != nullptr; ++i) {
        s.gyro_latest_radps[i] = rate[i];
        s.gyro_integral_rad[i] = rate[i] * kImuPeriod_s;
    }
    return s;
}

}  // namespace

TEST(AttitudeEstimator, StartsFromTheAccelerometersTilt) {
    c::AttitudeEstimator e;
    const auto r = e.update(at_rest(0.17, -0.09));
    ASSERT_TRUE(e.started());
    constexpr double kTol = 1e-12;  // rad: atan2 of exact values
    EXPECT_NEAR(r.roll_rad, 0.17, kTol);
    EXPECT_NEAR(r.pitch_rad, -0.09, kTol);
    EXPECT_EQ(r.yaw_rad, 0.0);
}

TEST(AttitudeEstimator, LevelAndStillStaysLevelAndStill) {
    c::AttitudeEstimator e;
    c::AttitudeEstimate r;
    for (int k = 0; k < 10000; ++k) r = e.update(at_rest(0, 0));
    EXPECT_EQ(r.roll_rad, 0.0);
    EXPECT_EQ(r.pitch_rad, 0.0);
    EXPECT_EQ(r.yaw_rad, 0.0);
}

TEST(AttitudeEstimator, FollowsARollWhereGyroAndAccelerometerAgree) {
    // Rolling at 0.5 rad/s for 0.4 s, every sample consistent: the estimate
    // is the true roll but for the Euler step's error (first order in dt).
    c::AttitudeEstimator e;
    const double p[3] = {0.5, 0, 0};
    e.update(at_rest(0, 0));
    c::AttitudeEstimate r;
    for (int k = 1; k <= 50; ++k) r = e.update(at_rest(0.5 * kImuPeriod_s * k, 0, p));
    constexpr double kTol = 1e-9;  // rad: the roll axis alone has no kinematic coupling
    EXPECT_NEAR(r.roll_rad, 0.2, kTol);
    EXPECT_NEAR(r.pitch_rad, 0.0, kTol);
    EXPECT_NEAR(r.p_radps, 0.5, 1e-15);
}

TEST(AttitudeEstimator, ABiasedGyroSettlesAtRateTimesTimeConstant) {
    // With the accelerometer level and the gyro reading a constant b, the
    // filter phi' = b + (0 - phi)/tau (discretised with k = dt/(tau + dt))
    // settles at phi = b tau exactly: phi = (1 - k)(phi + b dt) has the
    // fixed point b dt (1 - k)/k = b tau.
    c::AttitudeEstimator e;
    c::AttitudeEstimatorConfig cfg;
    cfg.tilt_time_constant_s = 0.5;
    e.configure(cfg);
    const double bias[3] = {0.02, 0, 0};
    e.update(at_rest(0, 0));
    c::AttitudeEstimate r;
    for (int k = 0; k < 5000; ++k) r = e.update(at_rest(0, 0, bias));
    constexpr double kTol = 1e-9;  // rad: 40 s is 80 time constants
    EXPECT_NEAR(r.roll_rad, 0.02 * 0.5, kTol);
}

TEST(AttitudeEstimator, TheTiltCorrectionHasItsTimeConstant) {
    // Started 0.1 rad off (the accelerometer then says level), the error
    // decays by (1 - k)^n, k = dt/(tau + dt): after tau/dt samples to
    // (1 + dt/tau)^(-tau/dt), close to 1/e.
    c::AttitudeEstimator e;
    e.update(at_rest(0.1, 0));
    c::AttitudeEstimate r;
    const int n = static_cast<int>(std::lround(0.5 / kImuPeriod_s));
    for (int k = 0; k < n; ++k) r = e.update(at_rest(0, 0));
    const double expected = 0.1 * std::pow(1.0 - kImuPeriod_s / (0.5 + kImuPeriod_s), n);
    EXPECT_NEAR(r.roll_rad, expected, 1e-12);
    EXPECT_NEAR(r.roll_rad / 0.1, std::exp(-1.0), 0.01);
}

TEST(AttitudeEstimator, BadSamplesLeaveTheEstimate) {
    c::AttitudeEstimator e;
    e.update(at_rest(0.1, 0.05));
    const c::AttitudeEstimate before = e.estimate();
    c::ImuSample nan = at_rest(0, 0);
    nan.gyro_integral_rad[1] = std::numeric_limits<double>::quiet_NaN();
    e.update(nan);
    c::ImuSample neg = at_rest(0, 0);
    neg.interval_s = -1;
    e.update(neg);
    EXPECT_EQ(e.estimate().roll_rad, before.roll_rad);
    EXPECT_EQ(e.estimate().pitch_rad, before.pitch_rad);
    // Free fall (no specific force): propagated by the gyro, not pulled level.
    c::ImuSample fall = at_rest(0, 0);
    fall.accel_mps2[0] = fall.accel_mps2[1] = fall.accel_mps2[2] = 0;
    e.update(fall);
    EXPECT_EQ(e.estimate().roll_rad, before.roll_rad);
    // Nothing to start from: no estimate yet.
    c::AttitudeEstimator fresh;
    fresh.update(fall);
    EXPECT_FALSE(fresh.started());
}
