#include "hilbench/plant_model/multirotor.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hilbench::plant {

Mat3 VehicleParameters::inertia_kgm2() const {
    Mat3 J;
    // Inertia tensor with products of inertia entered as the negated
    // off-diagonal integrals (J_xy = -Ixy), the usual rigid-body convention.
    J << Ixx_kgm2, -Ixy_kgm2, -Ixz_kgm2,  //
        -Ixy_kgm2, Iyy_kgm2, -Iyz_kgm2,   //
        -Ixz_kgm2, -Iyz_kgm2, Izz_kgm2;
    return J;
}

airframe::Airframe VehicleParameters::airframe() const {
    if (rotors.count > 0) return rotors;
    return airframe::named(frame, arm_length_m, coax_spacing_m, thrust_coeff_N_per_radps2, torque_coeff_Nm_per_radps2);
}

RotorVec VehicleParameters::hover_speeds_radps() const {
    const airframe::Airframe a = airframe();
    const int n = a.count;
    RotorVec w = RotorVec::Zero();
    if (n <= 0) return w;
    // Equal rotors that balance at equal thrust (sum of r_i = 0 in x and y,
    // sum of spins 0) hover at one speed: sqrt(m g / (n k_f)), the paper's
    // hexacopter's trim, in the one expression it always had.
    bool uniform = true;
    double sx = 0, sy = 0, ss = 0;
    for (int i = 0; i < n; ++i) {
        const auto& r = a.rotors[i];
        uniform = uniform && r.thrust_coeff_N_per_radps2 == a.rotors[0].thrust_coeff_N_per_radps2 &&
                  r.torque_coeff_Nm_per_radps2 == a.rotors[0].torque_coeff_Nm_per_radps2;
        sx += r.position_B_m[0];
        sy += r.position_B_m[1];
        ss += r.spin;
    }
    double reach = 0;
    for (int i = 0; i < n; ++i) reach = std::max(reach, std::hypot(a.rotors[i].position_B_m[0], a.rotors[i].position_B_m[1]));
    constexpr double kBalanced = 1e-12;  // relative to the largest arm
    if (uniform && std::abs(sx) <= kBalanced * reach && std::abs(sy) <= kBalanced * reach && ss == 0) {
        const double w0 = std::sqrt(mass_kg * gravity_mps2 / (static_cast<double>(n) * a.rotors[0].thrust_coeff_N_per_radps2));
        for (int i = 0; i < n; ++i) w(i) = w0;
        return w;
    }
    // Otherwise the least-norm thrusts T with E T = (m g, 0, 0, 0), E the
    // effectiveness per newton of thrust (rows: 1, -y_i, x_i, s_i k_m/k_f):
    // T = E^T (E E^T)^-1 b.
    Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> E(4, n);
    for (int i = 0; i < n; ++i) {
        const auto& r = a.rotors[i];
        E(0, i) = 1.0;
        E(1, i) = -r.position_B_m[1];
        E(2, i) = r.position_B_m[0];
        E(3, i) = r.spin * r.torque_coeff_Nm_per_radps2 / r.thrust_coeff_N_per_radps2;
    }
    const Eigen::Matrix<double, 4, 1> b(mass_kg * gravity_mps2, 0, 0, 0);
    const Eigen::Matrix<double, 4, 1> y = (E * E.transpose()).fullPivLu().solve(b);
    for (int i = 0; i < n; ++i) {
        const double T = E.col(i).dot(y);
        w(i) = T > 0.0 ? std::sqrt(T / a.rotors[i].thrust_coeff_N_per_radps2) : std::numeric_limits<double>::quiet_NaN();
    }
    return w;
}

double VehicleParameters::hover_speed_radps() const {
    const RotorVec w = hover_speeds_radps();
    const int n = rotor_count();
    for (int i = 1; i < n; ++i) {
        if (w(i) != w(0)) return std::numeric_limits<double>::quiet_NaN();
    }
    return w(0);
}

MultirotorModel::MultirotorModel(const VehicleParameters& p)
    : p_(p), airframe_(p.airframe()), n_(airframe_.count), J_(p.inertia_kgm2()), J_inv_(J_.inverse()) {
    for (int i = 0; i < n_; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const auto& r = airframe_.rotors[i];
        position_B_m_[k] = Vec3(r.position_B_m[0], r.position_B_m[1], r.position_B_m[2]);
        spin_sign_[k] = r.spin;
        thrust_coeff_N_per_radps2_[k] = r.thrust_coeff_N_per_radps2;
        torque_coeff_Nm_per_radps2_[k] = r.torque_coeff_Nm_per_radps2;
    }
}

void MultirotorModel::set_payload(const Payload& payload) {
    payload_ = payload;
    // A point mass m at r adds m (|r|^2 I - r r^T) to the inertia about the
    // vehicle CG (parallel-axis theorem).
    const Vec3& r = payload.offset_B_m;
    J_ = p_.inertia_kgm2() + payload.mass_kg * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
    J_inv_ = J_.inverse();
    ++revision_;
}

RotorVec MultirotorModel::apply_esc(const RotorVec& cmd, const RotorVec& previous_applied, double dt_s) const {
    RotorVec out = RotorVec::Zero();
    for (int i = 0; i < n_; ++i) {
        double c = cmd(i);
        if (!std::isfinite(c)) {
            c = p_.esc_cmd_min;  // an ESC treats a garbled command as idle
        }
        c = std::clamp(c, p_.esc_cmd_min, p_.esc_cmd_max);
        if (p_.esc_slew_per_s > 0.0 && dt_s > 0.0) {
            const double max_step = p_.esc_slew_per_s * dt_s;
            c = std::clamp(c, previous_applied(i) - max_step, previous_applied(i) + max_step);
        }
        if (health_.failed[static_cast<std::size_t>(i)]) {
            c = 0.0;
        }
        out(i) = c;
    }
    return out;
}

RotorVec MultirotorModel::target_speed_radps(const RotorVec& applied_cmd) const {
    const double f = p_.thrust_curve_quadratic_fraction;
    // The pack sags with the load it carries: the mean command stands for
    // the current drawn (a resistance in series with the cells).
    double sum = 0.0;
    for (int i = 0; i < n_; ++i) sum += applied_cmd(i);
    const double sag = 1.0 - p_.battery_sag_at_full_cmd * std::clamp(sum / n_, 0.0, 1.0);
    RotorVec t = RotorVec::Zero();
    for (int i = 0; i < n_; ++i) {
        const double u = std::max(applied_cmd(i), 0.0);
        // Thrust ~ w^2, so w/w_max = sqrt(relative thrust); f = 1 gives
        // exactly w = k u, the earlier plant, without a square root's rounding.
        const double rel_speed = f == 1.0 ? u : std::sqrt(std::max((1.0 - f) * u + f * u * u, 0.0));
        t(i) = std::clamp(rel_speed * p_.rotor_speed_per_cmd_radps * sag, 0.0, p_.rotor_speed_limit_radps);
    }
    return t;
}

double MultirotorModel::cmd_for_speed(double w_radps) const {
    const double f = p_.thrust_curve_quadratic_fraction;
    // The inverse of the thrust curve: f u^2 + (1 - f) u - r^2 = 0, u >= 0.
    const auto invert = [f](double r) {
        if (f == 1.0) return r;
        if (f == 0.0) return r * r;
        return (-(1.0 - f) + std::sqrt((1.0 - f) * (1.0 - f) + 4.0 * f * r * r)) / (2.0 * f);
    };
    // With sag the speed depends on the (common) command itself: a fixed
    // point, contracting because the sag is a small fraction.
    double u = invert(w_radps / p_.rotor_speed_per_cmd_radps);
    for (int it = 0; it < 30 && p_.battery_sag_at_full_cmd > 0.0; ++it) {
        u = invert(w_radps / (p_.rotor_speed_per_cmd_radps * (1.0 - p_.battery_sag_at_full_cmd * std::clamp(u, 0.0, 1.0))));
    }
    return u;
}

Vec3 MultirotorModel::rotor_torque_B_Nm(const RotorVec& w) const {
    Vec3 tau = Vec3::Zero();
    for (int i = 0; i < n_; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const double eta = health_.efficiency[k];
        const double w2 = w(i) * w(i);
        const double thrust = eta * thrust_coeff_N_per_radps2_[k] * w2;
        const Vec3& r = position_B_m_[k];
        // r x (0, 0, -T) = (-y T, x T, 0); reaction torque along z_B.
        tau += Vec3(-r.y() * thrust, r.x() * thrust, spin_sign_[k] * eta * torque_coeff_Nm_per_radps2_[k] * w2);
    }
    return tau;
}

Vec3 MultirotorModel::gravity_torque_B_Nm(const Vec3& euler_rad) const {
    if (payload_.mass_kg <= 0.0) {
        return Vec3::Zero();
    }
    // Gravity acts on the payload only (the vehicle's own CG is the origin):
    // g_B = R^T (0, 0, g) for ZYX Euler angles in NED.
    const double g = p_.gravity_mps2;
    const double phi = euler_rad(0);
    const double theta = euler_rad(1);
    const Vec3 g_B(-g * std::sin(theta), g * std::sin(phi) * std::cos(theta), g * std::cos(phi) * std::cos(theta));
    return payload_.offset_B_m.cross(payload_.mass_kg * g_B);
}

Mat3 euler_rate_matrix(const Vec3& e) {
    const double sphi = std::sin(e(0));
    const double cphi = std::cos(e(0));
    const double ttheta = std::tan(e(1));
    const double ctheta = std::cos(e(1));
    Mat3 R;
    R << 1.0, sphi * ttheta, cphi * ttheta,  //
        0.0, cphi, -sphi,                     //
        0.0, sphi / ctheta, cphi / ctheta;
    return R;
}

void MultirotorModel::body_derivative(const double* x, const RotorVec& w, const Vec3& dist, double* xdot) const {
    const Vec3 euler(x[0], x[1], x[2]);
    const Vec3 omega(x[3], x[4], x[5]);
    const Vec3 tau = rotor_torque_B_Nm(w) + gravity_torque_B_Nm(euler) + dist;
    // Euler's equations, J w' = tau - w x (J w); with diagonal J this is
    // exactly eq. (7).
    const Vec3 omega_dot = J_inv_ * (tau - omega.cross(J_ * omega));
    const Vec3 euler_dot = euler_rate_matrix(euler) * omega;
    for (int k = 0; k < 3; ++k) {
        xdot[k] = euler_dot(k);
        xdot[3 + k] = omega_dot(k);
    }
}

void MultirotorModel::body_derivative_split(const double* x, const Vec3& omega_held, double* xdot) const {
    const Vec3 euler(x[0], x[1], x[2]);
    const Vec3 omega = Vec3(x[3], x[4], x[5]) + omega_held;
    // eq. (7) without the held torques, whose integral is omega_held.
    const Vec3 z_dot = J_inv_ * (gravity_torque_B_Nm(euler) - omega.cross(J_ * omega));
    const Vec3 euler_dot = euler_rate_matrix(euler) * omega;
    for (int k = 0; k < 3; ++k) {
        xdot[k] = euler_dot(k);
        xdot[3 + k] = z_dot(k);
    }
}

void MultirotorModel::body_derivative_split_angle(const double* x, const Vec3& omega_held, const Vec3& theta_held,
                                                  double* xdot) const {
    const Vec3 euler = Vec3(x[0], x[1], x[2]) + theta_held;
    const Vec3 omega = Vec3(x[3], x[4], x[5]) + omega_held;
    const Vec3 z_dot = J_inv_ * (gravity_torque_B_Nm(euler) - omega.cross(J_ * omega));
    // W(euler) omega - omega_held = W(euler) z + (W(euler) - I) omega_held:
    // the second form is the one whose kinks are small, the first the one
    // with fewer operations (the rounding is the same order either way).
    const Vec3 xi_dot = euler_rate_matrix(euler) * omega - omega_held;
    for (int k = 0; k < 3; ++k) {
        xdot[k] = xi_dot(k);
        xdot[3 + k] = z_dot(k);
    }
}

Vec3 MultirotorModel::rotor_accel_per_w2(int i) const {
    const auto k = static_cast<std::size_t>(i);
    const double eta = health_.efficiency[k];
    const Vec3& r = position_B_m_[k];
    const double kf = eta * thrust_coeff_N_per_radps2_[k];
    return J_inv_ * Vec3(-r.y() * kf, r.x() * kf, spin_sign_[k] * eta * torque_coeff_Nm_per_radps2_[k]);
}

void MultirotorModel::derivative(const double* x, const RotorVec& target, const Vec3& dist, double* xdot) const {
    RotorVec w = RotorVec::Zero();
    for (int i = 0; i < n_; ++i) {
        w(i) = x[6 + i];
    }
    body_derivative(x, w, dist, xdot);
    // First-order motor lag toward the ESC's target, which the speed limit
    // caps (target_speed_radps clamps it), so w never exceeds the limit.
    // Spin-down may be slower than spin-up (an ESC without active braking):
    // within one held command the speed approaches its target from one side
    // only, so the choice does not switch inside an integration segment.
    for (int i = 0; i < n_; ++i) {
        xdot[6 + i] = (target(i) - w(i)) * lag_rate_per_s(target(i), w(i));
    }
}

Outputs MultirotorModel::outputs(const State& s, const Vec3& dist) const {
    Outputs o;
    for (int i = 0; i < n_; ++i) {
        o.thrust_N(i) = health_.efficiency[static_cast<std::size_t>(i)] * thrust_coeff_N_per_radps2_[static_cast<std::size_t>(i)] *
                        s.rotor_speed_radps(i) * s.rotor_speed_radps(i);
    }
    o.rotor_torque_B_Nm = rotor_torque_B_Nm(s.rotor_speed_radps);
    o.gravity_torque_B_Nm = gravity_torque_B_Nm(s.euler_rad);
    o.total_torque_B_Nm = o.rotor_torque_B_Nm + o.gravity_torque_B_Nm + dist;
    return o;
}

void pack(const State& s, double* x) {
    for (int k = 0; k < 3; ++k) {
        x[k] = s.euler_rad(k);
        x[3 + k] = s.omega_B_radps(k);
    }
    for (int i = 0; i < s.rotor_count; ++i) {
        x[6 + i] = s.rotor_speed_radps(i);
    }
}

State unpack(const double* x, int rotor_count) {
    State s;
    s.rotor_count = rotor_count;
    for (int k = 0; k < 3; ++k) {
        s.euler_rad(k) = x[k];
        s.omega_B_radps(k) = x[3 + k];
    }
    for (int i = 0; i < rotor_count; ++i) {
        s.rotor_speed_radps(i) = x[6 + i];
    }
    return s;
}

double max_attitude_error(const State& a, const State& b) {
    return std::max((a.euler_rad - b.euler_rad).cwiseAbs().maxCoeff(),
                    (a.omega_B_radps - b.omega_B_radps).cwiseAbs().maxCoeff());
}

State hover_state(const VehicleParameters& p) {
    State s;
    s.rotor_count = p.rotor_count();
    s.rotor_speed_radps = p.hover_speeds_radps();
    return s;
}

}  // namespace hilbench::plant
