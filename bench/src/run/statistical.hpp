#pragma once
// A scenario with a statistics block: flown once per seed in this process,
// each check judged by its pass count with the sequential rule
// (common/sequential.hpp), the whole judged in one output folder:
//   summary.json   the decisions (statistics block), no per-run metrics
//   runs.csv       one row per run flown: its seeds, every check's value
//                  and pass, the metric columns of sweep.csv
//   junit.xml      one test case per check, the claim in words
//   report.html    the decisions and each check's distribution over the runs
//   runs/NNNN/     a run's full outputs, for the worst run of each check and
//                  the first keep_failing_runs failing runs only
// Lockstep runs on the virtual bus fly without any file, on every usable
// CPU, and the kept runs are flown again with their outputs (lockstep is
// deterministic; a kept run that comes out differently is a warning).
// Every other run (a CAN interface, realtime) is flown one after another
// with its outputs, on the same interfaces, and the folders of the runs not
// kept are removed at the end.
#include <atomic>

#include "hilbench/bench/run_options.hpp"
#include "hilbench/bench/run_result.hpp"
#include "hilbench/bench/scenario.hpp"

namespace hilbench::bench {

RunResult run_statistical(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop);

}  // namespace hilbench::bench
