#pragma once
// Sweeps: one base scenario run over a parameter grid and/or Monte Carlo
// seeds, by N worker processes in parallel, each on its own CAN interface
// (or each on its own in-process bus with --iface virtual).
//
// A sweep file (scenarios/README.md, "Sweeps"):
//   sweep: NAME
//   scenario: BASE.yaml              # relative to the sweep file
//   parameters:                      # the grid: the product of all lists
//     - {name: K1, set: [gains:smc.roll.K1, gains:smc.pitch.K1], values: [0.2, 0.5]}
//   monte_carlo: {runs: 10, first_seed: 1000, seeds: [scenario:disturbances.0.seed]}
// A `set` target names a key path in the base scenario (scenario:...) or in
// its gains file (gains:...); numeric parts index lists. Every generated run
// is written out as its own scenario (and gains) file and validated by the
// same loader as any scenario before anything starts.
#include <atomic>
#include <string>
#include <vector>

namespace hilbench::bench {

struct SweepTarget {
    bool in_gains = false;
    std::vector<std::string> path;  // key path
};

// Where something is in the sweep file (1-based), for messages about the
// runs it generates.
struct FileMark {
    int line = 0, column = 0;
};

struct SweepParameter {
    std::string name;
    std::vector<SweepTarget> set;
    std::vector<double> values;
    std::vector<FileMark> value_marks;  // one per value
};

struct Sweep {
    std::string path;
    std::string name;
    std::string description;
    std::string scenario_path;  // resolved
    std::vector<SweepParameter> parameters;
    int mc_runs = 0;
    long long mc_first_seed = 1;
    std::vector<SweepTarget> mc_seeds;
    FileMark mc_mark;  // the monte_carlo mapping
};

// Throws config::ConfigError (file:line:column, key, expectation).
Sweep load_sweep(const std::string& path);

struct SweepOptions {
    std::string out_dir;
    std::vector<std::string> ifaces{"virtual"};  // one per worker; "virtual" may repeat
    int workers = 1;
    std::string hilbench_exe;  // this program: its `sweep-worker`s, or a `run` per grid point
    // true: one `hilbench sweep-worker` process per worker runs its share of
    // the runs one after another; false: a `hilbench run` process per run
    // (slower, kept for the comparison in `hilbench perf`).
    bool pool = true;
    bool progress = true;
};

// Exit code: 0 every run as expected, 1 a run failed, 2 bad input, 3 infrastructure.
int run_sweep(const Sweep& sw, const SweepOptions& o, const std::atomic<bool>& stop);

// Generates every run's scenario and gains in a scratch folder and loads
// each with the scenario loader; nothing is written anywhere else. Throws
// config::ConfigError located in the sweep file (the value or the
// monte_carlo entry that made the run), quoting the run's own error.
void validate_sweep_runs(const Sweep& sw);

}  // namespace hilbench::bench
