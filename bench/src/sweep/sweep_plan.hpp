#pragma once
// A sweep's runs, expanded from its grid and Monte Carlo seeds: pure (no
// files, no processes), so the expansion is unit-tested on its own.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "hilbench/bench/sweep_spec.hpp"

namespace hilbench::bench {

// Walks a key path; numeric parts index sequences. False when the path does
// not name a scalar.
bool walk(YAML::Node root, const std::vector<std::string>& path, YAML::Node& out);
// "gains:smc.roll.K1" / "scenario:sensors.seed".
std::string target_text(const SweepTarget& t);
// %.10g: a value as a sweep file would write it.
std::string sweep_number(double v);

struct PlannedRun {
    int index = 0;
    std::vector<double> values;  // one per parameter, in the sweep's order
    long long seed = -1;         // Monte Carlo base seed; -1 without Monte Carlo
    YAML::Node scenario;         // the base scenario with this run's values set
    YAML::Node gains;            // the base gains file with this run's values set
};

// The number of runs: the grid's points times max(1, Monte Carlo runs).
long long planned_runs(const Sweep& sw);
// Grid points vary the first parameter fastest; each grid point runs
// max(1, mc_runs) times with seeds first_seed, first_seed + 1, ... Target j
// of the seeds gets seed + 1000003 j (distinct streams).
// Run index's parameter values and Monte Carlo base seed (-1 without),
// without building its inputs.
void plan_point(const Sweep& sw, long long index, std::vector<double>& values, long long& seed);
// Run index alone, inputs and all (a chunk builds only its own runs; no
// list of every run is ever held).
PlannedRun plan_run(const Sweep& sw, const YAML::Node& base_scenario, const YAML::Node& base_gains, long long index);

}  // namespace hilbench::bench
