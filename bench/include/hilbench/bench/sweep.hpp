#pragma once
// Sweeps: one base scenario run over a parameter grid and/or Monte Carlo
// seeds, by N worker processes in parallel, each on its own CAN interface
// (or each on its own in-process bus with --iface virtual). The sweep file's
// format is in sweep_spec.hpp, its loader in sweep_file.hpp.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "hilbench/bench/sweep_file.hpp"
#include "hilbench/bench/sweep_spec.hpp"

namespace hilbench::bench {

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

// The sweep's own preparation of every run into a scratch folder: each
// run's scenario and gains are written and loaded by the scenario loader;
// nothing is written anywhere else. Throws
// config::ConfigError located in the sweep file (the value or the
// monte_carlo entry that made the run), quoting the run's own error.
void validate_sweep_runs(const Sweep& sw);

// `hilbench sweep-worker`: runs jobs from stdin, one a line (the console
// file, then the `run` arguments, tab-separated) through `job`, and answers
// each with its exit code on stdout, until stdin ends or a stop signal. A
// sweep starts one per worker instead of a process per run (starting a
// process costs two thirds of a 10 s run, docs/performance.md). An
// exception ends the worker after it has answered, so that no run inherits a
// half-torn state; a crash ends it without an answer, and the sweep records
// the run as an infrastructure error and starts another worker. Returns the
// process's exit code.
int run_sweep_worker(const std::function<int(const std::vector<std::string>&)>& job);

}  // namespace hilbench::bench
