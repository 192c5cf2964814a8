#pragma once
// The multirotor attitude plant: state, inputs, outputs and parameters, all
// declared here in one place (paper section 2, eqs. (1) and (7), for any
// airframe of common/airframe.hpp).
//
// Frames. Body frame B is FRD: x forward, y right, z down; the world frame is
// NED. Attitude is ZYX Euler angles (psi yaw, theta pitch, phi roll), so the
// kinematics are the paper's R_BPY matrix. omega_B = (p, q, r) is the body
// angular velocity in B.
//
// Rotors. The airframe (VehicleParameters::airframe(): a named frame or an
// explicit list, 4 to 12 rotors) places rotor i at r_i in B with spin s_i.
// Each rotor's thrust T_i acts along -z_B, so its torque is r_i x (0, 0,
// -T_i) = (-y_i T_i, x_i T_i, 0), plus s_i Q_i about z_B. For the default
// frame, hex_plus, rotor i (1..6) sits at azimuth 180 deg + 60 deg * (i - 1)
// from +x towards +y, at distance l: the placement the columns of eq. (1)
// imply in FRD, with rotors 1, 3, 5 counter-clockwise (+Q_i) and 2, 4, 6
// clockwise (-Q_i), the alternating signs of eq. (1)'s third row.
//
// Rotor vectors have room for airframe::kMaxRotors; the entries past the
// airframe's count are never read (the model's outputs leave them zero).
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <string>

#include "hilbench/common/airframe.hpp"

namespace hilbench::plant {

inline constexpr int kMaxRotors = airframe::kMaxRotors;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using RotorVec = Eigen::Matrix<double, kMaxRotors, 1>;

// Vehicle parameters. Every field: unit in the name, default = the F550-class
// vehicle of plant_model/vehicles/f550.yaml, valid range in vehicle.cpp.
struct VehicleParameters {
    std::string name = "F550-class hexacopter";
    double mass_kg = 1.8;                 // take-off mass: sets the hover thrust (no translation)
    // The airframe: a named frame at arm_length_m (coax_spacing_m between a
    // coaxial pair's rotors), or an explicit rotor list (rotors.count > 0),
    // whose per-rotor k_f and k_m default to the vehicle's below.
    airframe::Frame frame = airframe::Frame::kHexPlus;
    double arm_length_m = 0.275;          // l: CG to rotor axis (named frames)
    double coax_spacing_m = 0.0;          // vertical distance of a coaxial pair's rotors, m (coaxial frames)
    airframe::Airframe rotors{};          // explicit rotors; count 0: the named frame
    double Ixx_kgm2 = 0.0227;             // inertia about x_B
    double Iyy_kgm2 = 0.0227;             // inertia about y_B
    double Izz_kgm2 = 0.0443;             // inertia about z_B
    double Ixy_kgm2 = 0.0;                // products of inertia (full tensor option)
    double Ixz_kgm2 = 0.0;
    double Iyz_kgm2 = 0.0;
    double thrust_coeff_N_per_radps2 = 1.42e-5;      // k_f: T_i = k_f * w_i^2
    double torque_coeff_Nm_per_radps2 = 2.36e-7;     // k_m: Q_i = k_m * w_i^2
    double motor_time_constant_s = 0.04;             // tau_m, first-order motor lag (spin-up; also spin-down unless set below)
    double esc_cmd_min = 0.0;                        // ESC command range, ESC units
    double esc_cmd_max = 1.0;                        //   (dimensionless throttle fraction)
    double esc_slew_per_s = 0.0;                     // max |d cmd/dt|, ESC units/s; 0 = off
    double rotor_speed_per_cmd_radps = 800.0;        // target speed = this * cmd (linear ESC)
    double rotor_speed_limit_radps = 820.0;          // hard rotor speed limit
    double gravity_mps2 = 9.80665;

    // Motor and ESC. Each default gives the simplest plant (a symmetric
    // lag, no delay, rotor speed linear in the command, a stiff battery);
    // vehicle files set measured or sourced values (docs/plant_model.md).
    double motor_time_constant_down_s = 0.0;  // spin-down lag, s; 0 = motor_time_constant_s
    double esc_delay_s = 0.0;                 // command received to ESC output, s; shorter than the control period
    // f of relative thrust = (1 - f) u + f u^2 for command u in [0, 1] (the
    // form of PX4's THR_MDL_FAC). 1: rotor speed linear in u (thrust ~ u^2).
    double thrust_curve_quadratic_fraction = 1.0;
    double battery_sag_at_full_cmd = 0.0;  // fraction of rotor speed lost at mean command 1 (pack resistance); 0 = none

    // Sensor path: what the flight controller hands the attitude
    // controller. imu_rate_hz = 0 turns the whole path off: the controller
    // then sees the state at the control instant.
    double imu_rate_hz = 0.0;                  // IMU sample rate, Hz
    double gyro_lpf_cutoff_hz = 0.0;           // gyro low-pass (Butterworth) cutoff, Hz; 0 = none
    int gyro_lpf_order = 2;                    // 1 or 2
    double attitude_lpf_cutoff_hz = 0.0;       // attitude low-pass (Butterworth) cutoff, Hz; 0 = none
    int attitude_lpf_order = 1;                // 1 or 2
    // First-order lag on the attitude the controller sees, s; 0 = none. A
    // lumped stand-in for every lag of the outer (angle) path that the model
    // does not have as a part of its own: the estimator's, and whatever of
    // the airframe (frame flexing, aerodynamic damping, the pilot's attitude
    // source) slows the angle's response. Not an estimator delay: a flight
    // controller's EKF plus its gyro filter is 5-15 ms (docs/plant_model.md).
    double attitude_path_lag_s = 0.0;
    int sensor_delay_samples = 0;              // IMU samples between a sample and its frame (transport)
    double vibration_gyro_radps = 0.0;         // rotor-synchronous gyro vibration per rotor at hover speed, rad/s
    double vibration_ripple_radps_per_cmd = 0.0;  // added per rotor per ESC unit of mean |d cmd| per period, rad/s

    // The environment the vehicle was calibrated in: the roll and pitch
    // torque standard deviation of its turbulence, N*m; 0 = not stated. A
    // scenario's dryden disturbance with `sigma_Nm: vehicle` flies it.
    double turbulence_sigma_Nm = 0.0;

    [[nodiscard]] Mat3 inertia_kgm2() const;
    // Drag-to-thrust ratio d = k_m / k_f of eq. (1), in metres.
    [[nodiscard]] double yaw_moment_arm_m() const { return torque_coeff_Nm_per_radps2 / thrust_coeff_N_per_radps2; }
    // The rotors: the explicit list, or the named frame built from
    // arm_length_m, coax_spacing_m, k_f and k_m.
    [[nodiscard]] airframe::Airframe airframe() const;
    [[nodiscard]] int rotor_count() const { return airframe().count; }
    // The trimmed hover: rotor speeds whose thrusts lift mass_kg with zero
    // torque about every axis (the least-norm thrusts; for rotors that
    // balance at equal thrust, every rotor at sqrt(m g / (n k_f))). Entries
    // past the rotor count are 0; a geometry that needs a negative thrust to
    // balance gives NaN there (the vehicle loader refuses it).
    [[nodiscard]] RotorVec hover_speeds_radps() const;
    // The common hover speed of a vehicle whose rotors balance at equal
    // thrust (NaN for one that does not): the mean of hover_speeds_radps().
    [[nodiscard]] double hover_speed_radps() const;
};

// Per-rotor fault injection.
struct RotorHealth {
    RotorHealth() { efficiency.fill(1.0); }
    std::array<double, kMaxRotors> efficiency{};  // thrust and torque factor, [0, 1]
    std::array<bool, kMaxRotors> failed{};        // ESC output forced to zero
};

// A payload: point mass at an offset from the vehicle CG (body frame).
struct Payload {
    double mass_kg = 0.0;
    Vec3 offset_B_m = Vec3::Zero();
};

// Plant state x = (phi, theta, psi, p, q, r, w_1..w_n).
struct State {
    Vec3 euler_rad = Vec3::Zero();    // (phi, theta, psi)
    Vec3 omega_B_radps = Vec3::Zero();  // (p, q, r)
    RotorVec rotor_speed_radps = RotorVec::Zero();
    int rotor_count = 6;                // n: the entries of rotor_speed_radps that are rotors
    static constexpr int kMaxSize = 6 + kMaxRotors;
    [[nodiscard]] int size() const { return 6 + rotor_count; }
};

// Level, at rest, every rotor at p's trimmed hover speed: where the bench
// and the tests start a flight.
[[nodiscard]] State hover_state(const VehicleParameters& p);

// Inputs held constant over one control period (zero-order hold).
struct Inputs {
    RotorVec esc_cmd = RotorVec::Zero();          // ESC units, as received
    Vec3 disturbance_torque_B_Nm = Vec3::Zero();  // external torque in B
};

// Forces the plant computes from its state (outputs).
struct Outputs {
    RotorVec thrust_N = RotorVec::Zero();
    Vec3 rotor_torque_B_Nm = Vec3::Zero();    // sum over rotors, incl. efficiency
    Vec3 gravity_torque_B_Nm = Vec3::Zero();  // from the payload's CG offset
    Vec3 total_torque_B_Nm = Vec3::Zero();    // rotor + gravity + disturbance
};

// The continuous-time model: derivative of the state for given (held)
// rotor targets, torques and payload. Pure function of its arguments.
class MultirotorModel {
public:
    explicit MultirotorModel(const VehicleParameters& p);

    void set_payload(const Payload& payload);
    void set_health(const RotorHealth& health) {
        health_ = health;
        ++revision_;
    }
    // Counts set_payload and set_health calls: a jump in the dynamics that an
    // integrator running across periods must restart at.
    [[nodiscard]] unsigned revision() const { return revision_; }
    [[nodiscard]] const RotorHealth& health() const { return health_; }
    [[nodiscard]] const VehicleParameters& params() const { return p_; }
    [[nodiscard]] const airframe::Airframe& airframe() const { return airframe_; }
    [[nodiscard]] int rotor_count() const { return n_; }
    [[nodiscard]] const Vec3& rotor_position_B_m(int i) const { return position_B_m_[static_cast<std::size_t>(i)]; }
    [[nodiscard]] const Mat3& inertia_kgm2() const { return J_; }

    // ESC stage, steps 1-2: clip to [min, max], then the optional slew limit
    // against the previously applied command over dt_s. Failed rotors give 0.
    [[nodiscard]] RotorVec apply_esc(const RotorVec& cmd, const RotorVec& previous_applied, double dt_s) const;
    // Step 3 target: rotor speed the motor lag drives toward (thrust curve,
    // battery sag, then the speed limit).
    [[nodiscard]] RotorVec target_speed_radps(const RotorVec& applied_cmd) const;
    // Command that holds rotor speed w in steady state, without sag (the
    // inverse of the thrust curve): the hover command.
    [[nodiscard]] double cmd_for_speed(double w_radps) const;

    // x' = f(x). Layout of x as in State.
    void derivative(const double* x, const RotorVec& target_speed_radps, const Vec3& disturbance_B_Nm,
                    double* xdot) const;
    // The rigid-body part alone: (euler, omega_B)' for given rotor speeds,
    // x and xdot of 6 entries (the motor lag solved elsewhere).
    void body_derivative(const double* x, const RotorVec& rotor_speed_radps, const Vec3& disturbance_B_Nm,
                         double* xdot) const;
    // The same in the variables of the continuous integration: x = (euler,
    // z) with omega_B = z + omega_held_B, where omega_held_B is the body rate
    // that the held input torques (rotors and disturbance) have built up,
    // which the plant integrates in closed form; xdot = (euler', z'), and z'
    // has only the torques that depend on the state (gyroscopic, payload
    // weight), so it is continuous where the inputs step.
    void body_derivative_split(const double* x, const Vec3& omega_held_B_radps, double* xdot) const;
    // The same with the Euler angles split too: x = (xi, z) with euler =
    // xi + theta_held, theta_held = int omega_held dt (also in closed form),
    // so xi' = W(euler) omega_B - omega_held_B. The kink the held rate has
    // where a motor target steps reaches xi' only through (W(euler) - I),
    // which is of the order of the tilt, instead of with factor one.
    void body_derivative_split_angle(const double* x, const Vec3& omega_held_B_radps, const Vec3& theta_held_rad,
                                     double* xdot) const;
    [[nodiscard]] const Mat3& inertia_inv_per_kgm2() const { return J_inv_; }
    // J^-1 times rotor i's body torque per unit w_i^2 (thrust moment and
    // reaction torque, with its efficiency), 1/(kg m^2) * N m/(rad/s)^2.
    [[nodiscard]] Vec3 rotor_accel_per_w2(int i) const;
    // 1 / tau of the lag for a rotor at w heading to target (spin-up or
    // spin-down side), 1/s.
    [[nodiscard]] double lag_rate_per_s(double target_radps, double w_radps) const {
        const double inv_up = 1.0 / p_.motor_time_constant_s;
        return target_radps - w_radps >= 0.0 || !(p_.motor_time_constant_down_s > 0.0)
                   ? inv_up
                   : 1.0 / p_.motor_time_constant_down_s;
    }
    [[nodiscard]] Outputs outputs(const State& s, const Vec3& disturbance_B_Nm) const;

    // Body torque from rotor speeds alone (thrust moments + reaction torques).
    [[nodiscard]] Vec3 rotor_torque_B_Nm(const RotorVec& rotor_speed_radps) const;
    // Torque of the payload's weight about the vehicle CG at this attitude.
    [[nodiscard]] Vec3 gravity_torque_B_Nm(const Vec3& euler_rad) const;

private:
    VehicleParameters p_;
    airframe::Airframe airframe_;
    int n_;
    std::array<Vec3, kMaxRotors> position_B_m_{};
    std::array<double, kMaxRotors> spin_sign_{};             // +1: drag torque +z_B
    std::array<double, kMaxRotors> thrust_coeff_N_per_radps2_{};
    std::array<double, kMaxRotors> torque_coeff_Nm_per_radps2_{};
    RotorHealth health_;
    Payload payload_;
    Mat3 J_;
    Mat3 J_inv_;
    unsigned revision_ = 0;
};

// Euler-angle rates from body rates: the paper's R_BPY matrix.
Mat3 euler_rate_matrix(const Vec3& euler_rad);

// x holds s.size() entries; unpack reads 6 + rotor_count.
void pack(const State& s, double* x);
State unpack(const double* x, int rotor_count);

// Largest absolute difference in any Euler angle (rad) or body rate (rad/s)
// between two states: the accuracy measure of the plant's tests and benchmark.
double max_attitude_error(const State& a, const State& b);

}  // namespace hilbench::plant
