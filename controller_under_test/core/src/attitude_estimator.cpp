#include "hilbench/controller/attitude_estimator.hpp"

#include <cmath>

namespace hilbench::controller {

namespace {
constexpr Scalar kHalfTurn_rad = Scalar(3.14159265358979323846);
// Pitch is kept short of +-90 deg, where the Euler kinematics are singular.
constexpr Scalar kPitchLimit_rad = Scalar(1.55);

Scalar wrap_half_turn(Scalar a) {
    while (a > kHalfTurn_rad) a -= 2 * kHalfTurn_rad;
    while (a < -kHalfTurn_rad) a += 2 * kHalfTurn_rad;
    return a;
}
}  // namespace

bool AttitudeEstimator::tilt_of(const Scalar f[3], Scalar& roll, Scalar& pitch) const {
    // A vehicle at rest in FRD reads f_B = g (sin theta, -sin phi cos theta,
    // -cos phi cos theta).
    const Scalar n2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    const Scalar g2 = c_.gravity_mps2 * c_.gravity_mps2;
    if (!is_finite(n2) || n2 < Scalar(0.25) * g2 || n2 > Scalar(2.25) * g2) return false;
    roll = std::atan2(-f[1], -f[2]);
    pitch = std::atan2(f[0], std::sqrt(f[1] * f[1] + f[2] * f[2]));
    return true;
}

AttitudeEstimate AttitudeEstimator::update(const ImuSample& s) {
    for (int i = 0; i < 3; ++i) {
        if (!is_finite(s.gyro_integral_rad[i]) || !is_finite(s.gyro_latest_radps[i])) return e_;
    }
    if (!is_finite(s.interval_s) || s.interval_s < 0) return e_;
    e_.p_radps = s.gyro_latest_radps[0];
    e_.q_radps = s.gyro_latest_radps[1];
    e_.r_radps = s.gyro_latest_radps[2];
    Scalar roll_a = 0, pitch_a = 0;
    const bool tilt = tilt_of(s.accel_mps2, roll_a, pitch_a);
    if (!started_) {
        if (!tilt) return e_;  // nothing to start from yet
        e_.roll_rad = roll_a;
        e_.pitch_rad = pitch_a;
        e_.yaw_rad = 0;
        started_ = true;
        return e_;
    }
    const Scalar dt = s.interval_s;
    if (dt > 0) {
        // ZYX Euler kinematics with the interval's mean body rate.
        const Scalar p = s.gyro_integral_rad[0] / dt, q = s.gyro_integral_rad[1] / dt, r = s.gyro_integral_rad[2] / dt;
        const Scalar sf = std::sin(e_.roll_rad), cf = std::cos(e_.roll_rad);
        const Scalar ct = std::cos(e_.pitch_rad), tt = std::tan(e_.pitch_rad);
        e_.roll_rad += dt * (p + (q * sf + r * cf) * tt);
        e_.pitch_rad += dt * (q * cf - r * sf);
        e_.yaw_rad += dt * (q * sf + r * cf) / ct;
    }
    if (tilt) {
        const Scalar k = dt / (c_.tilt_time_constant_s + dt);
        e_.roll_rad += k * wrap_half_turn(roll_a - e_.roll_rad);
        e_.pitch_rad += k * (pitch_a - e_.pitch_rad);
    }
    e_.roll_rad = wrap_half_turn(e_.roll_rad);
    e_.yaw_rad = wrap_half_turn(e_.yaw_rad);
    e_.pitch_rad = clamp(e_.pitch_rad, -kPitchLimit_rad, kPitchLimit_rad);
    return e_;
}

}  // namespace hilbench::controller
