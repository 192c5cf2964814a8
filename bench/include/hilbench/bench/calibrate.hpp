#pragma once
// `hilbench calibrate`: fits vehicle-file keys so that a scenario, flown in
// process over many seeds, reproduces a measured target, and reports what
// the target actually pins.
//
// Two targets:
//  - relay: the scenario's relay test (control: relay_autotune) identifies
//    G(s) = Kp e^(-ds)/s (eqs. 19-22); the target is G(jw1) and the
//    oscillation period (paper section 4.2: G = -0.1029 - 0.3324i, period
//    2.26 s). Observed per seed: Re G, Im G, period.
//  - mse: the scenario's attitude MSE over its metrics window (eq. 24), for
//    example Table 1's PID MSE (21.42 deg^2). Observed per seed: the MSE.
//
// Every candidate is flown over `seeds` seeds (each seed key of the
// scenario, dryden disturbances in order and then sensors.seed, gets
// first_seed + k + 1000003 j: the convention of a sweep's monte_carlo block,
// so that a sweep with first_seed outside the fit's seeds flies unseen
// seeds). The cost is chi^2 = sum over the observed components of
// ((mean - target) / SE)^2, with SE the seed noise of a candidate's mean
// (the median over the grid's candidates of sd / sqrt(seeds)). The search
// is deterministic: a full grid over the box, a pattern search with halving
// steps from its best point, then a profile: each parameter at scan points
// across its range, the others minimised for each. A parameter's pinned
// interval is the extent of every evaluated candidate that fits as well as
// the best within the seed noise: its chi^2 exceeds the best's by less than
// max(3.84, 2 sqrt(SE^2 + SE_best^2)), with SE the jackknife standard error
// of a candidate's chi^2 over its seeds (3.84: the 95 % profile-likelihood
// threshold of one parameter, what is left when the best meets the target
// exactly; the SE term: when it cannot, the cost itself is noisy). An
// interval that reaches both ends of the range is "not identified": the
// target cannot tell its values apart.
//
// The work folder keeps calibration.json (every candidate, its per-seed
// observations, the profile), and per candidate its vehicle file and each
// run's summary.json; a run that gave no observation keeps all its outputs
// and the candidate's console.txt says why.
#include <atomic>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace hilbench::bench {

struct FitParameter {
    std::string key;  // a numeric vehicle-file key
    double lo = 0, hi = 0;
};

struct CalibrateOptions {
    std::string scenario;               // the experiment; its vehicle is the base
    std::string base_vehicle;           // instead of the scenario's vehicle, when given
    std::complex<double> target_G{-0.1029, -0.3324};
    double target_period_s = 2.26;
    double target_mse_deg2 = 0.0;       // > 0: an MSE target instead of the relay test's
    std::vector<FitParameter> params;   // empty: default_fit_parameters()
    int grid_points = 0;                // per parameter; 0: 9 for one parameter, 6 for two, 4 for more
    int scan_points = 11;               // per parameter, the profile after the search
    int max_evaluations = 400;          // candidates at most (grid, search and scan)
    int seeds = 16;                     // runs per candidate, at least 2 (the seed noise needs them)
    std::uint64_t first_seed = 1;
    std::string out_vehicle;            // the vehicle file to write
    bool force = false;                 // replace an existing out_vehicle
    std::string name;                   // the written vehicle's name; empty: the base's
    std::string command_line;           // as typed, for the written file's comment
    std::string provenance;             // instead of command_line there: how to regenerate the fit
    std::string work_dir;               // scratch: one folder per candidate, and calibration.json
    bool progress = true;
};

// attitude_path_lag_s [0, 0.15] s: the one quantity the relay test pins
// (docs/paper_reproduction.md).
std::vector<FitParameter> default_fit_parameters();

// Parses "key=lo:hi".
bool parse_fit_parameter(const std::string& text, FitParameter& out, std::string& error);

// Exit codes: 0 written, 1 no candidate completed every seed (or stopped),
// 2 bad input (nothing run, nothing written), 3 infrastructure.
int run_calibrate(const CalibrateOptions& o, const std::atomic<bool>& stop);

}  // namespace hilbench::bench
