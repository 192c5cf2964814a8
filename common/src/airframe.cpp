#include "hilbench/common/airframe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hilbench::airframe {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Placement {
    double azimuth_rad;
    int spin;
    int level;  // 0: in the plane, -1: upper (z = -h/2), +1: lower (z = +h/2)
};

// PX4's quadrotor X order: front right, rear left, front left, rear right.
constexpr Placement kQuadX[4] = {
    {45 * kDeg, 1, 0}, {225 * kDeg, 1, 0}, {315 * kDeg, -1, 0}, {135 * kDeg, -1, 0}};
// PX4's quadrotor + order: right, left, front, rear.
constexpr Placement kQuadPlus[4] = {{90 * kDeg, 1, 0}, {270 * kDeg, 1, 0}, {0, -1, 0}, {180 * kDeg, -1, 0}};

int ring(double first_azimuth_rad, int n, Placement* out) {
    // Rounded as the paper's hexacopter always was (rotor i at pi + (i pi)/3
    // for hex_plus): (i pi 2)/6 is (i pi)/3 to the last bit, since doubling
    // is exact.
    for (int i = 0; i < n; ++i) {
        out[i] = {first_azimuth_rad + static_cast<double>(i) * std::numbers::pi * 2.0 / n, i % 2 == 0 ? 1 : -1, 0};
    }
    return n;
}

int placements(Frame f, Placement* out) {
    switch (f) {
        case Frame::kHexPlus: return ring(std::numbers::pi, 6, out);
        case Frame::kHexX: return ring(210 * kDeg, 6, out);
        case Frame::kOctoX: return ring(202.5 * kDeg, 8, out);
        case Frame::kQuadX: std::copy(std::begin(kQuadX), std::end(kQuadX), out); return 4;
        case Frame::kQuadPlus: std::copy(std::begin(kQuadPlus), std::end(kQuadPlus), out); return 4;
        case Frame::kOctoCoaxX8:
            for (int i = 0; i < 4; ++i) {
                out[i] = {kQuadX[i].azimuth_rad, kQuadX[i].spin, -1};
                out[i + 4] = {kQuadX[i].azimuth_rad, -kQuadX[i].spin, 1};
            }
            return 8;
        case Frame::kY6: {
            const double az[3] = {60 * kDeg, 180 * kDeg, 300 * kDeg};
            for (int i = 0; i < 3; ++i) {
                out[i] = {az[i], 1, -1};
                out[i + 3] = {az[i], -1, 1};
            }
            return 6;
        }
    }
    return 0;
}

// Rank of the rows of m (rows x cols, at most 4 x kMaxRotors) by Gaussian
// elimination with partial pivoting; each row is first scaled to a largest
// entry of 1, so that the tolerance means the same for thrust (N) and
// torque (N*m) rows.
int rank(double m[4][kMaxRotors], int rows, int cols) {
    constexpr double kTol = 1e-9;
    for (int r = 0; r < rows; ++r) {
        double big = 0;
        for (int c = 0; c < cols; ++c) big = std::max(big, std::abs(m[r][c]));
        for (int c = 0; c < cols && big > 0; ++c) m[r][c] /= big;
    }
    int rk = 0;
    for (int c = 0; c < cols && rk < rows; ++c) {
        int piv = rk;
        for (int r = rk + 1; r < rows; ++r) {
            if (std::abs(m[r][c]) > std::abs(m[piv][c])) piv = r;
        }
        if (std::abs(m[piv][c]) <= kTol) continue;
        std::swap(m[piv], m[rk]);
        for (int r = rk + 1; r < rows; ++r) {
            const double f = m[r][c] / m[rk][c];
            for (int k = c; k < cols; ++k) m[r][k] -= f * m[rk][k];
        }
        ++rk;
    }
    return rk;
}

}  // namespace

int rotor_count(Frame f) {
    Placement p[kMaxRotors];
    return placements(f, p);
}

bool is_coaxial(Frame f) { return f == Frame::kOctoCoaxX8 || f == Frame::kY6; }

Airframe named(Frame f, double arm_length_m, double coax_spacing_m, double kf, double km) {
    Placement p[kMaxRotors];
    Airframe a;
    a.count = placements(f, p);
    for (int i = 0; i < a.count; ++i) {
        Rotor& r = a.rotors[i];
        r.position_B_m[0] = arm_length_m * std::cos(p[i].azimuth_rad);
        r.position_B_m[1] = arm_length_m * std::sin(p[i].azimuth_rad);
        r.position_B_m[2] = 0.5 * coax_spacing_m * p[i].level;
        r.spin = p[i].spin;
        r.thrust_coeff_N_per_radps2 = kf;
        r.torque_coeff_Nm_per_radps2 = km;
    }
    return a;
}

void effectiveness(const Airframe& a, double e[4][kMaxRotors]) {
    for (int i = 0; i < kMaxRotors; ++i) {
        for (int k = 0; k < 4; ++k) e[k][i] = 0;
    }
    for (int i = 0; i < a.count; ++i) {
        const Rotor& r = a.rotors[i];
        const double kf = r.thrust_coeff_N_per_radps2;
        // r x (0, 0, -T) = (-y T, x T, 0), plus the drag torque along z_B.
        e[0][i] = kf;
        e[1][i] = -r.position_B_m[1] * kf;
        e[2][i] = r.position_B_m[0] * kf;
        e[3][i] = r.spin * r.torque_coeff_Nm_per_radps2;
    }
}

std::string check(const Airframe& a, int& bad_rotor) {
    bad_rotor = -1;
    if (a.count < kMinRotors || a.count > kMaxRotors) {
        return "expected " + std::to_string(kMinRotors) + " to " + std::to_string(kMaxRotors) + " rotors, got " +
               std::to_string(a.count);
    }
    for (int j = 1; j < a.count; ++j) {
        for (int i = 0; i < j; ++i) {
            double d2 = 0;
            for (int k = 0; k < 3; ++k) {
                const double d = a.rotors[j].position_B_m[k] - a.rotors[i].position_B_m[k];
                d2 += d * d;
            }
            if (std::sqrt(d2) < kMinRotorSpacing_m) {
                bad_rotor = j;
                return "rotor " + std::to_string(j + 1) + " sits where rotor " + std::to_string(i + 1) +
                       " does: expected every rotor at its own position";
            }
        }
    }
    double e[4][kMaxRotors];
    effectiveness(a, e);
    double m[4][kMaxRotors];
    std::copy(&e[0][0], &e[0][0] + 4 * kMaxRotors, &m[0][0]);
    const int full = rank(m, 4, a.count);
    if (full == 4) return "";
    // An axis is missing when dropping its row leaves the rank as it is:
    // that row is a combination of the others.
    static constexpr const char* kAxis[4] = {"thrust", "roll", "pitch", "yaw"};
    std::string missing;
    bool attitude_missing = false;
    for (int k = 1; k < 4; ++k) {
        int row = 0;
        for (int r = 0; r < 4; ++r) {
            if (r == k) continue;
            std::copy(e[r], e[r] + kMaxRotors, m[row++]);
        }
        if (rank(m, 3, a.count) == full) {
            missing += (missing.empty() ? "" : ", ") + std::string(kAxis[k]);
            attitude_missing = true;
        }
    }
    if (!attitude_missing) missing = kAxis[0];
    return "the rotors cannot produce " + missing + " independently of the other axes (effectiveness rank " +
           std::to_string(full) + " < 4): expected a geometry and spins that set thrust, roll, pitch and yaw "
           "independently";
}

}  // namespace hilbench::airframe
