#include "report/report.hpp"

#include <sys/resource.h>

#include <nlohmann/json.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hilbench/controller/autotune.hpp"
#include "report/html_report.hpp"
#include "report/junit.hpp"
#include "report/plots.hpp"

namespace hilbench::bench {

Report::Report(const Scenario& s, OutputContext o)
    : s_(s), o_(std::move(o)), checks_(s) {
    if (o_.files && o_.csv) csv_ = std::make_unique<SignalsCsv>(o_.out_dir + "/signals.csv", s.rotors);
    const bool mcap = o_.files && o_.mcap;
    if (mcap || o_.live != nullptr) {
        std::string error;
        // The checks' names and units, as finish() gives them before any row.
        std::vector<telemetry::CheckLabel> labels;
        for (const CheckOutcome& c : checks_.finish(rec_)) labels.push_back({c.name, c.unit});
        recorder_ = telemetry::Recorder::create(mcap ? o_.out_dir + "/signals.mcap" : "", o_.live, true, s.name,
                                                std::move(labels), error);
        if (!recorder_) rec_.warnings.push_back("signals.mcap not written: " + error);
    }
    rec_.rows.mse_t0_s = s.metrics_window_start_s;
    rec_.rows.mse_t1_s = s.metrics_window_end_s;
}

// The row is written and folded into the checks and the whole-run figures;
// it is not kept (memory does not grow with the run's length).
void Report::add_row(const Row& r, const telemetry::PeriodTelemetry& tm) {
    rec_.rows.add(r);
    checks_.add(r);
    if (csv_) csv_->write(r);
    if (!recorder_) return;
    recorder_->period(r, tm);
    // /checks on the simulated-time grid k * kChecksInterval_s (rows fall on
    // it up to rounding: t = k * dt).
    constexpr double kSlack_s = 1e-9;
    if (r.t_s + kSlack_s >= static_cast<double>(next_checks_k_) * telemetry::kChecksInterval_s) {
        recorder_->checks(r.t_s, checks_.running(rec_));
        next_checks_k_ = static_cast<long>(std::floor((r.t_s + kSlack_s) / telemetry::kChecksInterval_s)) + 1;
    }
}

void Report::close_telemetry(const std::string& verdict, int exit_code, const std::string& cause,
                             const std::vector<CheckOutcome>& checks, bool complete) {
    if (!recorder_) return;
    if (!recorder_->close(rec_.rows.last_t_s, verdict, exit_code, cause, checks, complete)) {
        rec_.warnings.push_back("signals.mcap: " + recorder_->error());
    }
    TelemetrySummary t;
    t.mcap_messages = recorder_->messages();
    t.mcap_bytes = recorder_->bytes();
    t.ring_waits = recorder_->ring_waits();
    if (o_.live != nullptr) {
        o_.live->stop();  // the verdict out to the clients, then their connections closed
        t.live = o_.live->summary();
    }
    rec_.telemetry = t;
}

namespace {

std::int64_t max_rss_kB() {
    rusage u{};
    return getrusage(RUSAGE_SELF, &u) == 0 ? static_cast<std::int64_t>(u.ru_maxrss) : 0;
}

}  // namespace

Summary Report::base_summary() const {
    Summary j = summary_header(s_, o_.iface, o_.controller_process);
    // What the scenario injected, so that the verdict names the fault.
    for (const auto& f : s_.plant_faults) {
        InjectedFaultSummary e{to_string(f.kind), f.at_s, {}, {}};
        if (f.duration_s < 1e299) e.end_s = f.at_s + f.duration_s;
        j.injected_faults.push_back(e);
    }
    for (const auto& f : s_.can_faults) {
        j.injected_faults.push_back({std::string("can_") + to_string(f.kind), f.start_s, f.end_s, to_string(f.direction)});
    }
    j.metrics = summarise(rec_);
    j.warnings = rec_.warnings;
    j.link = rec_.link;
    j.plant_solver = rec_.plant_solver;
    j.telemetry = rec_.telemetry;
    j.protocol = rec_.protocol;
    return j;
}

void Report::write_incomplete_summary() {
    Summary j = base_summary();
    j.verdict = "incomplete";
    j.exit_code = -1;
    j.cause = "run in progress or killed";
    write_summary(o_.out_dir + "/summary.json", j);
    std::string error;
    write_run_report(o_.out_dir, j, error);  // a killed run leaves a report that says so
}

void Report::write_autotune() const {
    const auto& at = rec_.autotune;
    if (at.frames == 0) return;
    using nlohmann::json;
    json j;
    j["scenario"] = s_.name;
    j["state"] = at.done_at_s >= 0 ? "done" : at.failed_at_s >= 0 ? "failed" : "running";
    if (at.done_at_s >= 0) {
        // The controller identified G(s) = Kp e^(-ds)/s (eqs. 19-22); the gains
        // follow from eq. (23) with the scenario's beta, as section 3.2 does.
        const auto g = controller::tune_from_ipd(controller::IpdModel{at.Kp, at.delay_s}, s_.autotune_beta);
        j["done_at_s"] = at.done_at_s;
        j["model"] = {{"Kp", at.Kp}, {"delay_s", at.delay_s}, {"period_s", at.period_s},
                      {"omega1_radps", at.period_s > 0 ? 2 * 3.141592653589793 / at.period_s : 0.0}};
        j["beta"] = s_.autotune_beta;
        j["gains_eq23"] = {{"Kc", g.Kc}, {"tauI_s", g.tauI_s}, {"tauD_s", g.tauD_s}};
        j["paper"] = {{"Kp", 0.9675}, {"delay_s", 0.108}, {"Kc", 3.61}, {"tauI_s", 0.2}, {"tauD_s", 0.0019},
                      {"note", "Table 2 / section 4.2; its tauI and tauD are not eq. (23)'s, see docs/controller.md"}};
    }
    write_file_atomic(o_.out_dir + "/autotune.json", j.dump(2) + "\n");
}

Verdict Report::finish(const std::string& early_stop_cause) {
    if (csv_) csv_->close();
    rec_.max_rss_kB = max_rss_kB();
    const auto checks = checks_.finish(rec_);
    const Verdict v = decide(checks, early_stop_cause);
    close_telemetry(v.verdict, v.exit_code, v.cause, checks, true);
    PlotContext pc;
    pc.scenario = s_.name;
    pc.controller = s_.controller_kind + " (" + s_.gains_path.substr(s_.gains_path.find_last_of('/') + 1) + ")";
    pc.dt_s = s_.dt_s;
    pc.band_lo = rec_.rows.band_lo;
    pc.band_hi = rec_.rows.band_hi;
    pc.rotors = s_.rotors;
    const std::string plots_note = write_plots(o_.out_dir, pc, o_.plots);
    write_autotune();
    write_file_atomic(o_.out_dir + "/junit.xml", junit_xml(s_.name, checks, early_stop_cause, rec_.wall_s));
    Summary j = base_summary();
    j.verdict = v.verdict;
    j.exit_code = v.exit_code;
    j.cause = v.cause;
    j.checks = checks;
    j.plots_note = plots_note;
    write_summary(o_.out_dir + "/summary.json", j);
    std::string error;
    if (!write_run_report(o_.out_dir, j, error)) std::fprintf(stderr, "hilbench: %s\n", error.c_str());
    return v;
}

Judged Report::judge(const std::string& early_stop_cause) {
    rec_.max_rss_kB = max_rss_kB();
    Judged j;
    j.checks = checks_.finish(rec_);
    j.verdict = decide(j.checks, early_stop_cause);
    j.metrics = summarise(rec_);
    return j;
}

void Report::finish_incomplete(int exit_code, const std::string& cause) {
    if (csv_) csv_->close();
    close_telemetry("incomplete", exit_code, cause, {}, false);
    Summary j = base_summary();
    j.verdict = "incomplete";
    j.exit_code = exit_code;
    j.cause = cause;
    write_summary(o_.out_dir + "/summary.json", j);
    std::string error;
    write_run_report(o_.out_dir, j, error);
    write_file_atomic(o_.out_dir + "/junit.xml", junit_xml(s_.name, {}, cause.empty() ? "incomplete" : "incomplete: " + cause,
                                                           rec_.wall_s));
}

}  // namespace hilbench::bench
