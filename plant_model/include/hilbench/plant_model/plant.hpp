#pragma once
// The integrated plant: MultirotorModel advanced by SUNDIALS CVODE, one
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
//    With SolverOptions::split_angles (the default) the Euler angles are
//    split the same way: theta_held = int omega_held dt in closed form,
//    CVODE integrating xi = euler - theta_held. The kink a stepped motor
//    target puts into omega_held then reaches xi' only through
//    (W(euler) - I), of the order of the tilt: Table 1 takes 3.7 CVODE
//    steps a period instead of 6.7 (docs/performance.md).
//    Running on across the steps without that split was tried and rejected:
//    the kinks put errors into the multistep history that the error test
//    does not see (8e-3 rad against 2.4e-4, docs/performance.md).
//  - kRestart: the (6 + n)-state system, CVODE re-initialised at every input
//    change (order-1 restart): slower, kept to compare against.
#include <array>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hilbench/plant_model/multirotor.hpp"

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
    // kContinuous: the Euler angles' held part, theta_held = int
    // omega_held dt, in closed form too, CVODE integrating xi = euler -
    // theta_held (MultirotorModel::body_derivative_split_angle). false keeps
    // the Euler angles themselves in CVODE (the rate-split path).
    bool split_angles = true;
    // split_angles: largest |theta_held| component, rad, before a re-base.
    double rebase_held_angle_rad = 0.5;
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

    MultirotorModel& model() { return model_; }
    [[nodiscard]] const MultirotorModel& model() const { return model_; }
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
        std::array<Vec3, kMaxRotors> accel_per_w2{};   // MultirotorModel::rotor_accel_per_w2
        int rotor_count = 0;
        Vec3 disturbance_accel_B_radps2 = Vec3::Zero();  // J^-1 times the held disturbance torque
        [[nodiscard]] RotorVec speed_at(double t_s) const;
        // omega_held_B(t) = omega_held0 + J^-1 d (t - t0) + sum_i a_i
        // int_t0^t w_i^2: in closed form (w_i^2 is a sum of exponentials).
        [[nodiscard]] Vec3 omega_held_at(double t_s) const;
        // split_angles: int omega_held dt until t0, rad.
        Vec3 theta_held0_B_rad = Vec3::Zero();
        // split_angles: the same sums as omega_held_at with the rotors of one
        // lag rate folded into per-segment coefficients (fold()), so each
        // evaluation costs one exponential per distinct rate:
        //   omega_held = omega_held0 + G s + sum_r (u_r e1_r + v_r e2_r),
        //   theta_held = theta_held0 + omega_held0 s + G s^2/2
        //                + sum_r (u_r (s - e1_r/r) + v_r (s - e2_r/(2 r))),
        // with s = t - t0, e1 = 1 - e^{-r s}, e2 = 1 - e^{-2 r s}.
        struct RateGroup {
            double rate_per_s = 0.0;
            Vec3 u_radps = Vec3::Zero();  // sum_i a_i 2 T_i D_i / r
            Vec3 v_radps = Vec3::Zero();  // sum_i a_i D_i^2 / (2 r)
        };
        std::array<RateGroup, kMaxRotors> groups{};
        int group_count = 0;
        Vec3 held_accel_B_radps2 = Vec3::Zero();  // G = J^-1 d + sum_i a_i T_i^2
        void fold();
        // omega_held and theta_held at t_s from the folded coefficients. CVODE
        // asks for the same t several times (the corrector's last evaluation,
        // the root function, the output), so the last answer is kept.
        void held_at(double t_s, Vec3& omega_held_B_radps, Vec3& theta_held_B_rad) const;

    private:
        mutable double cached_t_s_ = std::numeric_limits<double>::quiet_NaN();
        mutable Vec3 cached_omega_held_ = Vec3::Zero();
        mutable Vec3 cached_theta_held_ = Vec3::Zero();
    };

private:
    // Integrates from t_s_ to t_b_s with the current target held, sampling
    // for `sink`; false when the pitch root stopped it.
    bool integrate_to(double t_b_s, SampleSink* sink, StepResult& result);
    // The full state at t_s from CVODE's vector (12 states, or the 6 rigid-
    // body states plus the closed-form motors), range-checked.
    [[nodiscard]] State clean(const double* x, double t_s) const;
    void begin_segment(double t0_s);
    // The segment's held parts at t_s: omega_held, and theta_held with the
    // angle split (zero without it).
    struct Held {
        Vec3 omega_B_radps = Vec3::Zero();
        Vec3 theta_B_rad = Vec3::Zero();
    };
    [[nodiscard]] Held held(double t_s) const;
    void add_counters(StepResult& result);
    MultirotorModel model_;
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
    bool split_angles_ = false;      // kContinuous with SolverOptions::split_angles
    bool rebase_held_rate_ = true;  // the next segment starts omega_held (and theta_held) at 0 (after a ReInit)
    SolverStats counted_;            // CVODE's counters already added (they run on since the last ReInit)
};

}  // namespace hilbench::plant
