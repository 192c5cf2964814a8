#pragma once
// The flight controller's sensor path: what stands between the
// airframe's true attitude and rates and the values the attitude controller
// is given. All of it runs at the IMU's own rate, inside the control period
// (the plant samples for it, plant.hpp SampleSink):
//
//   gyro:     omega_B + rotor vibration -> Butterworth low-pass (order 1|2)
//   attitude: euler -> Butterworth low-pass (order 1|2) -> attitude-path
//             lag (first order, time constant attitude_path_lag_s: the
//             estimator's lag and the outer path's unmodelled lags, lumped)
//   both:     -> transport delay of sensor_delay_samples IMU samples
//
// The controller gets the newest delayed sample at the control instant.
// Vibration: each rotor adds a once-per-revolution and a blade-pass (twice
// per revolution) component at its own speed, as a rotating imbalance would
// (roll with the sine, pitch with the cosine of the rotor's phase, a fifth
// of it on yaw). Sampled at the IMU rate, a 100 Hz rotor line lands wherever
// the sampling folds it, then the filter and the controller's own sampling
// fold it again: aliasing is a property of the path, not of a formula. The
// amplitude grows with the rotor's speed squared (imbalance force) and with
// the ripple of its command (the mean |command change| per period, low-pass
// over 0.1 s): a chattering controller shakes the frame and sees it.
//
// With imu_rate_hz = 0 the path is off: output() is the true state at the
// control instant, the plant of before.
#include <array>
#include <cstdint>

#include "hilbench/plant_model/multirotor.hpp"
#include "hilbench/plant_model/plant.hpp"
#include "hilbench/plant_model/random.hpp"

namespace hilbench::plant {

// A Butterworth low-pass of order 1 or 2 on three channels, discretised by
// the bilinear transform with the cutoff pre-warped (so the -3 dB point is
// exactly at cutoff_hz). cutoff_hz = 0: a pass-through.
class LowPass3 {
public:
    LowPass3() = default;
    LowPass3(int order, double cutoff_hz, double sample_hz);
    void reset(const Vec3& x);  // to the steady state at x
    Vec3 update(const Vec3& x);
    [[nodiscard]] bool active() const { return active_; }

private:
    bool active_ = false;
    double b0_ = 1, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;
    Vec3 x1_ = Vec3::Zero(), x2_ = Vec3::Zero(), y1_ = Vec3::Zero(), y2_ = Vec3::Zero();
};

class SensorPath final : public SampleSink {
public:
    static constexpr int kMaxDelaySamples = 64;
    static constexpr double kRippleTimeConstant_s = 0.1;  // low-pass of the command ripple driving the vibration

    SensorPath(const VehicleParameters& p, std::uint64_t seed);
    [[nodiscard]] bool enabled() const { return sample_s_ > 0.0; }
    // Filters and delay line at the steady state of `s` (no start-up transient).
    void reset(const State& s, double t0_s);
    // Once per control period, with the commands applied for it.
    void set_commands(const RotorVec& esc_cmd, double dt_s);
    [[nodiscard]] double next_sample_s() const override;
    void on_sample(double t_s, const State& s) override;
    // What the controller is given at the control instant: the path's
    // attitude and rates, the true rotor speeds; `now` itself when off.
    [[nodiscard]] State output(const State& now) const;
    // The vibration's current amplitude per rotor, rad/s (for tests and logs).
    [[nodiscard]] const RotorVec& vibration_amplitude_radps() const { return amplitude_; }

private:
    VehicleParameters p_;
    double sample_s_ = 0.0;
    double t0_s_ = 0.0;
    long n_ = 0;  // samples taken since reset; the next is at t0 + (n + 1) T
    LowPass3 gyro_, attitude_;
    double est_alpha_ = 1.0;  // attitude-path lag, per sample
    Vec3 estimate_ = Vec3::Zero();
    std::array<Vec3, kMaxDelaySamples + 1> euler_line_{}, omega_line_{};
    int head_ = 0;
    RotorVec phase_rad_ = RotorVec::Zero(), phase0_rad_ = RotorVec::Zero();
    RotorVec ripple_ = RotorVec::Zero(), last_cmd_ = RotorVec::Zero(), amplitude_ = RotorVec::Zero();
    bool have_cmd_ = false;
    int rotors_ = 0;
    RotorVec hover_speed_radps_ = RotorVec::Ones();  // per rotor, the trimmed hover
};

}  // namespace hilbench::plant
