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
#include "hilbench/bench/sweep_options.hpp"
#include "hilbench/bench/sweep_spec.hpp"

namespace hilbench::bench {

// A campaign: the one layout of a sweep, whatever its engine
// (docs/campaigns.md):
//   DIR/campaign.json, plan.csv  the manifest: the sweep file and its hash,
//                                the chunk size; each run's index, values
//                                and seed (no run's inputs are copied)
//   DIR/results/NNNN.json        each finished run's result, all or nothing
//   DIR/attempts/chunk-K.*.json  each attempt at a chunk: node, start, end, runs
//   DIR/runs/NNNN/               the outputs of failing runs and of the worst
//   DIR/sweep.csv, sweep_summary.json, results.db, sweep_report.html: the aggregate
// plan_campaign checks every grid point with the scenario loader and writes
// the manifest; run_campaign_chunk flies chunk K's runs that have no result
// yet (every chunk when K < 0) on the local pool, each run's inputs rebuilt
// from the campaign's files; aggregate_campaign merges whatever has finished
// and names what has not (exit 1 when a run is missing). run_sweep is the
// three in one process. Exit codes: 0 every run as expected, 1 a run failed
// or is missing, 2 bad input, 3 infrastructure.
int run_sweep(const Sweep& sw, const SweepOptions& o, const std::atomic<bool>& stop);
// The runs a sweep file makes: its grid's points times max(1, monte_carlo runs).
long sweep_runs(const Sweep& sw);
int plan_campaign(const Sweep& sw, const std::string& dir, long chunk_size, std::string& error, bool keep_all = false);
int run_campaign_chunk(const std::string& dir, long chunk, const SweepOptions& o, const std::atomic<bool>& stop);
int aggregate_campaign(const std::string& dir, const SweepOptions& o);

// --engine slurm (bench/src/sweep/slurm.cpp): plans the campaign, submits
// its chunks as one job array and the aggregation after it (afterany), and
// waits for both, or returns with the job ids (SlurmOptions::wait).
int run_sweep_slurm(const Sweep& sw, const SweepOptions& o, const std::atomic<bool>& stop);
// Slurm's default MaxArraySize: the most chunks a campaign gets where no
// cluster says otherwise.
inline constexpr long kSlurmDefaultMaxArraySize = 1001;
// Runs per array task: at least 1000, and the array within max_array tasks.
long default_chunk_size(long runs, long max_array);

// The plan's check of every grid point (its first and last Monte Carlo run)
// in a scratch folder: each run's scenario and gains are written and loaded
// by the scenario loader; nothing is written anywhere else. Throws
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
