#pragma once
// The closed-loop HIL runner: plant_model on this side, the controller on
// the other side of a CAN transport, in lockstep.
#include <atomic>
#include <string>

#include "hilbench/bench/run_options.hpp"
#include "hilbench/bench/run_result.hpp"
#include "hilbench/bench/scenario.hpp"

namespace hilbench::bench {

// A scenario with a statistics block is flown once per seed (statistical.hpp);
// exit 1 then also for an undecided check.
RunResult run_scenario(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop);

// Prints the verdict table (from the run's summary.json in out_dir) and
// where the outputs are.
void print_verdict(const Scenario& s, const std::string& out_dir, const std::string& iface, const RunResult& r);

}  // namespace hilbench::bench
