#pragma once
// Relay autotuner of the outer loop (paper section 3.2, eqs. (19)-(23)).
// Plain class: fixed-size buffers, no I/O, clock, heap or exceptions.
//
// Test set-up (paper Fig. 6): the inner loop runs normally; the outer loop is
// a known proportional gain Kt, p* = Kt (r - y), whose reference r is a relay
// with hysteresis on the output y (amplitude 30 deg, hysteresis 15 deg in the
// paper). Once the oscillation is sustained, the fundamental-frequency
// Fourier coefficients of y and r over whole periods give the closed-loop
// response T(jw1) = Y1 / R1 (eq. 19). Then
//   G(jw1) = T / (Kt (1 - T))                      (eq. 20, see below)
//   Kp = w1 |G(jw1)|,  d = -arg(j G(jw1)) / w1     (eqs. 21-22)
//   Kc = Kc^/(d Kp), tauI = tauI^ d, tauD = tauD^ d with
//   Kc^ = 1/(0.5080 beta + 0.6208), tauI^ = 1.9885 beta + 1.2235,
//   tauD^ = 1/(1.0043 beta + 1.8194)               (eq. 23)
// Eq. (20) is printed as "T = (1/Kt) T/(1 - T)"; solving eq. (19) for G gives
// the form used here. See docs/controller.md for the paper's numbers.
#include "hilbench/controller/scalar.hpp"

namespace hilbench::controller {

struct Complex {
    Scalar re = 0, im = 0;
};

struct IpdModel {
    Scalar Kp = 0;       // integrator gain, dimensionless: (rad/s of angle) per (rad/s of rate reference)
    Scalar delay_s = 0;  // d
};

struct PidTuning {
    Scalar Kc = 0;
    Scalar tauI_s = 0;
    Scalar tauD_s = 0;
};

// Eq. (23). beta > 0 sets the desired closed-loop time constant beta * d.
PidTuning tune_from_ipd(const IpdModel& m, Scalar beta);
// Eq. (20) solved for G.
Complex open_loop_from_closed(const Complex& T, Scalar Kt);
// Eqs. (21)-(22): the integrator-plus-delay model through G(jw).
IpdModel ipd_from_response(const Complex& G, Scalar omega_radps);

// The loop of an ideal PID C(s) = Kc (1 + 1/(tauI s) + tauD s) on
// G(s) = Kp e^(-ds)/s: where |C G| first falls through 1 and how far its
// phase is from -180 deg there. The controller's sampling is not in it
// (a hold adds about dt/2 of delay: 4 ms, 1 deg at 5 rad/s for dt 8 ms).
struct LoopMargin {
    bool found = false;          // false: |C G| does not cross 1 in 1e-3 .. 1e4 rad/s
    Scalar crossover_radps = 0;
    Scalar phase_margin_deg = 0;
};
LoopMargin phase_margin(const IpdModel& m, const PidTuning& pid);

struct RelayConfig {
    Scalar Kt = Scalar(1);                                  // known loop gain, (rad/s)/rad
    Scalar amplitude_rad = Scalar(0.5235987755982988);      // 30 deg
    Scalar hysteresis_rad = Scalar(0.2617993877991494);     // 15 deg
    Scalar dt_s = Scalar(0.008);
    Scalar beta = Scalar(4);
    int periods_required = 4;          // periods to see before analysing
    Scalar period_tolerance = Scalar(0.05);  // last two periods agree within this fraction
    Scalar max_duration_s = Scalar(60);
};

enum class AutotuneState : unsigned char { kRunning, kDone, kFailed };

struct AutotuneResult {
    Complex T;          // closed-loop response at w1
    Complex G;          // open-loop response at w1
    Scalar omega_radps = 0;
    Scalar period_s = 0;
    IpdModel model;
    PidTuning gains;
};

class RelayAutotuner {
public:
    static constexpr int kMaxSamples = 2048;
    void configure(const RelayConfig& c);
    void reset();
    // One sample of the output y (rad). Returns the rate reference p* to send
    // to the inner loop: Kt (r - y) with r the relay output.
    Scalar update(Scalar y);
    [[nodiscard]] AutotuneState state() const { return state_; }
    [[nodiscard]] const AutotuneResult& result() const { return result_; }
    [[nodiscard]] Scalar relay_output() const { return relay_ * cfg_.amplitude_rad; }

private:
    void analyse();
    RelayConfig cfg_;
    AutotuneState state_ = AutotuneState::kRunning;
    AutotuneResult result_;
    int relay_ = 1;
    long n_ = 0;  // samples seen
    long switches_[8] = {};  // sample indices of the last rising switches
    int switch_count_ = 0;
    Scalar y_[kMaxSamples] = {};
    Scalar r_[kMaxSamples] = {};
};

}  // namespace hilbench::controller
