#pragma once
// A sweep file as loaded: its parameter grid and Monte Carlo seeds, as data
// (the loader is sweep_file.hpp, the expansion into runs bench/src/sweep_plan.hpp,
// the engine sweep.hpp).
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

// slurm: the sweep file's defaults for --engine slurm (an option given on
// the command line wins). Empty or 0: not set.
struct SweepSlurm {
    std::string partition, time_limit, licenses;
    int cpus_per_task = 0;
    long chunk_size = 0;
    std::vector<std::string> sbatch_args;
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
    SweepSlurm slurm;
};

}  // namespace hilbench::bench
