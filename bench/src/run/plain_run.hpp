#pragma once
// One flight of a scenario with every output (its statistics block, if
// any, ignored): what run_scenario does for a plain scenario, and what a
// statistical run does for each run it keeps.
#include <atomic>

#include "hilbench/bench/run_options.hpp"
#include "hilbench/bench/run_result.hpp"
#include "hilbench/bench/scenario.hpp"

namespace hilbench::bench {

RunResult run_plain(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop);

}  // namespace hilbench::bench
