#pragma once
// The airframe as data: where each rotor sits and which way it spins. The
// plant builds its forces from it and the controller its effectiveness
// matrix (as an autopilot reads CA_ROTORn_PX/PY/PZ and CA_ROTORn_KM), so the
// two sides are described by one table and cannot place a rotor differently.
//
// Frame: body frame B is FRD (x forward, y right, z down). A rotor's thrust
// acts along -z_B. spin = +1 for a rotor turning counter-clockwise seen from
// above: its drag torque on the body is +z_B (it yaws the body clockwise
// seen from above, positive yaw in NED); spin = -1 for clockwise.
//
// Named frames. Azimuth is measured from +x_B towards +y_B (clockwise seen
// from above), rotors are numbered from 1:
//   hex_plus      the paper's Fig. 1 layout and eq. (1)'s columns: rotor k at
//                 180 deg + 60 deg (k - 1), a rotor fore and aft, odd rotors
//                 counter-clockwise (the motor pairs (1, 4), (2, 5), (3, 6)
//                 of eq. (4) sit opposite each other). The default.
//   hex_x         hex_plus turned by 30 deg: rotor k at 210 deg + 60 deg (k - 1),
//                 rotors left and right, none on the x axis.
//   quad_x        PX4's quadrotor X order (the Gazebo iris): 1 front right and
//                 2 rear left counter-clockwise, 3 front left and 4 rear right
//                 clockwise, at 45 deg off the axes.
//   quad_plus     PX4's quadrotor + order: 1 right, 2 left counter-clockwise,
//                 3 front, 4 rear clockwise.
//   octo_x        rotor k at 202.5 deg + 45 deg (k - 1), odd rotors
//                 counter-clockwise.
//   octo_coax_x8  quad_x's four arms, each with an upper rotor (1-4, quad_x's
//                 spins, at z = -coax_spacing/2) and a lower one (5-8, the
//                 opposite spin, at z = +coax_spacing/2).
//   y6            three arms at 60 deg (front right), 180 deg (aft) and 300 deg
//                 (front left); upper rotors 1-3 counter-clockwise at
//                 z = -coax_spacing/2, lower rotors 4-6 clockwise below them.
#include <cstddef>
#include <string>

#include "hilbench/common/enum_table.hpp"

namespace hilbench::airframe {

// A fixed capacity keeps the controller's firmware free of the heap.
inline constexpr int kMinRotors = 4;
inline constexpr int kMaxRotors = 12;

enum class Frame : unsigned char { kHexPlus, kHexX, kQuadX, kQuadPlus, kOctoX, kOctoCoaxX8, kY6 };

inline constexpr EnumName<Frame> kFrameNames[] = {
    {Frame::kHexPlus, "hex_plus"}, {Frame::kHexX, "hex_x"},     {Frame::kQuadX, "quad_x"},
    {Frame::kQuadPlus, "quad_plus"}, {Frame::kOctoX, "octo_x"}, {Frame::kOctoCoaxX8, "octo_coax_x8"},
    {Frame::kY6, "y6"},
};

struct Rotor {
    double position_B_m[3] = {0, 0, 0};       // rotor hub in B (FRD), m
    int spin = 1;                              // +1 counter-clockwise seen from above, -1 clockwise
    double thrust_coeff_N_per_radps2 = 0;     // k_f of this rotor: T = k_f w^2
    double torque_coeff_Nm_per_radps2 = 0;    // k_m of this rotor: Q = k_m w^2
};

struct Airframe {
    int count = 0;
    Rotor rotors[kMaxRotors]{};
};

// Rotor count of a named frame.
int rotor_count(Frame f);
// Whether the frame stacks rotors coaxially (coax_spacing_m matters).
bool is_coaxial(Frame f);

// The named frame's rotors at arm length arm_length_m (hub distance from the
// CG in the x-y plane) and, for coaxial frames, coax_spacing_m between the
// upper and lower rotor of an arm; every rotor gets k_f and k_m.
Airframe named(Frame f, double arm_length_m, double coax_spacing_m, double thrust_coeff_N_per_radps2,
               double torque_coeff_Nm_per_radps2);

// The 4 x n effectiveness of the rotors' squared speeds: rows total thrust
// (N), roll, pitch and yaw torque (N*m), per (rad/s)^2 of rotor i. Row k,
// column i at e[k][i].
void effectiveness(const Airframe& a, double e[4][kMaxRotors]);

// Why the airframe cannot fly attitude, or "" if it can:
//  - a rotor count outside [kMinRotors, kMaxRotors];
//  - two rotors closer than kMinRotorSpacing_m (the same position twice);
//  - an effectiveness matrix of rank < 4, naming the axes that cannot be
//    produced independently of the others (e.g. "yaw" when every rotor
//    spins the same way: yaw and thrust are then one row).
// bad_rotor is set to the 0-based index of a rotor the message is about
// (the second of a duplicate pair), else -1.
inline constexpr double kMinRotorSpacing_m = 1e-3;
std::string check(const Airframe& a, int& bad_rotor);

}  // namespace hilbench::airframe
