#pragma once
// The attitude a flight board estimates from its IMU alone: a complementary
// filter in Euler angles (Mahony, Hamel and Pflimlin, "Nonlinear
// complementary filters on the special orthogonal group", IEEE TAC 53(5),
// 2008, in its small-angle Euler form). The gyro's integral over the sample
// interval propagates roll, pitch and yaw through the ZYX Euler kinematics;
// the accelerometer, read as gravity's direction, pulls roll and pitch
// towards its tilt with time constant tilt_time_constant_s. Yaw has no
// reference (no magnetometer here) and is the gyro's integral.
//
// A plain class: update(sample) -> estimate; no I/O, clock or allocation.
#include "hilbench/controller/scalar.hpp"

namespace hilbench::controller {

struct ImuSample {
    Scalar interval_s = 0;                 // the integral's interval
    Scalar gyro_integral_rad[3] = {0, 0, 0};  // body frame (FRD)
    Scalar gyro_latest_radps[3] = {0, 0, 0};
    Scalar accel_mps2[3] = {0, 0, 0};         // specific force, body frame (FRD)
};

struct AttitudeEstimate {
    Scalar roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
    Scalar p_radps = 0, q_radps = 0, r_radps = 0;
};

struct AttitudeEstimatorConfig {
    // Crossover of the accelerometer's tilt and the gyro's integral, s: a
    // design choice of the reference node (documented in docs/dronecan.md),
    // not a property of the vehicle.
    Scalar tilt_time_constant_s = Scalar(0.5);
    // Accelerometer magnitudes outside [0.5 g, 1.5 g] are not gravity's
    // direction alone: the tilt correction skips them.
    Scalar gravity_mps2 = Scalar(9.80665);
};

class AttitudeEstimator {
public:
    void configure(const AttitudeEstimatorConfig& c) { c_ = c; }
    // Forget the estimate: the next sample starts it from its accelerometer tilt.
    void reset() { started_ = false; }
    // One IMU sample; a non-finite or negative interval leaves the estimate as it was.
    AttitudeEstimate update(const ImuSample& s);
    [[nodiscard]] const AttitudeEstimate& estimate() const { return e_; }
    [[nodiscard]] bool started() const { return started_; }

private:
    // Roll and pitch of gravity's direction in a specific force; false when
    // the force is not near 1 g or not finite.
    bool tilt_of(const Scalar f[3], Scalar& roll, Scalar& pitch) const;
    AttitudeEstimatorConfig c_;
    AttitudeEstimate e_;
    bool started_ = false;
};

}  // namespace hilbench::controller
