// Physics of the hexacopter model, checked against invariants and references
// that do not share its code. Each tolerance is named with its reason.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hilbench/plant_model/plant.hpp"

using namespace hilbench::plant;

namespace {

// The default vehicle: the paper's hexacopter.
constexpr int kRotors = 6;


// Eq. (1) of the paper, written out by hand: column i gives the torque per
// unit "u_i" in units of l (rows 1-2) and d (row 3).
constexpr double kS = 0.8660254037844386;  // sqrt(3)/2
constexpr double kPhiL[2][6] = {{0, kS, kS, 0, -kS, -kS}, {-1, -0.5, 0.5, 1, 0.5, -0.5}};
constexpr double kPhiD[6] = {1, -1, 1, -1, 1, -1};

VehicleParameters asymmetric() {
    VehicleParameters p;
    p.Ixx_kgm2 = 0.020;
    p.Iyy_kgm2 = 0.031;
    p.Izz_kgm2 = 0.046;
    return p;
}

RotorVec hover_speeds(const VehicleParameters& p) { return RotorVec::Constant(p.hover_speed_radps()); }

Inputs hold(const VehicleParameters& p, const RotorVec& speeds) {
    Inputs in;
    in.esc_cmd = speeds / p.rotor_speed_per_cmd_radps;
    return in;
}

}  // namespace

TEST(MultirotorModel, RotorPlacementMatchesEquation1) {
    const VehicleParameters p;
    const MultirotorModel g(p);
    ASSERT_EQ(g.rotor_count(), kRotors);
    for (int i = 0; i < kRotors; ++i) {
        const auto& r = g.rotor_position_B_m(i);
        // torque per unit thrust is (-y, x): must equal eq. (1) column * l.
        EXPECT_NEAR(-r.y(), kPhiL[0][i] * p.arm_length_m, 1e-15) << "rotor " << i + 1;
        EXPECT_NEAR(r.x(), kPhiL[1][i] * p.arm_length_m, 1e-15) << "rotor " << i + 1;
        EXPECT_EQ(g.airframe().rotors[i].spin, kPhiD[i]) << "rotor " << i + 1;
        EXPECT_NEAR(r.norm(), p.arm_length_m, 1e-15);
    }
}

TEST(MultirotorModel, HoverWithEqualRotorSpeedsHasZeroAngularAcceleration) {
    const VehicleParameters p;
    MultirotorModel m(p);
    State s;
    s.rotor_speed_radps = hover_speeds(p);
    double x[State::kMaxSize];
    double xd[State::kMaxSize];
    pack(s, x);
    m.derivative(x, s.rotor_speed_radps, Vec3::Zero(), xd);
    // Round-off of six cancelling torques of ~1 N*m each.
    constexpr double kTolRadps2 = 1e-12;
    for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(xd[k], 0.0, kTolRadps2) << "component " << k;
    }
    Plant plant(p);
    plant.reset(s);
    for (int i = 0; i < 125; ++i) {
        ASSERT_EQ(plant.step(0.008, hold(p, s.rotor_speed_radps)).status, StepStatus::kOk);
    }
    EXPECT_LT(plant.state().omega_B_radps.norm(), 1e-12);
    EXPECT_LT(plant.state().euler_rad.norm(), 1e-12);
}

TEST(MultirotorModel, SingleRotorStepGivesGeometricTorque) {
    const VehicleParameters p;
    MultirotorModel m(p);
    const RotorVec w0 = hover_speeds(p);
    const double dw = 50.0;  // rad/s
    for (int i = 0; i < kRotors; ++i) {
        RotorVec w = w0;
        w(i) += dw;
        const Vec3 tau = m.rotor_torque_B_Nm(w);
        const double dT = p.thrust_coeff_N_per_radps2 * ((w0(i) + dw) * (w0(i) + dw) - w0(i) * w0(i));
        const double dQ = p.torque_coeff_Nm_per_radps2 * ((w0(i) + dw) * (w0(i) + dw) - w0(i) * w0(i));
        // Relative round-off on torques that are differences of O(1) terms.
        constexpr double kTolNm = 1e-12;
        EXPECT_NEAR(tau.x(), kPhiL[0][i] * p.arm_length_m * dT, kTolNm) << "rotor " << i + 1;
        EXPECT_NEAR(tau.y(), kPhiL[1][i] * p.arm_length_m * dT, kTolNm) << "rotor " << i + 1;
        EXPECT_NEAR(tau.z(), kPhiD[i] * dQ, kTolNm) << "rotor " << i + 1;
        // And the body responds with that torque through J^-1 (diagonal J).
        State s;
        s.rotor_speed_radps = w;
        double x[State::kMaxSize];
        double xd[State::kMaxSize];
        pack(s, x);
        m.derivative(x, w, Vec3::Zero(), xd);
        EXPECT_NEAR(xd[3], tau.x() / p.Ixx_kgm2, 1e-10);
        EXPECT_NEAR(xd[4], tau.y() / p.Iyy_kgm2, 1e-10);
        EXPECT_NEAR(xd[5], tau.z() / p.Izz_kgm2, 1e-10);
        if (kPhiL[0][i] != 0) {
            EXPECT_EQ(std::signbit(tau.x()), std::signbit(kPhiL[0][i]));
        }
    }
}

TEST(MultirotorModel, SmallSignalTorqueMapIsPhiTimesLinearisationFactor) {
    const VehicleParameters p;
    MultirotorModel m(p);
    const double w0 = p.hover_speed_radps();
    const RotorVec base = RotorVec::Constant(w0);
    const double l = p.arm_length_m;
    const double d = p.yaw_moment_arm_m();  // k_m / k_f
    // dT/dw at hover: the factor between rotor speed deviations and eq. (1)'s u.
    const double factor = 2.0 * p.thrust_coeff_N_per_radps2 * w0;
    const double h = 1e-3;  // rad/s; central difference is exact for quadratics
    for (int i = 0; i < kRotors; ++i) {
        RotorVec up = base;
        RotorVec dn = base;
        up(i) += h;
        dn(i) -= h;
        const Vec3 col = (m.rotor_torque_B_Nm(up) - m.rotor_torque_B_Nm(dn)) / (2 * h);
        const Vec3 phi_col(kPhiL[0][i] * l, kPhiL[1][i] * l, kPhiD[i] * d);
        // Central differences of a quadratic: only round-off remains.
        constexpr double kRelTol = 1e-7;
        EXPECT_NEAR((col - factor * phi_col).norm(), 0.0, kRelTol * factor * l) << "column " << i + 1;
    }
}

TEST(MultirotorModel, TorqueLimitsOfEquation5UnderPairConstraint) {
    // The plant's own torque model (rotor_torque_B_Nm: thrust moments and
    // reaction torques, nothing of eq. 5) over the vertices of the box
    // |u_bar_i| <= u around hover with the pair constraint (4): u_bar_{i+3}
    // = -u_bar_i. The largest torques are the reachable bounds the mixer's
    // torque_limits uses (controller test Mixer.TorqueLimitsAreTheReachableBounds).
    const VehicleParameters p;
    const MultirotorModel m(p);
    const double T0 = p.mass_kg * p.gravity_mps2 / kRotors;  // hover thrust per rotor, N
    const double u = 1.0;                                    // N
    Vec3 best = Vec3::Zero();
    for (int v = 0; v < 8; ++v) {
        const double ub[3] = {(v & 1) ? u : -u, (v & 2) ? u : -u, (v & 4) ? u : -u};
        RotorVec w;
        for (int i = 0; i < 3; ++i) {
            w(i) = std::sqrt((T0 + ub[i]) / p.thrust_coeff_N_per_radps2);
            w(i + 3) = std::sqrt((T0 - ub[i]) / p.thrust_coeff_N_per_radps2);
        }
        best = best.cwiseMax(m.rotor_torque_B_Nm(w));
    }
    const double l = p.arm_length_m, d = p.yaw_moment_arm_m();
    constexpr double kTorqueTol = 1e-12;  // N*m, rounding of sqrt then square
    EXPECT_NEAR(best(0), 2 * std::sqrt(3.0) * l * u, kTorqueTol);  // paper: 2 sqrt(3) l u_max -- agrees
    EXPECT_NEAR(best(1), 4 * l * u, kTorqueTol);                   // paper: -2 l u_max -- the u_bar1 column alone
    EXPECT_NEAR(best(2), 6 * d * u, kTorqueTol);                   // paper: 2 d u_max -- one column only
}

TEST(MultirotorModel, EscSaturationBoundsRotorSpeed) {
    VehicleParameters p;
    Plant plant(p);
    plant.reset(State{});
    Inputs in;
    // Opposite rotors (1,4), (2,5), (3,6) get equal commands, so their
    // torques cancel and the attitude stays level throughout.
    in.esc_cmd << 50.0, 1e9, std::numeric_limits<double>::infinity(), 50.0, 1e9,
        std::numeric_limits<double>::infinity();  // far above esc_cmd_max = 1
    double max_w = 0.0;
    for (int k = 0; k < 250; ++k) {
        ASSERT_EQ(plant.step(0.008, in).status, StepStatus::kOk);
        max_w = std::max(max_w, plant.state().rotor_speed_radps.maxCoeff());
        ASSERT_LE(plant.state().rotor_speed_radps.maxCoeff(), p.rotor_speed_limit_radps);
    }
    // Saturated at esc_cmd_max * speed-per-command (the non-finite one idles).
    EXPECT_NEAR(plant.state().rotor_speed_radps(0), p.esc_cmd_max * p.rotor_speed_per_cmd_radps, 1e-3);
    EXPECT_NEAR(plant.state().rotor_speed_radps(1), p.esc_cmd_max * p.rotor_speed_per_cmd_radps, 1e-3);
    EXPECT_NEAR(plant.state().rotor_speed_radps(2), 0.0, 1e-9);
    EXPECT_LE(max_w, p.rotor_speed_limit_radps);
}

TEST(MultirotorModel, MotorStepReaches63PercentAtTimeConstant) {
    VehicleParameters p;
    p.motor_time_constant_s = 0.04;
    SolverOptions o;
    o.rtol = 1e-10;
    o.atol = 1e-10;
    Plant plant(p, o);
    plant.reset(State{});
    Inputs in;
    in.esc_cmd = RotorVec::Constant(0.5);
    // Advance exactly tau_m in 10 periods of 4 ms.
    for (int k = 0; k < 10; ++k) {
        plant.step(0.004, in);
    }
    const double final_w = 0.5 * p.rotor_speed_per_cmd_radps;
    const double frac = plant.state().rotor_speed_radps(0) / final_w;
    // 1 - e^-1 = 0.6321; tolerance covers integration error at rtol 1e-10.
    constexpr double kTol = 1e-6;
    EXPECT_NEAR(frac, 1.0 - std::exp(-1.0), kTol);
}

TEST(MultirotorModel, SlewLimitBoundsCommandRate) {
    VehicleParameters p;
    p.esc_slew_per_s = 2.0;  // ESC units per second
    MultirotorModel m(p);
    const RotorVec prev = RotorVec::Constant(0.1);
    const RotorVec out = m.apply_esc(RotorVec::Constant(0.9), prev, 0.008);
    EXPECT_NEAR(out(0), 0.1 + 2.0 * 0.008, 1e-15);
}

TEST(MultirotorModel, FailedRotorAndEfficiencyScaleThrust) {
    VehicleParameters p;
    MultirotorModel m(p);
    RotorHealth h;
    h.efficiency[1] = 0.5;
    h.failed[4] = true;
    m.set_health(h);
    const RotorVec applied = m.apply_esc(RotorVec::Constant(0.6), RotorVec::Zero(), 0.008);
    EXPECT_EQ(applied(4), 0.0);
    EXPECT_EQ(applied(1), 0.6);
    State s;
    s.rotor_speed_radps = RotorVec::Constant(400.0);
    const auto o = m.outputs(s, Vec3::Zero());
    EXPECT_NEAR(o.thrust_N(1), 0.5 * o.thrust_N(0), 1e-12);
}

TEST(MultirotorModel, PayloadOffsetShiftsGravityTorqueAndInertia) {
    VehicleParameters p;
    MultirotorModel m(p);
    Payload pl;
    pl.mass_kg = 0.3;
    pl.offset_B_m = Vec3(0.05, 0.0, 0.0);  // 5 cm forward
    m.set_payload(pl);
    // Level: weight along +z_B at x = +0.05 m gives r x F = (0, -x m g, 0):
    // a nose-down (negative pitch) torque.
    const Vec3 tau = m.gravity_torque_B_Nm(Vec3::Zero());
    EXPECT_NEAR(tau.y(), -0.05 * 0.3 * p.gravity_mps2, 1e-12);
    EXPECT_NEAR(tau.x(), 0.0, 1e-15);
    EXPECT_NEAR(m.inertia_kgm2()(1, 1), p.Iyy_kgm2 + 0.3 * 0.05 * 0.05, 1e-15);
    EXPECT_NEAR(m.inertia_kgm2()(2, 2), p.Izz_kgm2 + 0.3 * 0.05 * 0.05, 1e-15);
    EXPECT_NEAR(m.inertia_kgm2()(0, 0), p.Ixx_kgm2, 1e-15);
}

namespace {

// Torque-free spin from omega0 over `periods` 8 ms periods at tight
// tolerances: the largest relative drift of the energy 1/2 w.Jw and of |Jw|.
struct Drift {
    double energy = 0, momentum = 0;
    bool ok = true;  // every period integrated without a singularity stop
};
Drift torque_free_drift(const VehicleParameters& p, const Vec3& omega0, int periods) {
    SolverOptions o;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    o.max_abs_pitch_rad = 89.0 * std::numbers::pi / 180.0;
    Plant plant(p, o);
    State s;
    s.omega_B_radps = omega0;
    s.rotor_speed_radps = hover_speeds(p);  // balanced: zero net rotor torque
    plant.reset(s);
    const Mat3 J = p.inertia_kgm2();
    const double e0 = 0.5 * omega0.dot(J * omega0), h0 = (J * omega0).norm();
    const Inputs in = hold(p, s.rotor_speed_radps);
    Drift d;
    for (int k = 0; k < periods; ++k) {
        const auto r = plant.step(0.008, in);
        d.ok = d.ok && r.status == StepStatus::kOk;
        const Vec3& w = r.state.omega_B_radps;
        d.energy = std::max(d.energy, std::abs(0.5 * w.dot(J * w) / e0 - 1));
        d.momentum = std::max(d.momentum, std::abs((J * w).norm() / h0 - 1));
    }
    return d;
}

}  // namespace

TEST(MultirotorModel, TorqueFreeSpinConservesEnergyAndAngularMomentum) {
    // 60 s, near the stable z (major) axis.
    const Drift d = torque_free_drift(asymmetric(), Vec3(0.4, 0.1, 1.2), 7500);
    ASSERT_TRUE(d.ok);
    // The bound for tight tolerances over 60 s.
    constexpr double kConservationRelTol = 1e-9;
    EXPECT_LT(d.energy, kConservationRelTol);
    EXPECT_LT(d.momentum, kConservationRelTol);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3e / %.3e", d.energy, d.momentum);
    RecordProperty("worst_energy_momentum_rel", buf);
}

TEST(MultirotorModel, QuaternionIntegrationAgreesWithEulerAngles) {
    // Reference: torque-free Euler equations and the quaternion kinematics
    // q' = q (x) (0, w)/2 integrated by a hand-written RK4 at 0.1 ms. It
    // shares no code with the plant (no Euler angles, no CVODE).
    const VehicleParameters p = asymmetric();
    const Mat3 J = p.inertia_kgm2();
    const Mat3 Ji = J.inverse();
    const Vec3 w_init(0.6, -0.3, 0.8);
    const Vec3 e_init(0.1, -0.2, 0.3);
    SolverOptions o;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    Plant plant(p, o);
    State s;
    s.euler_rad = e_init;
    s.omega_B_radps = w_init;
    s.rotor_speed_radps = hover_speeds(p);
    plant.reset(s);
    const Inputs in = hold(p, s.rotor_speed_radps);

    using Q = Eigen::Quaterniond;
    // ZYX Euler -> quaternion (body-to-world).
    Q q = Eigen::AngleAxisd(e_init(2), Vec3::UnitZ()) * Eigen::AngleAxisd(e_init(1), Vec3::UnitY()) *
          Eigen::AngleAxisd(e_init(0), Vec3::UnitX());
    Vec3 w = w_init;
    auto deriv = [&](const Q& qq, const Vec3& ww, Q& dq, Vec3& dw) {
        dw = Ji * (-ww.cross(J * ww));
        const Q wq(0, ww.x(), ww.y(), ww.z());
        const Q prod = qq * wq;
        dq = Q(0.5 * prod.w(), 0.5 * prod.x(), 0.5 * prod.y(), 0.5 * prod.z());
    };
    auto add = [](const Q& a, const Q& b, double h) {
        return Q(a.w() + h * b.w(), a.x() + h * b.x(), a.y() + h * b.y(), a.z() + h * b.z());
    };
    const double h = 1e-4;
    double worst = 0.0;
    for (int period = 0; period < 500; ++period) {  // 4 s
        for (int k = 0; k < 80; ++k) {
            Q k1q, k2q, k3q, k4q;
            Vec3 k1w, k2w, k3w, k4w;
            deriv(q, w, k1q, k1w);
            deriv(add(q, k1q, h / 2), w + h / 2 * k1w, k2q, k2w);
            deriv(add(q, k2q, h / 2), w + h / 2 * k2w, k3q, k3w);
            deriv(add(q, k3q, h), w + h * k3w, k4q, k4w);
            q = Q(q.w() + h / 6 * (k1q.w() + 2 * k2q.w() + 2 * k3q.w() + k4q.w()),
                  q.x() + h / 6 * (k1q.x() + 2 * k2q.x() + 2 * k3q.x() + k4q.x()),
                  q.y() + h / 6 * (k1q.y() + 2 * k2q.y() + 2 * k3q.y() + k4q.y()),
                  q.z() + h / 6 * (k1q.z() + 2 * k2q.z() + 2 * k3q.z() + k4q.z()));
            w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
        }
        const auto r = plant.step(0.008, in);
        ASSERT_EQ(r.status, StepStatus::kOk);
        // Quaternion -> ZYX Euler, by the closed-form expressions.
        const Q qn = q.normalized();
        const double phi = std::atan2(2 * (qn.w() * qn.x() + qn.y() * qn.z()),
                                      1 - 2 * (qn.x() * qn.x() + qn.y() * qn.y()));
        const double theta = std::asin(std::clamp(2 * (qn.w() * qn.y() - qn.z() * qn.x()), -1.0, 1.0));
        const double psi = std::atan2(2 * (qn.w() * qn.z() + qn.x() * qn.y()),
                                      1 - 2 * (qn.y() * qn.y() + qn.z() * qn.z()));
        ASSERT_LT(std::abs(theta), 1.2) << "reference run must stay away from the singularity";
        auto wrap = [](double a) { return std::remainder(a, 2 * std::numbers::pi); };
        worst = std::max({worst, std::abs(wrap(r.state.euler_rad(0) - phi)),
                          std::abs(wrap(r.state.euler_rad(1) - theta)), std::abs(wrap(r.state.euler_rad(2) - psi))});
    }
    constexpr double kAgreementRad = 1e-8;  // the bound
    EXPECT_LT(worst, kAgreementRad);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", worst);
    RecordProperty("worst_angle_error_rad", buf);
}

namespace {

VehicleParameters full_tensor() {
    VehicleParameters p = asymmetric();
    p.Ixy_kgm2 = 0.002;
    p.Ixz_kgm2 = -0.001;
    p.Iyz_kgm2 = 0.0015;
    return p;
}

}  // namespace

TEST(MultirotorModel, FullInertiaTensorMatchesEulersEquationsInPrincipalAxes) {
    // Independent reference: diagonalise J = V L V^T (V a rotation), write
    // Euler's equations in the principal frame, where they are three scalar
    // equations, and rotate the result back.
    const VehicleParameters p = full_tensor();
    const MultirotorModel m(p);
    const Mat3 J = p.inertia_kgm2();
    ASSERT_NE(J(0, 1), 0.0);
    Eigen::SelfAdjointEigenSolver<Mat3> es(J);
    Mat3 V = es.eigenvectors();
    if (V.determinant() < 0) V.col(0) = -V.col(0);
    const Vec3 L = es.eigenvalues();
    const Vec3 w(0.7, -0.4, 1.1);
    const Vec3 tau_dist(0.05, -0.02, 0.01);
    State s;
    s.omega_B_radps = w;
    s.rotor_speed_radps = hover_speeds(p);  // balanced rotors: the torque is the disturbance alone
    double x[State::kMaxSize], xd[State::kMaxSize];
    pack(s, x);
    m.derivative(x, s.rotor_speed_radps, tau_dist, xd);
    const Vec3 tau = tau_dist + m.rotor_torque_B_Nm(s.rotor_speed_radps);
    const Vec3 wp = V.transpose() * w, tp = V.transpose() * tau;
    const Vec3 wdot_p((tp(0) - (L(2) - L(1)) * wp(1) * wp(2)) / L(0), (tp(1) - (L(0) - L(2)) * wp(2) * wp(0)) / L(1),
                      (tp(2) - (L(1) - L(0)) * wp(0) * wp(1)) / L(2));
    const Vec3 ref = V * wdot_p;
    constexpr double kRhsTol = 1e-10;  // rad/s^2: rounding of an eigendecomposition
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(xd[3 + k], ref(k), kRhsTol) << "axis " << k;
}

TEST(MultirotorModel, FullInertiaTensorConservesEnergyAndMomentumTorqueFree) {
    const Drift d = torque_free_drift(full_tensor(), Vec3(0.3, 0.2, 1.0), 2500);  // 20 s
    ASSERT_TRUE(d.ok);
    constexpr double kConservationRelTol = 1e-9;
    EXPECT_LT(d.energy, kConservationRelTol);
    EXPECT_LT(d.momentum, kConservationRelTol);
}
