#pragma once
// A run's outputs, end to end: signals.csv as the run goes, summary.json
// (written "incomplete" first, replaced at the end), junit.xml, autotune.json
// and the plots. The checks and the verdict come from checks.hpp; each file
// has its own writer. The loop fills record() and calls add_row each period.
#include <memory>
#include <string>

#include "report/checks.hpp"
#include "hilbench/bench/scenario.hpp"
#include "run_record.hpp"
#include "report/signals_csv.hpp"
#include "report/summary.hpp"
#include "report/telemetry.hpp"

namespace hilbench::bench {

// Where the outputs go, and what the summary says about how the run was made.
struct OutputContext {
    std::string out_dir;
    std::string iface;               // as given to --iface
    std::string controller_process;  // spawn | external
    bool plots = true;
    // false: no file at all (a seed of a statistical run whose outputs are
    // not kept): the rows feed the checks and the metrics only, and judge()
    // takes finish()'s place.
    bool files = true;
    bool csv = true;   // signals.csv (with files)
    bool mcap = true;  // signals.mcap (with files)
    // hilbench run --live: the server, started before the run (a port in
    // use is refused before anything is written); the report stops it at
    // the end and keeps its counts.
    live::Server* live = nullptr;
};

// What a run came to, without its files.
struct Judged {
    std::vector<CheckOutcome> checks;
    Metrics metrics;
    Verdict verdict;
};

class Report {
public:
    Report(const Scenario& s, OutputContext o);
    // summary.json "incomplete" (a killed bench leaves that).
    void write_incomplete_summary();
    void add_row(const Row& r, const telemetry::PeriodTelemetry& tm = {});
    // The telemetry recorder (signals.mcap, --live; nullptr without both):
    // the loop adds its frames and fault edges.
    [[nodiscard]] telemetry::Recorder* telemetry() { return recorder_.get(); }
    // Returns once signals.csv holds every row added (its keeper writes it).
    void sync_signals() {
        if (csv_) csv_->sync();
    }
    // The run's record: the loop fills its counters and its solver and
    // protocol blocks, the runner its link block.
    [[nodiscard]] RunRecord& record() { return rec_; }
    // Evaluates the checks and writes every output.
    Verdict finish(const std::string& early_stop_cause);
    // The run did not finish (interrupted, infrastructure): outputs say so.
    void finish_incomplete(int exit_code, const std::string& cause);
    // Evaluates the checks and the metrics; writes nothing.
    [[nodiscard]] Judged judge(const std::string& early_stop_cause);

private:
    [[nodiscard]] Summary base_summary() const;
    void close_telemetry(const std::string& verdict, int exit_code, const std::string& cause,
                         const std::vector<CheckOutcome>& checks, bool complete);
    void write_autotune() const;

    const Scenario& s_;
    OutputContext o_;
    RunRecord rec_;
    std::unique_ptr<SignalsCsv> csv_;  // none without files
    std::unique_ptr<telemetry::Recorder> recorder_;  // signals.mcap and --live, none without either
    CheckSet checks_;
    long next_checks_k_ = 1;  // the next /checks instant, in kChecksInterval_s
};

}  // namespace hilbench::bench
