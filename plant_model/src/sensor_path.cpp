#include "hilbench/plant_model/sensor_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hilbench::plant {

LowPass3::LowPass3(int order, double cutoff_hz, double sample_hz) {
    if (!(cutoff_hz > 0.0) || !(sample_hz > 0.0)) return;
    active_ = true;
    const double k = std::tan(std::numbers::pi * cutoff_hz / sample_hz);
    if (order == 1) {
        // H(s) = 1 / (1 + s/wc) -> (k + k z^-1) / ((1 + k) + (k - 1) z^-1)
        b0_ = b1_ = k / (1.0 + k);
        a1_ = (k - 1.0) / (1.0 + k);
        return;
    }
    // H(s) = 1 / (1 + sqrt2 s/wc + (s/wc)^2)
    const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
    b0_ = k * k * norm;
    b1_ = 2.0 * b0_;
    b2_ = b0_;
    a1_ = 2.0 * (k * k - 1.0) * norm;
    a2_ = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
}

void LowPass3::reset(const Vec3& x) { x1_ = x2_ = y1_ = y2_ = x; }

Vec3 LowPass3::update(const Vec3& x) {
    if (!active_) return x;
    const Vec3 y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y;
    return y;
}

SensorPath::SensorPath(const VehicleParameters& p, std::uint64_t seed) : p_(p) {
    if (!(p.imu_rate_hz > 0.0)) return;
    sample_s_ = 1.0 / p.imu_rate_hz;
    gyro_ = LowPass3(p.gyro_lpf_order, p.gyro_lpf_cutoff_hz, p.imu_rate_hz);
    attitude_ = LowPass3(p.attitude_lpf_order, p.attitude_lpf_cutoff_hz, p.imu_rate_hz);
    est_alpha_ = p.attitude_path_lag_s > 0.0 ? 1.0 - std::exp(-sample_s_ / p.attitude_path_lag_s) : 1.0;
    rotors_ = p.rotor_count();
    hover_speed_radps_ = p.hover_speeds_radps();
    // Each rotor's phase is its own: seeded, so a Monte Carlo over seeds
    // also varies how the rotor lines beat.
    Rng rng(seed ^ 0x5A17'0B5E'D00D'F00Dull);
    for (int i = 0; i < rotors_; ++i) phase0_rad_(i) = 2.0 * std::numbers::pi * rng.uniform();
}

void SensorPath::reset(const State& s, double t0_s) {
    t0_s_ = t0_s;
    n_ = 0;
    gyro_.reset(s.omega_B_radps);
    attitude_.reset(s.euler_rad);
    estimate_ = s.euler_rad;
    euler_line_.fill(s.euler_rad);
    omega_line_.fill(s.omega_B_radps);
    head_ = 0;
    phase_rad_ = phase0_rad_;
    ripple_.setZero();
    amplitude_.setZero();
    have_cmd_ = false;
}

void SensorPath::set_commands(const RotorVec& esc_cmd, double dt_s) {
    if (!enabled()) return;
    if (!have_cmd_) {
        last_cmd_ = esc_cmd;
        have_cmd_ = true;
    }
    const double beta = 1.0 - std::exp(-dt_s / kRippleTimeConstant_s);
    for (int i = 0; i < rotors_; ++i) {
        const double d = std::isfinite(esc_cmd(i) - last_cmd_(i)) ? std::abs(esc_cmd(i) - last_cmd_(i)) : 0.0;
        ripple_(i) += beta * (d - ripple_(i));
    }
    last_cmd_ = esc_cmd;
}

double SensorPath::next_sample_s() const {
    return enabled() ? t0_s_ + static_cast<double>(n_ + 1) * sample_s_ : std::numeric_limits<double>::infinity();
}

void SensorPath::on_sample(double /*t_s*/, const State& s) {
    ++n_;
    Vec3 vib = Vec3::Zero();
    if (p_.vibration_gyro_radps > 0.0 || p_.vibration_ripple_radps_per_cmd > 0.0) {
        for (int i = 0; i < rotors_; ++i) {
            const double w = s.rotor_speed_radps(i);
            // The rotor's phase advances by its speed over one sample.
            phase_rad_(i) = std::fmod(phase_rad_(i) + w * sample_s_, 2.0 * std::numbers::pi);
            const double rel = w / hover_speed_radps_(i);
            amplitude_(i) = p_.vibration_gyro_radps * rel * rel + p_.vibration_ripple_radps_per_cmd * ripple_(i);
            const double ph = phase_rad_(i);
            // Once per revolution and blade pass (two blades) at half of it.
            const double s1 = std::sin(ph), c1 = std::cos(ph), s2 = 0.5 * std::sin(2.0 * ph), c2 = 0.5 * std::cos(2.0 * ph);
            vib += amplitude_(i) * Vec3(s1 + s2, c1 + c2, 0.2 * (s1 - s2));
        }
    }
    const Vec3 omega = gyro_.update(s.omega_B_radps + vib);
    const Vec3 euler = attitude_.update(s.euler_rad);
    estimate_ += est_alpha_ * (euler - estimate_);
    head_ = (head_ + 1) % static_cast<int>(euler_line_.size());
    euler_line_[static_cast<std::size_t>(head_)] = estimate_;
    omega_line_[static_cast<std::size_t>(head_)] = omega;
}

State SensorPath::output(const State& now) const {
    if (!enabled()) return now;
    const int size = static_cast<int>(euler_line_.size());
    const int delay = std::clamp(p_.sensor_delay_samples, 0, kMaxDelaySamples);
    const auto k = static_cast<std::size_t>((head_ - delay + size) % size);
    State out = now;
    out.euler_rad = euler_line_[k];
    out.omega_B_radps = omega_line_[k];
    return out;
}

}  // namespace hilbench::plant
