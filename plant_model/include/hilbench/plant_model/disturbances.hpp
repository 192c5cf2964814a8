#pragma once
// Disturbance torque generators (plant_model/disturbances). All are
// deterministic for a given seed. Each component is active on
// [start_s, end_s) and contributes zero outside it; an axis sums its
// components. Values are body-frame torques in N*m.
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "hilbench/plant_model/multirotor.hpp"
#include "hilbench/plant_model/random.hpp"

namespace hilbench::plant {

enum class DisturbanceKind : std::uint8_t { kStep, kRamp, kSine, kOneMinusCosine, kDryden };
// Dryden shaping filters: the first-order longitudinal form and the
// second-order transverse form of MIL-F-8785C.
enum class DrydenForm : std::uint8_t { kLongitudinal, kTransverse };

struct DisturbanceComponent {
    DisturbanceKind kind = DisturbanceKind::kStep;
    double start_s = 0.0;
    double end_s = std::numeric_limits<double>::infinity();
    double amplitude_Nm = 0.0;     // step level; sine amplitude; 1-cosine peak
    double rate_Nm_per_s = 0.0;    // ramp slope (value = rate * (t - start))
    double frequency_hz = 0.0;     // sine
    double phase_rad = 0.0;        // sine
    double duration_s = 0.0;       // 1-cosine gust length
    double sigma_Nm = 0.0;         // Dryden intensity (standard deviation)
    double length_scale_m = 0.0;   // Dryden L
    double airspeed_mps = 0.0;     // Dryden V
    DrydenForm form = DrydenForm::kLongitudinal;
    std::uint64_t seed = 1;        // Dryden noise seed
};

// One axis: a sum of components, sampled in time order at a fixed period.
class DisturbanceChannel {
public:
    explicit DisturbanceChannel(double sample_period_s);
    void add(const DisturbanceComponent& c);
    // Value held over [t_s, t_s + period). Must be called with increasing t.
    double sample(double t_s);
    [[nodiscard]] bool empty() const { return parts_.empty(); }

private:
    struct Part {
        DisturbanceComponent c;
        Rng rng;
        // Dryden filter: y_k = sum b_i w_{k-i} - sum a_i y_{k-i}, scaled.
        double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0, gain = 0;
        double w1 = 0, w2 = 0, y1 = 0, y2 = 0;
        bool started = false;
    };
    static void design_dryden(Part& p, double dt_s);
    double dt_s_;
    std::vector<Part> parts_;
};

// Three axes (x, y, z of the body frame).
class DisturbanceGenerator {
public:
    explicit DisturbanceGenerator(double sample_period_s);
    void add(int axis, const DisturbanceComponent& c);
    Vec3 sample(double t_s);

private:
    std::array<DisturbanceChannel, 3> axes_;
};

}  // namespace hilbench::plant
