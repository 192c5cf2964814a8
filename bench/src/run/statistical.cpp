// run_statistical: the seeds in batches, the sequential rule after each
// batch, then the kept runs' outputs and the judged whole (statistical.hpp).
#include "run/statistical.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "hilbench/common/clock.hpp"
#include "hilbench/common/process.hpp"
#include "hilbench/common/run_dir.hpp"
#include "hilbench/common/sequential.hpp"
#include "hilbench/common/stats.hpp"
#include "report/html_report.hpp"
#include "report/junit.hpp"
#include "report/report.hpp"
#include "report/summary.hpp"
#include "run/controller_host.hpp"
#include "run/inputs.hpp"
#include "run/plain_run.hpp"
#include "run/run_loop.hpp"

namespace hilbench::bench {
namespace {

namespace fs = std::filesystem;

// What one run came to.
struct SeedRun {
    bool flown = false;
    std::vector<CheckOutcome> checks;
    std::optional<Metrics> metrics;
    std::string early_stop;  // the run ended early: every check counts as failed in it
    std::string infra;       // the run could not be flown: the statistical run is incomplete
    [[nodiscard]] bool passed(std::size_t check) const { return early_stop.empty() && checks[check].passed; }
    [[nodiscard]] bool failing() const {
        if (!early_stop.empty()) return true;
        return std::any_of(checks.begin(), checks.end(), [](const CheckOutcome& c) { return !c.as_expected; });
    }
};

// The scenario of run i: its seeds set, and flown as a plain run.
Scenario run_scenario_of(const Scenario& s, long i) {
    Scenario r = with_run_seeds(s, i);
    r.statistics.reset();
    return r;
}

std::string run_dir_of(const std::string& out, long i) {
    char name[32];
    std::snprintf(name, sizeof name, "/runs/%04ld", i);
    return out + name;
}

// Lockstep on the virtual bus, no file: the rows feed the checks only.
SeedRun fly_quiet(const Scenario& s, const Inputs& in, const RunOptions& o, const std::atomic<bool>& stop) {
    SeedRun r;
    std::string err;
    auto host = ControllerHost::open(host_config(s, o, in), err);
    if (!host || !(err = host->wait_ready(o.ready_timeout_s, 0.3, stop)).empty()) {
        r.infra = err;
        return r;
    }
    OutputContext oc{"", o.iface, "in-process", false};
    oc.files = false;
    Report report(s, oc);
    RunLoop loop(s, in.vehicle, in.gains, host->bus(), nullptr, report, o);
    loop.prepare();
    for (long k = 0; k < loop.steps(); ++k) {
        if (stop.load()) return r;  // not flown
        const RunLoop::Outcome out = loop.step(k);
        if (out == RunLoop::Outcome::kInfrastructure) {
            r.infra = loop.cause();
            return r;
        }
        if (out == RunLoop::Outcome::kStop) break;
    }
    loop.finish();
    host->stop();
    Judged j = report.judge(loop.cause());
    r.flown = true;
    r.checks = std::move(j.checks);
    r.metrics = j.metrics;
    r.early_stop = loop.cause();
    return r;
}

// A plain run with its outputs in dir (a CAN interface, realtime, or a kept
// run flown again).
SeedRun fly_full(const Scenario& s, const RunOptions& o, const std::string& dir, const std::atomic<bool>& stop) {
    RunOptions ro = o;
    ro.out_dir = dir;
    ro.progress = false;
    const RunResult rr = run_plain(s, ro, stop);
    SeedRun r;
    if (rr.exit_code >= 2) {
        r.infra = rr.cause;
        return r;
    }
    if (rr.verdict == "incomplete") return r;  // interrupted
    const auto sum = read_summary(dir + "/summary.json");
    if (!sum) {
        r.infra = "cannot read " + dir + "/summary.json";
        return r;
    }
    r.flown = true;
    r.checks = sum->checks;
    r.metrics = sum->metrics;
    r.early_stop = rr.early_stop;
    return r;
}

// What a run came to, as numbers: its check values and every metric that
// describes the run rather than the machine.
std::vector<double> outcome_figures(const SeedRun& r) {
    std::vector<double> v;
    for (const CheckOutcome& c : r.checks) v.push_back(c.value);
    if (r.metrics) {
        Metrics::fields(*r.metrics, [&v](const fields::Field& f, const auto& x) {
            if constexpr (std::is_arithmetic_v<std::remove_cvref_t<decltype(x)>>) {
                if ((f.flags & fields::kMachine) == 0) v.push_back(static_cast<double>(x));
            }
        });
    }
    return v;
}

// Two or more runs, every one the same as run 0 (a NaN equals a NaN): the
// seeds varied nothing the outcome depends on, and the runs are one sample.
bool all_runs_identical(const std::vector<SeedRun>& runs) {
    if (runs.size() < 2) return false;
    const std::vector<double> first = outcome_figures(runs[0]);
    auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    for (std::size_t i = 1; i < runs.size(); ++i) {
        if (runs[i].early_stop != runs[0].early_stop) return false;
        const std::vector<double> v = outcome_figures(runs[i]);
        if (!std::equal(v.begin(), v.end(), first.begin(), first.end(), same)) return false;
    }
    return true;
}

class Campaign {
public:
    Campaign(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop)
        : s_(s), st_(*s.statistics), o_(o), stop_(stop),
          plan_{st_.pass_probability, st_.confidence, st_.batch, st_.max_runs},
          quiet_(o.in_process() && s.mode == Scenario::Mode::kLockstep), progress_(o.progress) {
        o_.progress = false;
        runs_.reserve(static_cast<std::size_t>(st_.max_runs));
    }
    std::string open();
    // Flies batches until every check is decided, max_runs, or a stop.
    void fly();
    RunResult finish();

private:
    void fly_batch(long from, long to);
    // Runs flown in which check c passed.
    [[nodiscard]] long passes_of(std::size_t c) const {
        return static_cast<long>(std::count_if(runs_.begin(), runs_.end(), [c](const SeedRun& r) { return r.passed(c); }));
    }
    void judge_look();
    void keep_outputs();
    StatisticsSummary summary_block() const;
    void write_runs_csv() const;

    const Scenario& s_;
    const Statistics& st_;
    RunOptions o_;
    const std::atomic<bool>& stop_;
    stats::SequentialPlan plan_;
    bool quiet_;
    bool progress_;  // a line per look on stderr
    Inputs in_;
    std::vector<SeedRun> runs_;
    std::vector<CheckStatistics> checks_;
    std::vector<long> kept_;
    long failing_ = 0, failing_not_kept_ = 0;
    std::vector<std::string> warnings_;
    std::string infra_, stopped_;
    bool interrupted_ = false;
    bool identical_ = false;  // every run came out the same: the claims are withheld
    double t0_ = 0, wall_s_ = 0;
};

std::string Campaign::open() {
    static constexpr const char* kMarkers[] = {"summary.json", "runs.csv", "signals.csv", nullptr};
    if (run_dir::holds_run(o_.out_dir, kMarkers)) {
        return "output directory " + o_.out_dir + " already holds a run; choose another --out";
    }
    if (std::string err = load_inputs(s_, in_); !err.empty()) return err;
    std::string err;
    if (!run_dir::create(o_.out_dir, err) || !run_dir::create(o_.out_dir, err, "runs")) return err;
    for (const auto& c : s_.checks) {
        CheckStatistics cs;
        cs.name = c.name;
        cs.expect_pass = c.expect_pass;
        cs.limit = c.limit;
        cs.min_limit = c.lower_bound;
        checks_.push_back(cs);
    }
    Summary j = summary_header(s_, o_.iface, quiet_ ? "in-process" : enum_name(kControllerProcessNames, o_.controller));
    j.exit_code = -1;
    j.cause = "statistical run in progress or killed";
    j.statistics = summary_block();
    if (!write_summary(o_.out_dir + "/summary.json", j)) return "cannot write " + o_.out_dir + "/summary.json";
    t0_ = clock::monotonic_s();
    return "";
}

void Campaign::fly_batch(long from, long to) {
    runs_.resize(static_cast<std::size_t>(to));
    if (!quiet_) {
        for (long i = from; i < to && !stop_.load() && infra_.empty(); ++i) {
            auto& r = runs_[static_cast<std::size_t>(i)];
            r = fly_full(run_scenario_of(s_, i), o_, run_dir_of(o_.out_dir, i), stop_);
            if (!r.infra.empty()) infra_ = "run " + std::to_string(i) + ": " + r.infra;
        }
        return;
    }
    // Each run depends on its own seeds only: which thread flies it, and
    // when, changes nothing in it.
    std::atomic<long> next{from};
    auto work = [&] {
        for (long i; (i = next.fetch_add(1)) < to && !stop_.load();) {
            runs_[static_cast<std::size_t>(i)] = fly_quiet(run_scenario_of(s_, i), in_, o_, stop_);
        }
    };
    const long workers = std::min<long>(o_.jobs > 0 ? o_.jobs : process::usable_cpus(), to - from);
    std::vector<std::thread> pool;
    for (long w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    for (long i = from; i < to && infra_.empty(); ++i) {
        const auto& r = runs_[static_cast<std::size_t>(i)];
        if (!r.infra.empty()) infra_ = "run " + std::to_string(i) + ": " + r.infra;
    }
}

void Campaign::judge_look() {
    const long n = static_cast<long>(runs_.size());
    for (std::size_t c = 0; c < checks_.size(); ++c) {
        CheckStatistics& cs = checks_[c];
        if (cs.decided_at_run >= 0) continue;
        const long passes = passes_of(c);
        const stats::Judgement jd = stats::judge(plan_, passes, n);
        cs.runs = n;
        cs.passes = passes;
        cs.lower_bound = jd.lower;
        cs.upper_bound = jd.upper;
        cs.decision = jd.decision == stats::Decision::kPending ? "undecided" : enum_name(stats::kDecisionNames, jd.decision);
        if (jd.decision == stats::Decision::kPass || jd.decision == stats::Decision::kFail) cs.decided_at_run = n;
    }
}

void Campaign::fly() {
    for (long n = 0; n < st_.max_runs;) {
        const long to = stats::next_look(plan_, n);
        fly_batch(n, to);
        if (!infra_.empty()) return;
        if (stop_.load() || std::any_of(runs_.begin() + n, runs_.end(), [](const SeedRun& r) { return !r.flown; })) {
            // Runs cut short by the signal are not counted.
            while (!runs_.empty() && !runs_.back().flown) runs_.pop_back();
            interrupted_ = true;
            stopped_ = "interrupted (signal) after " + std::to_string(runs_.size()) + " runs";
            return;
        }
        n = to;
        judge_look();
        if (progress_) {
            const auto decided = std::count_if(checks_.begin(), checks_.end(), [](const CheckStatistics& c) { return c.decided_at_run >= 0; });
            std::fprintf(stderr, "[hilbench] %ld of at most %ld runs flown (%.1f s): %ld of %zu checks decided\n", n, st_.max_runs,
                         clock::monotonic_s() - t0_, static_cast<long>(decided), checks_.size());
        }
        if (std::all_of(checks_.begin(), checks_.end(), [](const CheckStatistics& c) { return c.decided_at_run >= 0; })) {
            stopped_ = "every check decided at run " + std::to_string(n);
            return;
        }
    }
    stopped_ = "max_runs (" + std::to_string(st_.max_runs) + ") reached";
}

// Each check's values over the runs flown: moments, the worst run, and the
// order-statistic bound on its quantile.
void describe_values(CheckStatistics& cs, const std::vector<SeedRun>& runs, std::size_t c, const stats::SequentialPlan& plan) {
    cs.values.clear();
    for (const auto& r : runs) cs.values.push_back(r.checks[c].value);
    cs.unit = runs.empty() ? "" : runs.front().checks[c].unit;
    const auto n = static_cast<long>(cs.values.size());
    if (n == 0) return;
    double sum = 0, sq = 0;
    for (double v : cs.values) sum += v;
    cs.mean = sum / static_cast<double>(n);
    for (double v : cs.values) sq += (v - cs.mean) * (v - cs.mean);
    cs.sd = n > 1 ? std::sqrt(sq / static_cast<double>(n - 1)) : 0.0;
    // The first of equal values is the worst run.
    const auto lo = std::min_element(cs.values.begin(), cs.values.end());
    const auto hi = std::max_element(cs.values.begin(), cs.values.end());
    cs.min = *lo;
    cs.max = *hi;
    cs.worst_run = (cs.min_limit ? lo : hi) - cs.values.begin();
    // The q-quantile is at most the r-th smallest value; for a min: check
    // the (1 - q)-quantile is at least the r-th largest (the same rank).
    cs.quantile = cs.min_limit ? 1 - plan.pass_probability : plan.pass_probability;
    cs.quantile_rank = stats::quantile_upper_bound_rank(n, plan.pass_probability, stats::look_confidence(plan));
    cs.quantile_bound.reset();
    if (cs.quantile_rank > 0) {
        std::vector<double> sorted = cs.values;
        std::sort(sorted.begin(), sorted.end());
        const auto r = static_cast<std::size_t>(cs.quantile_rank);
        cs.quantile_bound = cs.min_limit ? sorted[sorted.size() - r] : sorted[r - 1];
    }
}

void Campaign::keep_outputs() {
    for (const auto& cs : checks_) {
        if (cs.worst_run >= 0 && std::find(kept_.begin(), kept_.end(), cs.worst_run) == kept_.end()) kept_.push_back(cs.worst_run);
    }
    for (long i = 0; i < static_cast<long>(runs_.size()); ++i) {
        if (!runs_[static_cast<std::size_t>(i)].failing()) continue;
        ++failing_;
        if (std::find(kept_.begin(), kept_.end(), i) != kept_.end()) continue;
        if (failing_ - failing_not_kept_ <= st_.keep_failing_runs) {
            kept_.push_back(i);
        } else {
            ++failing_not_kept_;
        }
    }
    std::sort(kept_.begin(), kept_.end());
    if (!quiet_) {
        // Every run was flown with its outputs: the ones not kept go.
        for (long i = 0; i < static_cast<long>(runs_.size()); ++i) {
            std::error_code ec;
            if (!std::binary_search(kept_.begin(), kept_.end(), i)) fs::remove_all(run_dir_of(o_.out_dir, i), ec);
        }
        return;
    }
    static const std::atomic<bool> kNever{false};
    for (const long i : kept_) {
        const SeedRun again = fly_full(run_scenario_of(s_, i), o_, run_dir_of(o_.out_dir, i), kNever);
        const SeedRun& first = runs_[static_cast<std::size_t>(i)];
        bool same = again.flown && again.checks.size() == first.checks.size() && again.early_stop == first.early_stop;
        for (std::size_t c = 0; same && c < first.checks.size(); ++c) same = again.checks[c].value == first.checks[c].value;
        if (!same) {
            warnings_.push_back("run " + std::to_string(i) + " flown again for its outputs did not repeat its first flight" +
                                (again.infra.empty() ? "" : ": " + again.infra) + "; runs/ holds the second");
        }
    }
}

StatisticsSummary Campaign::summary_block() const {
    StatisticsSummary b;
    for (const auto& k : st_.keys) b.seed_keys.push_back(k.text);
    b.first_seed = st_.first_seed;
    b.max_runs = st_.max_runs;
    b.batch = st_.batch;
    b.looks = stats::looks(plan_);
    b.pass_probability = st_.pass_probability;
    b.confidence = st_.confidence;
    b.look_confidence = stats::look_confidence(plan_);
    b.runs = static_cast<std::int64_t>(runs_.size());
    b.stopped = stopped_;
    b.kept_runs.assign(kept_.begin(), kept_.end());
    b.failing_runs = failing_;
    b.failing_runs_not_kept = failing_not_kept_;
    std::vector<double> rtf;
    for (const auto& r : runs_) {
        if (r.metrics) rtf.push_back(r.metrics->realtime_factor);
    }
    b.run_realtime_factor_p50 = rtf.empty() ? 0.0 : stats::percentile(rtf, 0.5);
    b.wall_s = wall_s_;
    b.identical_runs = identical_;
    b.checks = checks_;
    for (auto& c : b.checks) c.claim = claim_text(c, b);
    return b;
}

void Campaign::write_runs_csv() const {
    std::string t = "run";
    for (const auto& k : st_.keys) t += "," + k.text;
    t += ",early_stop";
    for (const auto& c : checks_) t += "," + c.name + "_value," + c.name + "_pass";
    const Metrics none;
    Metrics::fields(none, [&t](const fields::Field& f, const auto& v) {
        if constexpr (std::is_arithmetic_v<std::remove_cvref_t<decltype(v)>>) {
            if ((f.flags & Metrics::kColumn) != 0) t += "," + std::string(f.flat_name());
        }
    });
    t += "\n";
    char buf[64];
    for (long i = 0; i < static_cast<long>(runs_.size()); ++i) {
        const SeedRun& r = runs_[static_cast<std::size_t>(i)];
        t += std::to_string(i);
        for (std::size_t j = 0; j < st_.keys.size(); ++j) t += "," + std::to_string(run_seed(st_, i, j));
        t += r.early_stop.empty() ? ",0" : ",1";
        for (std::size_t c = 0; c < r.checks.size(); ++c) {
            std::snprintf(buf, sizeof buf, ",%.10g,%d", r.checks[c].value, r.passed(c) ? 1 : 0);
            t += buf;
        }
        if (r.metrics) {
            for_each_column(*r.metrics, [&](std::string_view, double v) {
                std::snprintf(buf, sizeof buf, ",%.10g", v);
                t += buf;
            });
        }
        t += "\n";
    }
    write_file_atomic(o_.out_dir + "/runs.csv", t);
}

RunResult Campaign::finish() {
    wall_s_ = clock::monotonic_s() - t0_;
    for (std::size_t c = 0; c < checks_.size(); ++c) {
        CheckStatistics& cs = checks_[c];
        describe_values(cs, runs_, c, plan_);
        if (cs.decided_at_run < 0) {
            // Not decided: its counts are those of every run flown.
            cs.runs = static_cast<std::int64_t>(runs_.size());
            cs.passes = passes_of(c);
            if (cs.runs > 0) {
                cs.lower_bound = stats::clopper_pearson_lower(cs.passes, cs.runs, stats::look_confidence(plan_));
                cs.upper_bound = stats::clopper_pearson_upper(cs.passes, cs.runs, stats::look_confidence(plan_));
            }
            cs.decision = "undecided";
        }
        cs.as_expected = cs.decision == (cs.expect_pass ? "pass" : "fail");
    }
    // N copies of one run are one sample: no claim rests on them.
    identical_ = infra_.empty() && !interrupted_ && all_runs_identical(runs_);
    for (CheckStatistics& cs : checks_) {
        if (!identical_) break;
        cs.decision = "withheld";
        cs.as_expected = false;
    }
    if (infra_.empty() && !interrupted_) keep_outputs();
    write_runs_csv();
    RunResult res;
    res.wrote_outputs = true;
    Summary j = summary_header(s_, o_.iface, quiet_ ? "in-process" : enum_name(kControllerProcessNames, o_.controller));
    j.statistics = summary_block();
    j.warnings = warnings_;
    for (const auto& cs : j.statistics->checks) {
        j.checks.push_back(CheckOutcome{cs.name, cs.decision == "pass", cs.as_expected,
                                        cs.quantile_bound.value_or(cs.min_limit ? cs.min : cs.max), cs.limit, cs.unit,
                                        cs.claim});
    }
    if (!infra_.empty() || interrupted_) {
        res.exit_code = infra_.empty() ? 1 : 3;
        res.verdict = "incomplete";
        res.cause = infra_.empty() ? stopped_ : infra_;
    } else if (identical_) {
        res.verdict = "undecided";
        res.exit_code = 1;
        res.cause = "all " + std::to_string(runs_.size()) +
                    " runs came out identical in every check value and metric: the seed keys vary nothing the "
                    "outcome depends on, so the runs are one sample and every claim is withheld";
    } else {
        const auto bad = std::find_if(checks_.begin(), checks_.end(),
                                      [](const CheckStatistics& c) { return !c.as_expected && c.decided_at_run >= 0; });
        const auto open = std::find_if(checks_.begin(), checks_.end(), [](const CheckStatistics& c) { return c.decided_at_run < 0; });
        res.verdict = bad != checks_.end() ? "fail" : open != checks_.end() ? "undecided" : "pass";
        res.exit_code = res.verdict == "pass" ? 0 : 1;
        if (bad != checks_.end()) res.cause = "check '" + bad->name + "': " + j.statistics->checks[static_cast<std::size_t>(bad - checks_.begin())].claim;
        else if (open != checks_.end()) res.cause = "check '" + open->name + "' undecided after " + std::to_string(runs_.size()) + " runs";
    }
    j.verdict = res.verdict;
    j.exit_code = res.exit_code;
    j.cause = res.cause;
    write_file_atomic(o_.out_dir + "/junit.xml", junit_xml(s_.name, j.checks, res.verdict == "incomplete" ? res.cause : "", wall_s_));
    if (!write_summary(o_.out_dir + "/summary.json", j)) {
        res.exit_code = 3;
        res.cause = "cannot write " + o_.out_dir + "/summary.json";
    }
    std::string error;
    if (!write_run_report(o_.out_dir, j, error)) std::fprintf(stderr, "hilbench: %s\n", error.c_str());
    return res;
}

}  // namespace

RunResult run_statistical(const Scenario& s, const RunOptions& o, const std::atomic<bool>& stop) {
    Campaign c(s, o, stop);
    if (const std::string err = c.open(); !err.empty()) {
        RunResult r;
        r.exit_code = 2;
        r.cause = err;
        return r;
    }
    c.fly();
    return c.finish();
}

}  // namespace hilbench::bench
