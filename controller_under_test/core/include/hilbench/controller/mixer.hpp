#pragma once
// Control allocation with control-signal constraints (paper eqs. (4)-(6) and
// section 2's torque limits, for any airframe). Plain class: no I/O, clock,
// heap or exceptions.
//
// The airframe reaches the controller as parameters, as an autopilot reads
// PX4's CA_ROTORn_PX/PY and CA_ROTORn_KM: per rotor its hub position in the
// body frame (FRD) and its yaw moment per newton of thrust (the spin's sign
// times k_m/k_f). From them set_model() builds the effectiveness B (rows:
// thrust, roll, pitch, yaw; column i per newton of rotor i's thrust, with
// torque r_i x (0, 0, -T_i) = (-y_i, x_i) T_i) and the allocation P, the
// torque columns of B's pseudo-inverse, so that a torque request tau gives
// thrust deviations u = P tau about the base throttle that leave the total
// thrust as it is (B P = I on the unconstrained set).
//
// The paper's hexacopter (Allocation::kPaperHexacopter, the frame hex_plus)
// is allocated as the paper does it: the pair constraint (4) gives
// u_bar_{i+3} = -u_bar_i and eq. (6) solves for u_bar_1..3 in closed form.
// That is the pseudo-inverse of the same six columns to rounding (the pairs'
// columns are opposite), and keeps every result of the paper's frame to the
// last bit.
//
// ESC command i = base throttle + u_i / thrust_per_esc, in ESC units.
// Constraints, in order:
//  1. per-rotor deviation |u_i| <= u_lim, where u_lim is the configured
//     u_max and also the ESC headroom around the base throttle, so that
//     every rotor stays in range;
//  2. each torque is clamped to what the box |u| <= u_lim allows on that
//     axis alone: u_lim times the sum over rotors of |B_axis,i| (for the
//     paper's hexacopter 2 sqrt(3) l u_lim (x), 4 l u_lim (y), 6 d u_lim
//     (z); the paper prints tau_y^max = -2 l u_max and tau_z^max = 2 d u_max;
//     see docs/controller.md for why these are single-column values);
//  3. if the combination still leaves the box, yaw is given up first, then
//     roll and pitch are scaled together (direction kept);
//  4. every ESC command is clamped to [esc_min, esc_max].
// The achieved torques and a saturation direction per axis are returned;
// both loops use them for anti-windup.
#include "hilbench/controller/scalar.hpp"

namespace hilbench::controller {

// A fixed capacity (the airframe's largest, common/airframe.hpp) keeps the
// firmware free of the heap.
inline constexpr int kMaxMotors = 12;
inline constexpr int kMinMotors = 4;

enum class Allocation : unsigned char {
    kPaperHexacopter = 0,  // eqs. (4)-(6) from arm_length_m and yaw_moment_arm_m; the rotors follow from them
    kPseudoInverse = 1,    // P from the rotors' positions and yaw moments
};

struct MixerRotor {
    Scalar x_m = 0;               // hub position along x_B (forward), m
    Scalar y_m = 0;               // hub position along y_B (right), m
    Scalar yaw_per_thrust_m = 0;  // yaw torque per newton of thrust: +k_m/k_f counter-clockwise seen from above, - clockwise
};

struct MixerModel {
    Allocation allocation = Allocation::kPaperHexacopter;
    int rotor_count = 6;                       // kPseudoInverse: rotors used, [kMinMotors, kMaxMotors]
    MixerRotor rotor[kMaxMotors] = {};         // kPseudoInverse: the airframe
    Scalar arm_length_m = Scalar(0.275);       // kPaperHexacopter: l
    Scalar yaw_moment_arm_m = Scalar(0.0166);  // kPaperHexacopter: d = k_m / k_f of eq. (1)
    Scalar thrust_per_esc_N = Scalar(10.34);   // dT/d(cmd) near hover, N per ESC unit
    Scalar u_max_N = Scalar(3.0);              // per-rotor thrust deviation limit
    Scalar esc_min = Scalar(0);
    Scalar esc_max = Scalar(1);
};

struct MixResult {
    Scalar motor[kMaxMotors] = {};  // ESC units; motor_count of them
    int motor_count = 0;
    Scalar u_bar_N[kMaxMotors] = {};  // per-rotor thrust deviations
    Scalar tau_Nm[3] = {0, 0, 0};     // torques the commands produce (linear model)
    int saturation[3] = {0, 0, 0};    // per axis: +1 limited high, -1 low, 0 free
    Scalar u_lim_N = 0;               // the box used this sample
};

class Mixer {
public:
    // Builds B and P. false (and the mixer commands every rotor to esc_min)
    // when the rotors cannot set thrust, roll, pitch and yaw independently
    // (B of rank < 4) or the count is out of range: the loaders refuse such
    // an airframe first.
    bool set_model(const MixerModel& m);
    [[nodiscard]] const MixerModel& model() const { return m_; }
    [[nodiscard]] int motor_count() const { return n_; }
    MixResult mix(const Scalar tau_request_Nm[3], Scalar throttle) const;

    // The torques of per-rotor thrust deviations u (motor_count of them), and
    // the deviations that produce tau with the total thrust unchanged: for
    // the paper's hexacopter eq. (5) and its inverse (6) on u_bar_1..3 with
    // u_bar_{i+3} = -u_bar_i, else B and P.
    void torque_from_u_bar(const Scalar* u_bar, Scalar tau[3]) const;
    void u_bar_from_torque(const Scalar tau[3], Scalar* u_bar) const;
    // Axis torque limits for a given box (constraint 2).
    void torque_limits(Scalar u_lim, Scalar tau_max[3]) const;
    // The effectiveness per newton (row 0 thrust, 1-3 roll, pitch, yaw) and
    // the allocation (rotor i, axis a), for tests and diagnostics.
    [[nodiscard]] Scalar effectiveness(int row, int rotor) const { return B_[row][rotor]; }
    [[nodiscard]] Scalar allocation(int rotor, int axis) const { return P_[rotor][axis]; }

private:
    // The allocation variables: u_bar_1..3 for the paper's hexacopter, one
    // per rotor otherwise.
    [[nodiscard]] int variables() const { return paper_ ? 3 : n_; }
    MixerModel m_;
    bool paper_ = true;
    bool valid_ = true;
    int n_ = 6;
    Scalar B_[4][kMaxMotors] = {};
    Scalar P_[kMaxMotors][3] = {};
    Scalar row_l1_[3] = {0, 0, 0};  // sum over rotors of |B_axis,i|
};

}  // namespace hilbench::controller
