// run_scenario: a plain scenario is one flight (plain_run.cpp), a scenario
// with a statistics block one flight per seed (statistical.cpp).
#include "hilbench/bench/runner.hpp"

#include "run/plain_run.hpp"
#include "run/statistical.hpp"

namespace hilbench::bench {

RunResult run_scenario(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop) {
    return s.statistics ? run_statistical(s, o, stop) : run_plain(s, o, stop);
}

}  // namespace hilbench::bench
