#pragma once
// The integrated plant: HexacopterModel advanced by SUNDIALS CVODE, one
// control period at a time, with inputs held (zero-order hold) over each
// period.
//
// Two ways to integrate the same model (SolverOptions::integration):
//  - kContinuous (default). The held inputs are integrated in closed form:
//    the motor lag per held command (w(t) = T + (w0 - T) exp(-(t - t0)/tau),
//    exact for eq. (7)'s first-order rotor stage), and the body rate that the
//    held torques build up, omega_held_B(t) = J^-1 int (tau_rotors + d) dt
//    (w^2 is a sum of exponentials, d is constant). CVODE integrates the
//    Euler angles and z = omega_B - omega_held_B, whose right-hand side has
//    only the state-dependent torques (gyroscopic, payload weight): it is
//    continuous where the inputs step, so CVODE runs on across period
//    boundaries, stopping at each (CVodeSetStopTime), without a restart.
//    Running on across the steps without that split was tried and rejected:
//    the kinks put errors into the multistep history that the error test
//    does not see (8e-3 rad against 2.4e-4, docs/performance.md).
//  - kRestart: the twelve-state system, CVODE re-initialised at every input
//    change (order-1 restart). The path before issue #16, kept to compare.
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

enum class Integration : std::uint8_t {
    kContinuous,  // closed-form motor lag, CVODE runs across periods (default)
    kRestart,     // motors in CVODE's state, re-initialised every period
};

struct SolverOptions {
    Method method = Method::kAdams;
    Integration integration = Integration::kContinuous;
    double rtol = 1e-6;               // relative tolerance
    double atol = 1e-9;               // absolute tolerance (rad, rad/s and rad/s alike)
    long max_steps = 20000;           // per control period
    // |theta| beyond which a step ends with kSingularityApproach: the Euler
    // kinematics (R_BPY) are singular at +-90 deg.
    double max_abs_pitch_rad = 85.0 * std::numbers::pi / 180.0;
    // kContinuous: largest |omega_held_B| component, rad/s, before the split
    // omega_B = z + omega_held_B is re-based (a CVODE restart); see plant.cpp.
    double rebase_held_rate_radps = 4.0;
    // kContinuous: CVODE's vector operations at the body state's fixed
    // length (src/fixed_nvector.hpp); bit-identical results, fewer
    // instructions. false keeps SUNDIALS' serial operations (the perf
    // comparison's baseline).
    bool fixed_length_vector_ops = true;
};

struct SolverStats {
    long steps = 0;
    long rhs_evals = 0;
    long error_test_failures = 0;
    long nonlinear_convergence_failures = 0;
    long restarts = 0;  // CVodeReInit calls (kRestart: one per segment)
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

    // The held motor command of one integration segment, solved in closed
    // form: each rotor approaches its target with the time constant of the
    // side it starts on (the lag's direction cannot change inside a segment).
    struct MotorSegment {
        double t0_s = 0.0;
        RotorVec w0_radps = RotorVec::Zero();
        RotorVec target_radps = RotorVec::Zero();
        RotorVec rate_per_s = RotorVec::Zero();  // 1 / tau of each rotor's side
        Vec3 omega_held0_B_radps = Vec3::Zero();    // body rate the held torques built up until t0
        std::array<Vec3, kRotors> accel_per_w2{};   // HexacopterModel::rotor_accel_per_w2
        Vec3 disturbance_accel_B_radps2 = Vec3::Zero();  // J^-1 times the held disturbance torque
        [[nodiscard]] RotorVec speed_at(double t_s) const;
        // omega_held_B(t) = omega_held0 + J^-1 d (t - t0) + sum_i a_i
        // int_t0^t w_i^2: in closed form (w_i^2 is a sum of exponentials).
        [[nodiscard]] Vec3 omega_held_at(double t_s) const;
    };

private:
    // Integrates from t_s_ to t_b_s with the current target held, sampling
    // for `sink`; false when the pitch root stopped it.
    bool integrate_to(double t_b_s, SampleSink* sink, StepResult& result);
    // The full state at t_s from CVODE's vector (12 states, or the 6 rigid-
    // body states plus the closed-form motors), range-checked.
    [[nodiscard]] State clean(const double* x, double t_s) const;
    void begin_segment(double t0_s);
    void add_counters(StepResult& result);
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
    bool continuous_ = true;
    bool needs_reinit_ = true;       // continuous: CVODE's history does not hold state_
    unsigned model_revision_ = 0;    // continuous: the model's revision CVODE's history was built with
    MotorSegment motors_;
    bool rebase_held_rate_ = true;  // the next segment starts omega_held at 0 (after a ReInit)
    SolverStats counted_;            // CVODE's counters already added (they run on since the last ReInit)
};

}  // namespace hilbench::plant
