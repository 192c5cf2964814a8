#pragma once
// Flying a sweep's runs on this machine: N pooled `hilbench sweep-worker`
// processes (one interface each) that run their runs one after another, or
// a `hilbench run` process per run (SweepOptions::pool false). Each run's
// inputs are written into its folder just before it is handed out; each
// ended run is passed to a sink (its result file) with its summary, which
// is then dropped, so a chunk holds only its own runs' small records.
#include <sys/types.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/bench/sweep_options.hpp"
#include "hilbench/bench/sweep_spec.hpp"
#include "hilbench/common/process.hpp"
#include "report/summary.hpp"
#include "sweep/sweep_plan.hpp"

namespace hilbench::bench::pool {

struct RunSpec {
    long index = 0;
    std::string dir;             // DIR/runs/NNNN
    std::vector<double> values;  // one per parameter
    long long seed = -1;         // Monte Carlo base seed, -1 without
    pid_t pid = -1;              // its `hilbench run` process (a process per run)
    std::string iface;
    int exit_code = -1;  // -1: not run
    double flight_s = 0;  // from being handed out to its end (s)
    // Read when the run ends, for the sink; dropped after it.
    std::optional<Summary> summary;
    // Kept from the summary once it is dropped.
    std::string verdict = "incomplete";
    double mse_attitude_deg2 = std::nan("");
};

// Called once per ended run, with its summary read (absent when the run
// wrote none).
using RunSink = std::function<void(RunSpec&)>;

// The runs to fly, each built from the campaign's files and its own values
// and seed (plan_run) and written into its folder when next() hands it out.
class RunSource {
public:
    // Loads the campaign's files once; set() gives it each chunk's runs.
    explicit RunSource(const Sweep& sw);
    void set(std::vector<RunSpec> todo) {
        todo_ = std::move(todo);
        next_ = 0;
    }
    [[nodiscard]] const std::string& error() const { return error_; }
    [[nodiscard]] std::size_t total() const { return todo_.size(); }
    [[nodiscard]] bool done() const { return next_ == todo_.size(); }
    // Writes the next run's inputs and appends it to runs: "" or why not.
    std::string next(std::vector<RunSpec>& runs);
    // The progress line counts the whole campaign: runs ended before these
    // and the campaign's runs (0: these alone).
    std::size_t shown_done = 0, shown_total = 0;

private:
    const Sweep& sw_;
    std::vector<RunSpec> todo_;
    std::size_t next_ = 0;
    Scenario base_;
    YAML::Node base_scenario_, base_gains_;
    std::string same_gains_;
    bool gains_vary_ = false;
    std::string error_;
};

// One pooled worker: a `hilbench sweep-worker` and the run it holds.
struct Worker {
    process::PipedChild c;
    int run = -1;         // index into the runs; -1: idle
    double given_at = 0;  // when it was handed its run (clock::monotonic_s)
    std::string answer;   // a partial answer line
    void close_jobs();
    // Reaps the worker (its answers have ended) and returns its wait status.
    int reap();
};

process::PipedChild start_worker(const SweepOptions& o, const std::string& out_abs);
// Workers that take every CPU run their log keepers frugally.
bool frugal_keepers(const SweepOptions& o);

// How a dispatch ended.
struct PoolEnd {
    bool complete = false;       // every run answered, and no stop
    std::string write_error;     // a run's inputs could not be written
    double t_first_s = 0;        // when the first run was handed out (clock::monotonic_s)
};

// Flies src's runs on the pooled workers ws (started here when they have
// no process); runs collects them. keep_workers: the workers stay up for
// the next dispatch (a campaign's next chunk) instead of ending. A stop
// ends the runs in flight (SIGTERM: they end incomplete) and the workers.
PoolEnd dispatch_pool(std::vector<Worker>& ws, RunSource& src, std::vector<RunSpec>& runs, const SweepOptions& o,
                      const RunSink& sink, const std::atomic<bool>& stop, double t0, const std::string& out_abs,
                      bool keep_workers);
// A `hilbench run` process per run; every run's inputs are written first.
PoolEnd dispatch_spawn(RunSource& src, std::vector<RunSpec>& runs, const SweepOptions& o, const RunSink& sink,
                       const std::atomic<bool>& stop, double t0);

// Writes run p's inputs into dir: scenario.yaml (vehicle absolute, gains
// beside it) and gains.yaml. gains_text: the gains file's text when it is
// the same for every run, emitted once and reused; nullptr to emit it.
bool write_run_inputs(const Sweep& sw, const Scenario& base, const PlannedRun& p, const std::string& dir,
                      std::string* gains_text);
// What made run p, as the sweep file says it: "K1 = 0.2, seed 1005".
std::string run_label(const Sweep& sw, const PlannedRun& p);
// Loads run p's inputs, written in dir, with the scenario loader. A bad run
// throws ConfigError located in the sweep file (the first parameter's value
// that made it, or the monte_carlo entry), quoting the run's own error with
// the folder shown as "run".
void check_run(const Sweep& sw, const PlannedRun& p, const std::string& dir);
// True when a parameter or a Monte Carlo seed is set in the gains file.
bool sweeps_gains(const Sweep& sw);

}  // namespace hilbench::bench::pool
