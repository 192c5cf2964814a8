#include "hilbench/controller/autotune.hpp"

#include <cmath>

namespace hilbench::controller {
namespace {
constexpr Scalar kPi = Scalar(3.14159265358979323846);
}

PidTuning tune_from_ipd(const IpdModel& m, Scalar beta) {
    const Scalar kc_hat = Scalar(1) / (Scalar(0.5080) * beta + Scalar(0.6208));
    const Scalar ti_hat = Scalar(1.9885) * beta + Scalar(1.2235);
    const Scalar td_hat = Scalar(1) / (Scalar(1.0043) * beta + Scalar(1.8194));
    PidTuning t;
    t.Kc = kc_hat / (m.delay_s * m.Kp);
    t.tauI_s = ti_hat * m.delay_s;
    t.tauD_s = td_hat * m.delay_s;
    return t;
}

Complex open_loop_from_closed(const Complex& T, Scalar Kt) {
    // G = T / (Kt (1 - T))
    const Scalar a = Scalar(1) - T.re;
    const Scalar b = -T.im;
    const Scalar den = Kt * (a * a + b * b);
    return Complex{(T.re * a + T.im * b) / den, (T.im * a - T.re * b) / den};
}

IpdModel ipd_from_response(const Complex& G, Scalar w) {
    IpdModel m;
    m.Kp = w * std::sqrt(G.re * G.re + G.im * G.im);
    // j G = (-Im G, Re G); for G = Kp e^{-jwd}/(jw), arg(jG) = -w d.
    Scalar phase = std::atan2(G.re, -G.im);
    if (phase > Scalar(0)) {
        phase -= Scalar(2) * kPi;  // delays are positive: w d in (0, 2 pi)
    }
    m.delay_s = -phase / w;
    return m;
}

namespace {
Scalar loop_gain(const IpdModel& m, const PidTuning& pid, Scalar w) {
    const Scalar im = w * pid.tauD_s - Scalar(1) / (w * pid.tauI_s);
    return pid.Kc * m.Kp * std::sqrt(Scalar(1) + im * im) / w;
}
}  // namespace

LoopMargin phase_margin(const IpdModel& m, const PidTuning& pid) {
    LoopMargin r;
    if (!(pid.Kc > Scalar(0) && pid.tauI_s > Scalar(0) && pid.tauD_s >= Scalar(0) && m.Kp > Scalar(0) &&
          m.delay_s >= Scalar(0))) {
        return r;
    }
    // The first downward crossing on a log grid (40 points a decade), then
    // bisection in log w.
    Scalar lo = Scalar(1e-3);
    for (int k = 1; k <= 280; ++k) {
        const Scalar hi = Scalar(1e-3) * std::pow(Scalar(10), Scalar(k) / Scalar(40));
        if (loop_gain(m, pid, lo) >= Scalar(1) && loop_gain(m, pid, hi) < Scalar(1)) {
            Scalar a = lo, b = hi;
            for (int i = 0; i < 60; ++i) {
                const Scalar mid = std::sqrt(a * b);
                (loop_gain(m, pid, mid) >= Scalar(1) ? a : b) = mid;
            }
            const Scalar w = std::sqrt(a * b);
            // arg C = atan(w tauD - 1/(w tauI)); arg G = -pi/2 - w d.
            const Scalar arg = std::atan(w * pid.tauD_s - Scalar(1) / (w * pid.tauI_s)) - kPi / Scalar(2) - w * m.delay_s;
            r.found = true;
            r.crossover_radps = w;
            r.phase_margin_deg = (kPi + arg) * Scalar(180) / kPi;
            return r;
        }
        lo = hi;
    }
    return r;
}

void RelayAutotuner::configure(const RelayConfig& c) {
    cfg_ = c;
    reset();
}

void RelayAutotuner::reset() {
    state_ = AutotuneState::kRunning;
    result_ = AutotuneResult{};
    relay_ = 1;
    n_ = 0;
    switch_count_ = 0;
}

Scalar RelayAutotuner::update(Scalar y) {
    if (state_ != AutotuneState::kRunning) {
        return 0;
    }
    // Relay with hysteresis on y.
    if (relay_ > 0 && y > cfg_.hysteresis_rad) {
        relay_ = -1;
    } else if (relay_ < 0 && y < -cfg_.hysteresis_rad) {
        relay_ = 1;
        // A rising switch marks the start of a period.
        for (int i = 7; i > 0; --i) {
            switches_[i] = switches_[i - 1];
        }
        switches_[0] = n_;
        ++switch_count_;
    }
    const Scalar r = relay_ * cfg_.amplitude_rad;
    y_[n_ % kMaxSamples] = y;
    r_[n_ % kMaxSamples] = r;
    ++n_;
    if (switch_count_ >= cfg_.periods_required + 1) {
        const long p1 = switches_[0] - switches_[1];
        const long p2 = switches_[1] - switches_[2];
        const Scalar diff = static_cast<Scalar>(p1 > p2 ? p1 - p2 : p2 - p1);
        if (switches_[0] - switches_[2] >= kMaxSamples) {
            state_ = AutotuneState::kFailed;  // period too long for the buffer
        } else if (diff <= cfg_.period_tolerance * static_cast<Scalar>(p1)) {
            analyse();
        }
    }
    if (static_cast<Scalar>(n_) * cfg_.dt_s > cfg_.max_duration_s && state_ == AutotuneState::kRunning) {
        state_ = AutotuneState::kFailed;
    }
    return cfg_.Kt * (r - y);
}

void RelayAutotuner::analyse() {
    // Two whole periods, from the third-last to the last rising switch.
    const long start = switches_[2];
    const long end = switches_[0];
    const long N = end - start;
    const Scalar w = Scalar(2) * Scalar(2) * kPi / (static_cast<Scalar>(N) * cfg_.dt_s);
    Complex Y;
    Complex R;
    for (long k = start; k < end; ++k) {
        const Scalar t = static_cast<Scalar>(k - start) * cfg_.dt_s;
        const Scalar c = std::cos(w * t);
        const Scalar s = std::sin(w * t);
        const Scalar yk = y_[k % kMaxSamples];
        const Scalar rk = r_[k % kMaxSamples];
        Y.re += yk * c;
        Y.im -= yk * s;
        R.re += rk * c;
        R.im -= rk * s;
    }
    const Scalar den = R.re * R.re + R.im * R.im;
    if (!(den > Scalar(0))) {
        state_ = AutotuneState::kFailed;
        return;
    }
    result_.T = Complex{(Y.re * R.re + Y.im * R.im) / den, (Y.im * R.re - Y.re * R.im) / den};
    result_.G = open_loop_from_closed(result_.T, cfg_.Kt);
    result_.omega_radps = w;
    result_.period_s = static_cast<Scalar>(N) * cfg_.dt_s / Scalar(2);
    result_.model = ipd_from_response(result_.G, w);
    // The relay and the plant meet through this controller's zero-order hold,
    // which delays a sampled loop by half a sample on average; the model
    // describes the continuous process, so that half sample is removed.
    result_.model.delay_s -= cfg_.dt_s / Scalar(2);
    if (!(result_.model.Kp > Scalar(0)) || !(result_.model.delay_s > Scalar(0))) {
        state_ = AutotuneState::kFailed;
        return;
    }
    result_.gains = tune_from_ipd(result_.model, cfg_.beta);
    state_ = AutotuneState::kDone;
}

}  // namespace hilbench::controller
