#include "hilbench/controller/mixer.hpp"

namespace hilbench::controller {
namespace {
constexpr Scalar kSqrt3 = Scalar(1.7320508075688772);
Scalar abs_(Scalar x) { return x < Scalar(0) ? -x : x; }
Scalar min_(Scalar a, Scalar b) { return a < b ? a : b; }
Scalar max_abs(const Scalar* v, int n) {
    Scalar m = 0;
    for (int i = 0; i < n; ++i) m = abs_(v[i]) > m ? abs_(v[i]) : m;
    return m;
}
Scalar sqrt_(Scalar x) {
    // Newton's iteration: the core links no libm on the firmware's hot path,
    // and this runs at configuration only.
    if (!(x > Scalar(0))) return 0;
    Scalar r = x > Scalar(1) ? x : Scalar(1);
    for (int i = 0; i < 60; ++i) r = Scalar(0.5) * (r + x / r);
    return r;
}

// Solves A X = R for X in place of R (A: 4 x 4, R: 4 x n) by Gauss-Jordan
// with partial pivoting; false when A is singular to working precision.
bool solve4(Scalar A[4][4], Scalar R[4][kMaxMotors], int n) {
    Scalar big = 0;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) big = abs_(A[r][c]) > big ? abs_(A[r][c]) : big;
    }
    const Scalar tol = big * Scalar(1e-6);
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r) {
            if (abs_(A[r][c]) > abs_(A[piv][c])) piv = r;
        }
        if (!(abs_(A[piv][c]) > tol)) return false;
        if (piv != c) {
            for (int k = 0; k < 4; ++k) {
                const Scalar t = A[c][k];
                A[c][k] = A[piv][k];
                A[piv][k] = t;
            }
            for (int k = 0; k < n; ++k) {
                const Scalar t = R[c][k];
                R[c][k] = R[piv][k];
                R[piv][k] = t;
            }
        }
        const Scalar inv = Scalar(1) / A[c][c];
        for (int k = 0; k < 4; ++k) A[c][k] *= inv;
        for (int k = 0; k < n; ++k) R[c][k] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            const Scalar f = A[r][c];
            if (f == Scalar(0)) continue;
            for (int k = 0; k < 4; ++k) A[r][k] -= f * A[c][k];
            for (int k = 0; k < n; ++k) R[r][k] -= f * R[c][k];
        }
    }
    return true;
}
}  // namespace

bool Mixer::set_model(const MixerModel& m) {
    m_ = m;
    paper_ = m.allocation == Allocation::kPaperHexacopter;
    if (paper_) {
        // The hex_plus frame of eq. (1): rotor i at azimuth 180 + 60 (i - 1)
        // deg, odd rotors counter-clockwise (+d). The columns are those of
        // eq. (5) with the pairs written out.
        static constexpr Scalar kCos[6] = {-1, Scalar(-0.5), Scalar(0.5), 1, Scalar(0.5), Scalar(-0.5)};
        static constexpr Scalar kSinOverSqrt3[6] = {0, Scalar(-0.5), Scalar(-0.5), 0, Scalar(0.5), Scalar(0.5)};
        m_.rotor_count = 6;
        for (int i = 0; i < 6; ++i) {
            m_.rotor[i].x_m = m.arm_length_m * kCos[i];
            m_.rotor[i].y_m = m.arm_length_m * kSqrt3 * kSinOverSqrt3[i];
            m_.rotor[i].yaw_per_thrust_m = i % 2 == 0 ? m.yaw_moment_arm_m : -m.yaw_moment_arm_m;
        }
    }
    n_ = m_.rotor_count;
    valid_ = n_ >= kMinMotors && n_ <= kMaxMotors;
    if (!valid_) n_ = n_ < kMinMotors ? 0 : kMaxMotors;
    for (int i = 0; i < kMaxMotors; ++i) {
        const bool used = i < n_;
        B_[0][i] = used ? Scalar(1) : Scalar(0);
        B_[1][i] = used ? -m_.rotor[i].y_m : Scalar(0);
        B_[2][i] = used ? m_.rotor[i].x_m : Scalar(0);
        B_[3][i] = used ? m_.rotor[i].yaw_per_thrust_m : Scalar(0);
        for (int a = 0; a < 3; ++a) P_[i][a] = 0;
    }
    if (paper_) {
        // Constraint 2 in the paper's constants, rounded as they always were.
        row_l1_[0] = Scalar(2) * kSqrt3 * m.arm_length_m;
        row_l1_[1] = Scalar(4) * m.arm_length_m;
        row_l1_[2] = Scalar(6) * m.yaw_moment_arm_m;
    } else {
        for (int a = 0; a < 3; ++a) {
            row_l1_[a] = 0;
            for (int i = 0; i < n_; ++i) row_l1_[a] += abs_(B_[a + 1][i]);
        }
    }
    if (!valid_) return false;
    // P = the torque columns of B^+ = B^T (B B^T)^-1. Each row of B is first
    // scaled to unit norm (D B, D diagonal): (D B)^+ = B^+ D^-1 for B of
    // full row rank, and the scaled rows keep B B^T well conditioned in
    // float, where thrust (1 per N) and yaw (d per N) differ by 10^2.
    Scalar s[4];
    Scalar Bs[4][kMaxMotors];
    for (int r = 0; r < 4; ++r) {
        Scalar ss = 0;
        for (int i = 0; i < n_; ++i) ss += B_[r][i] * B_[r][i];
        s[r] = sqrt_(ss);
        if (!(s[r] > Scalar(0))) {
            valid_ = false;
            return false;
        }
        for (int i = 0; i < kMaxMotors; ++i) Bs[r][i] = i < n_ ? B_[r][i] / s[r] : Scalar(0);
    }
    Scalar A[4][4];
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            Scalar sum = 0;
            for (int i = 0; i < n_; ++i) sum += Bs[r][i] * Bs[c][i];
            A[r][c] = sum;
        }
    }
    // X = (Bs Bs^T)^-1 Bs, so Bs^+ = X^T and B^+ = X^T D: column r of B^+ is
    // row r of X over s_r.
    Scalar X[4][kMaxMotors];
    for (int r = 0; r < 4; ++r) {
        for (int i = 0; i < kMaxMotors; ++i) X[r][i] = Bs[r][i];
    }
    if (!solve4(A, X, n_)) {
        valid_ = false;
        return false;
    }
    for (int i = 0; i < n_; ++i) {
        for (int a = 0; a < 3; ++a) P_[i][a] = X[a + 1][i] / s[a + 1];
    }
    return true;
}

void Mixer::torque_from_u_bar(const Scalar* u, Scalar tau[3]) const {
    if (paper_) {
        const Scalar l = m_.arm_length_m;
        const Scalar d = m_.yaw_moment_arm_m;
        // Eq. (5).
        tau[0] = kSqrt3 * l * (u[1] + u[2]);
        tau[1] = -Scalar(2) * l * u[0] - l * u[1] + l * u[2];
        tau[2] = Scalar(2) * d * (u[0] - u[1] + u[2]);
        return;
    }
    for (int a = 0; a < 3; ++a) {
        Scalar t = 0;
        for (int i = 0; i < n_; ++i) t += B_[a + 1][i] * u[i];
        tau[a] = t;
    }
}

void Mixer::u_bar_from_torque(const Scalar tau[3], Scalar* u) const {
    if (paper_) {
        // Eq. (6), solved in closed form: with A = tau_x/(sqrt(3) l) = u2 + u3,
        // B = tau_y / l = -2 u1 - u2 + u3 and C = tau_z/(2 d) = u1 - u2 + u3,
        // D = (B + 2C)/3 = u3 - u2, so u3 = (A + D)/2, u2 = (A - D)/2, u1 = C - D.
        const Scalar A = tau[0] / (kSqrt3 * m_.arm_length_m);
        const Scalar B = tau[1] / m_.arm_length_m;
        const Scalar C = tau[2] / (Scalar(2) * m_.yaw_moment_arm_m);
        const Scalar D = (B + Scalar(2) * C) / Scalar(3);
        u[2] = (A + D) / Scalar(2);
        u[1] = (A - D) / Scalar(2);
        u[0] = C - D;
        return;
    }
    for (int i = 0; i < n_; ++i) u[i] = P_[i][0] * tau[0] + P_[i][1] * tau[1] + P_[i][2] * tau[2];
}

void Mixer::torque_limits(Scalar u_lim, Scalar tau_max[3]) const {
    for (int a = 0; a < 3; ++a) tau_max[a] = row_l1_[a] * u_lim;
}

MixResult Mixer::mix(const Scalar tau_request[3], Scalar throttle) const {
    MixResult r;
    r.motor_count = n_;
    if (!valid_) {
        for (int i = 0; i < n_; ++i) r.motor[i] = m_.esc_min;
        return r;
    }
    const Scalar base = clamp(throttle, m_.esc_min, m_.esc_max);
    const Scalar headroom = min_(base - m_.esc_min, m_.esc_max - base) * m_.thrust_per_esc_N;
    const Scalar u_lim = min_(m_.u_max_N, headroom);
    r.u_lim_N = u_lim;

    // 2. axis limits (a NaN request is treated as zero torque).
    Scalar tau_max[3];
    torque_limits(u_lim, tau_max);
    Scalar tau[3];
    for (int k = 0; k < 3; ++k) {
        const Scalar t = is_finite(tau_request[k]) ? tau_request[k] : Scalar(0);
        tau[k] = clamp(t, -tau_max[k], tau_max[k]);
    }

    // 3. combined box: give up yaw first, then scale roll/pitch.
    const int nv = variables();
    Scalar u[kMaxMotors];
    u_bar_from_torque(tau, u);
    if (max_abs(u, nv) > u_lim) {
        const Scalar tau_rp[3] = {tau[0], tau[1], 0};
        const Scalar tau_y[3] = {0, 0, tau[2]};
        Scalar u_rp[kMaxMotors];
        Scalar u_y[kMaxMotors];
        u_bar_from_torque(tau_rp, u_rp);
        u_bar_from_torque(tau_y, u_y);
        const Scalar m_rp = max_abs(u_rp, nv);
        if (m_rp > u_lim) {
            const Scalar s = u_lim / m_rp;
            for (int i = 0; i < nv; ++i) {
                u[i] = u_rp[i] * s;
            }
        } else {
            Scalar alpha = 1;
            for (int i = 0; i < nv; ++i) {
                if (u_y[i] > Scalar(0)) {
                    alpha = min_(alpha, (u_lim - u_rp[i]) / u_y[i]);
                } else if (u_y[i] < Scalar(0)) {
                    alpha = min_(alpha, (-u_lim - u_rp[i]) / u_y[i]);
                }
            }
            alpha = clamp(alpha, Scalar(0), Scalar(1));
            for (int i = 0; i < nv; ++i) {
                u[i] = u_rp[i] + alpha * u_y[i];
            }
        }
    }
    // Round-off guard: the box holds exactly.
    for (int i = 0; i < nv; ++i) u[i] = clamp(u[i], -u_lim, u_lim);
    torque_from_u_bar(u, r.tau_Nm);

    // 4. the pair constraint (paper) and the ESC range.
    const Scalar k = m_.thrust_per_esc_N;
    if (paper_) {
        for (int i = 0; i < 3; ++i) {
            r.u_bar_N[i] = u[i];
            r.u_bar_N[i + 3] = -u[i];
            r.motor[i] = clamp(base + u[i] / k, m_.esc_min, m_.esc_max);
            r.motor[i + 3] = clamp(base - u[i] / k, m_.esc_min, m_.esc_max);
        }
    } else {
        for (int i = 0; i < n_; ++i) {
            r.u_bar_N[i] = u[i];
            r.motor[i] = clamp(base + u[i] / k, m_.esc_min, m_.esc_max);
        }
    }
    for (int a = 0; a < 3; ++a) {
        const Scalar want = is_finite(tau_request[a]) ? tau_request[a] : Scalar(0);
        const Scalar diff = want - r.tau_Nm[a];
        const Scalar tol = Scalar(1e-6) * (abs_(want) + Scalar(1e-3));
        r.saturation[a] = diff > tol ? 1 : (diff < -tol ? -1 : 0);
    }
    return r;
}

}  // namespace hilbench::controller
