#pragma once
// `hilbench calibrate`: fits vehicle parameters (the sensor path's and the
// motor lag's) so that the relay test of a scenario (control:
// relay_autotune) identifies a target open-loop response G(jw1) at a target
// oscillation period (paper section 4.2: G = -0.1029 - 0.3324i, period
// 2.26 s). Each evaluation is a whole lockstep run of the scenario in
// process with the candidate vehicle; the identified model G(s) = Kp
// e^(-ds)/s (eqs. 21-22) gives G(jw) at the run's own w = 2 pi / period.
// The cost is |G - G_target|^2 / |G_target|^2 + (period / period_target -
// 1)^2. The search is deterministic: a coarse grid over the box, then a
// pattern search with halving steps from its best point. The result is the
// scenario's vehicle file with the fitted values, and the fit's residuals in
// a comment.
#include <atomic>
#include <complex>
#include <string>
#include <vector>

namespace hilbench::bench {

struct FitParameter {
    std::string key;  // a numeric vehicle-file key
    double lo = 0, hi = 0;
};

struct CalibrateOptions {
    std::string scenario;               // a relay_autotune scenario; its vehicle is the base
    std::string base_vehicle;           // instead of the scenario's vehicle, when given
    std::complex<double> target_G{-0.1029, -0.3324};
    double target_period_s = 2.26;
    std::vector<FitParameter> params;   // empty: default_fit_parameters()
    int grid_points = 4;                // per parameter, coarse grid
    int max_evaluations = 120;
    // Relay runs per evaluation, with the scenario's sensors.seed, seed + 1,
    // ...: the vibration phases differ, and G, Kp, d and the period are their
    // means (a smoother objective than one run's; issue #14 found one run's
    // d moves by +-25 % for a few per cent of a parameter).
    int seeds = 1;
    std::string out_vehicle;            // the vehicle file to write
    std::string work_dir;               // scratch: one run directory per evaluation, and calibration.json
    bool progress = true;
};

// attitude_estimator_lag_s [0, 0.15] s, gyro_lpf_cutoff_hz [8, 80] Hz,
// motor_time_constant_s [0.02, 0.08] s.
std::vector<FitParameter> default_fit_parameters();

// Parses "key=lo:hi".
bool parse_fit_parameter(const std::string& text, FitParameter& out, std::string& error);

// Exit codes: 0 written, 1 no candidate completed the relay test, 2 bad
// input, 3 infrastructure.
int run_calibrate(const CalibrateOptions& o, const std::atomic<bool>& stop);

}  // namespace hilbench::bench
