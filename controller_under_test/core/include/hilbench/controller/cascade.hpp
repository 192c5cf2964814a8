#pragma once
// The two attitude controllers under test, sharing the mixer and its
// constraints (paper Fig. 2):
//  - SmcDobPidController: outer velocity-form PID on roll and pitch giving
//    p*, q*; inner SMC with disturbance observer on p, q, r (the proposal);
//  - CascadePidController: outer and inner PIDs (the "traditional cascade
//    PID" baseline of Table 2).
// Yaw has an inner loop only: r* comes from the setpoint.
// Plain classes: setters plus update(measurement, setpoint) -> command.
#include "hilbench/controller/mixer.hpp"
#include "hilbench/controller/pid.hpp"
#include "hilbench/controller/smc_dob.hpp"

namespace hilbench::controller {

// The controller's own model of the vehicle, kept apart from the plant's true
// parameters so that model mismatch can be tested.
struct VehicleModel {
    Scalar Ixx_kgm2 = Scalar(0.0227);
    Scalar Iyy_kgm2 = Scalar(0.0227);
    Scalar Izz_kgm2 = Scalar(0.0443);
    MixerModel mixer;
};

struct Measurement {
    Scalar roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
    Scalar p_radps = 0, q_radps = 0, r_radps = 0;
};

struct Setpoint {
    Scalar roll_rad = 0, pitch_rad = 0;  // limited to +-attitude_ref_limit_rad
    Scalar yaw_rate_radps = 0;
    Scalar throttle = 0;  // base collective command, ESC units
};

struct Command {
    Scalar motor[kMaxMotors] = {};          // ESC units, always within [esc_min, esc_max]
    int motor_count = 0;                    // the airframe's rotors (the mixer model's)
    Scalar rate_ref_radps[3] = {0, 0, 0};   // p*, q*, r* given to the inner loop
    Scalar tau_request_Nm[3] = {0, 0, 0};   // inner-loop outputs
    Scalar tau_applied_Nm[3] = {0, 0, 0};   // after the mixer's constraints
    Scalar d_hat_Nm[3] = {0, 0, 0};         // disturbance estimates (SMC-DOB only)
    bool saturated = false;
};

struct CommonConfig {
    Scalar dt_s = Scalar(0.008);                        // paper: 8 ms
    Scalar attitude_ref_limit_rad = Scalar(0.2617993877991494);  // +-15 deg (paper section 4.3)
    Scalar rate_ref_limit_radps = Scalar(3.0);          // outer-loop output limit
    VehicleModel model;
};

struct SmcDobPidConfig {
    CommonConfig common;
    SmcDobGains roll{Scalar(0.5), Scalar(0.2), Scalar(0), DobVariant::kConsistent};
    SmcDobGains pitch{Scalar(0.5), Scalar(0.2), Scalar(0), DobVariant::kConsistent};
    SmcDobGains yaw{Scalar(2.44), Scalar(0.92), Scalar(0), DobVariant::kConsistent};
    // Outer PID, paper values Kc = 3.61, tauI = 0.2 s, tauD = 0.0019 s.
    PidGains outer{Scalar(3.61), Scalar(0.2), Scalar(0.0019), Scalar(10), Scalar(-3), Scalar(3)};
};

struct CascadePidConfig {
    CommonConfig common;
    // Table 2, traditional PID: inner Kc 0.11, tauI 0.65 s, tauD 0.009 s;
    // outer Kc 1.9, tauI 0.7037 s, tauD 0.0526 s. Yaw uses the inner gains.
    PidGains inner{Scalar(0.11), Scalar(0.65), Scalar(0.009), Scalar(10), Scalar(-10), Scalar(10)};
    PidGains yaw{Scalar(0.11), Scalar(0.65), Scalar(0.009), Scalar(10), Scalar(-10), Scalar(10)};
    PidGains outer{Scalar(1.9), Scalar(0.7037), Scalar(0.0526), Scalar(10), Scalar(-3), Scalar(3)};
};

// The inner loop of the proposal: SMC with a disturbance observer on p, q
// and r (eqs. 8-18), b = 1/I from the controller's vehicle model.
class SmcDobInnerLoop {
public:
    using Config = SmcDobPidConfig;
    void configure(const Config& c);
    void reset(const Measurement& m);
    // Torque requests (and disturbance estimates) for out.rate_ref_radps.
    void update(const Scalar (&rates_radps)[3], const int (&sat)[3], Command& out);
    // The observer sees what the plant got: the mixer's applied torques.
    void applied(const Command& out);

private:
    SmcDob axis_[3];
};

// The baseline's inner loop: a velocity-form PID per body rate.
class PidInnerLoop {
public:
    using Config = CascadePidConfig;
    void configure(const Config& c);
    void reset(const Measurement& m);
    void update(const Scalar (&rates_radps)[3], const int (&sat)[3], Command& out);
    void applied(const Command&) {}

private:
    VelocityPid axis_[3];
};

// The cascade of Fig. 2 over an inner loop: the outer velocity-form PID on
// roll and pitch gives p*, q*; the inner loop turns p*, q*, r* into torque
// requests; the mixer applies them within its constraints.
template <class InnerLoop>
class CascadeController {
public:
    using Config = typename InnerLoop::Config;
    void configure(const Config& c);
    void reset(const Measurement& m);
    Command update(const Measurement& m, const Setpoint& sp);
    // As update(), with the roll outer loop replaced by a given rate
    // reference (the relay autotuner's output, section 3.2).
    Command update_with_roll_rate_ref(const Measurement& m, const Setpoint& sp, Scalar p_ref_radps);
    // The inner loop alone on given p*, q*, r* (rate mode; paper Figs. 3-5).
    // sp.roll_rad, pitch_rad and yaw_rate_radps are ignored; sp.throttle is used.
    Command update_with_rate_ref(const Measurement& m, const Setpoint& sp, const Scalar (&rate_ref_radps)[3]);
    [[nodiscard]] const Config& config() const { return c_; }

private:
    Command step(const Measurement& m, const Setpoint& sp, const Scalar* rate_override, int n_override);
    Config c_;
    VelocityPid outer_[2];
    InnerLoop inner_;
    Mixer mixer_;
    int sat_[3] = {0, 0, 0};
};

extern template class CascadeController<SmcDobInnerLoop>;
extern template class CascadeController<PidInnerLoop>;
using SmcDobPidController = CascadeController<SmcDobInnerLoop>;
using CascadePidController = CascadeController<PidInnerLoop>;

}  // namespace hilbench::controller
