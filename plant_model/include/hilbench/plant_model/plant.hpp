#pragma once
// The integrated plant: HexacopterModel advanced by SUNDIALS CVODE, one
// control period at a time, with inputs held (zero-order hold) over each
// period and the integrator re-initialised at every input change.
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hilbench/plant_model/hexacopter.hpp"

namespace hilbench::plant {

enum class Method : std::uint8_t {
    kAdams,  // non-stiff, fixed-point nonlinear iteration (default)
    kBdf,    // stiff, Newton iteration with a dense linear solver
};

struct SolverOptions {
    Method method = Method::kAdams;
    double rtol = 1e-6;               // relative tolerance
    double atol = 1e-9;               // absolute tolerance (rad, rad/s and rad/s alike)
    long max_steps = 20000;           // per control period
    // |theta| beyond which a step ends with kSingularityApproach: the Euler
    // kinematics (R_BPY) are singular at +-90 deg.
    double max_abs_pitch_rad = 85.0 * std::numbers::pi / 180.0;
};

struct SolverStats {
    long steps = 0;
    long rhs_evals = 0;
    long error_test_failures = 0;
    long nonlinear_convergence_failures = 0;
};

// A failed SUNDIALS call: names the call and its return code.
class SundialsError : public std::runtime_error {
public:
    SundialsError(const std::string& call, int code, const std::string& detail);
    [[nodiscard]] int code() const { return code_; }

private:
    int code_;
};

enum class StepStatus : std::uint8_t {
    kOk,
    kSingularityApproach,  // |theta| reached max_abs_pitch_rad; state is at the crossing
};

struct StepResult {
    StepStatus status = StepStatus::kOk;
    double t_s = 0.0;     // time reached (less than t + dt on a singularity stop)
    State state;
    SolverStats stats;    // this period only
};

// Something that samples the state inside a control period (the IMU of the
// sensor path): the plant integrates to each of its sample times in turn and
// hands it the state there.
class SampleSink {
public:
    virtual ~SampleSink() = default;
    // The next sample time, s (infinity: none).
    [[nodiscard]] virtual double next_sample_s() const = 0;
    virtual void on_sample(double t_s, const State& s) = 0;
};

class Plant {
public:
    Plant(const VehicleParameters& params, const SolverOptions& options = {});
    ~Plant();
    Plant(const Plant&) = delete;
    Plant& operator=(const Plant&) = delete;

    void reset(const State& initial, double t0_s = 0.0);
    // Advances by dt_s with `in` held constant (after the ESC delay, if the
    // vehicle has one: until then the previous command holds). Samples for
    // `sink` on the way. Throws SundialsError when the integrator fails;
    // never returns non-finite state.
    StepResult step(double dt_s, const Inputs& in, SampleSink* sink = nullptr);

    HexacopterModel& model() { return model_; }
    [[nodiscard]] const HexacopterModel& model() const { return model_; }
    [[nodiscard]] const State& state() const { return state_; }
    [[nodiscard]] double time_s() const { return t_s_; }
    [[nodiscard]] const SolverStats& total_stats() const { return total_; }
    [[nodiscard]] const RotorVec& applied_esc_cmd() const { return applied_cmd_; }
    [[nodiscard]] const SolverOptions& options() const { return options_; }

    // Used by the CVODE callbacks.
    struct Callbacks;

private:
    // Integrates from t_s_ to t_b_s with the current target held, sampling
    // for `sink`; false when the pitch root stopped it.
    bool integrate_to(double t_b_s, SampleSink* sink, StepResult& result);
    [[nodiscard]] State clean(const double* x, double t_s) const;
    HexacopterModel model_;
    SolverOptions options_;
    State state_;
    double t_s_ = 0.0;
    RotorVec applied_cmd_ = RotorVec::Zero();
    RotorVec esc_output_cmd_ = RotorVec::Zero();  // what the ESC outputs now (lags applied_cmd_ by esc_delay_s)
    RotorVec target_speed_ = RotorVec::Zero();
    Vec3 disturbance_ = Vec3::Zero();
    SolverStats total_;
    struct Cvode;
    std::unique_ptr<Cvode> cvode_;
    bool initialised_ = false;
};

}  // namespace hilbench::plant
