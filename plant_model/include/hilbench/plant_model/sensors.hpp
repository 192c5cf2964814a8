#pragma once
// Sensor model: measured attitude and body rates with optional bias, seeded
// white noise and quantisation, with the true values kept alongside.
#include <cstdint>

#include "hilbench/plant_model/multirotor.hpp"
#include "hilbench/plant_model/random.hpp"

namespace hilbench::plant {

struct SensorParameters {
    double angle_noise_std_rad = 0.0;
    double rate_noise_std_radps = 0.0;
    Vec3 angle_bias_rad = Vec3::Zero();
    Vec3 rate_bias_radps = Vec3::Zero();
    double angle_lsb_rad = 0.0;    // quantisation step; 0 = none
    double rate_lsb_radps = 0.0;   // quantisation step; 0 = none
    std::uint64_t seed = 1;
};

struct Measurement {
    Vec3 euler_rad = Vec3::Zero();
    Vec3 omega_B_radps = Vec3::Zero();
    Vec3 true_euler_rad = Vec3::Zero();
    Vec3 true_omega_B_radps = Vec3::Zero();
};

class SensorModel {
public:
    explicit SensorModel(const SensorParameters& p = {}) : p_(p), rng_(p.seed) {}
    Measurement measure(const State& s);
    void set_parameters(const SensorParameters& p) { p_ = p; }
    [[nodiscard]] const SensorParameters& parameters() const { return p_; }

private:
    SensorParameters p_;
    Rng rng_;
};

}  // namespace hilbench::plant
