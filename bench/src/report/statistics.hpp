#pragma once
// summary.json's statistics block: a scenario flown once per seed, each
// check judged by its pass count (common/sequential.hpp). The types carry
// their field tables like the rest of the summary; the words of each claim
// come from claim_text, for the verdict table, junit.xml and report.html
// alike.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fields.hpp"

namespace hilbench::bench {

struct CheckStatistics {
    std::string name;
    std::string decision = "undecided";  // pass | fail | undecided | withheld (every run identical)
    bool as_expected = false;
    bool expect_pass = true;
    std::int64_t runs = 0, passes = 0;       // at the decision (every run flown when undecided)
    double lower_bound = 0, upper_bound = 1;  // Clopper-Pearson, at the look confidence
    std::int64_t decided_at_run = -1;         // runs flown when it was decided; -1 undecided
    std::string claim;                        // the decision in words
    double limit = 0;
    bool min_limit = false;  // min: the value must be at least the limit
    std::string unit;
    // The distribution-free bound on the value's quantile: the q-quantile
    // (q = pass_probability; 1 - q for a min: check) is at most (at least)
    // quantile_bound at the look confidence, the quantile_rank-th smallest
    // (largest) value of every run flown. Absent when too few runs.
    double quantile = 0;
    std::optional<double> quantile_bound;
    std::int64_t quantile_rank = 0;
    double mean = 0, sd = 0, min = 0, max = 0;  // of the value over every run flown
    std::int64_t worst_run = -1;                // the run (0-based) of the worst value
    std::vector<double> values;                 // every run's value, in run order

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"name", "", "the check's name in the scenario"}, s.name);
        v(Field{"decision", "", "pass, fail, undecided, or withheld (every run came out identical: one sample)"}, s.decision);
        v(Field{"as_expected", "", "the decision is the one the check's expect: asks for"}, s.as_expected);
        v(Field{"expect_pass", "", "the check is expected to pass (expect: pass)"}, s.expect_pass);
        v(Field{"runs", "runs", "runs the decision rests on (every run flown when undecided)"}, s.runs);
        v(Field{"passes", "runs", "of them, the runs the check passed"}, s.passes);
        v(Field{"lower_bound", "1", "Clopper-Pearson lower bound on the pass probability at the look confidence"},
          s.lower_bound);
        v(Field{"upper_bound", "1", "Clopper-Pearson upper bound on the pass probability at the look confidence"},
          s.upper_bound);
        v(Field{"decided_at_run", "runs", "runs flown when the check was decided (-1: undecided)"}, s.decided_at_run);
        v(Field{"claim", "", "the decision in words"}, s.claim);
        v(Field{"limit", "", "the check's limit, in unit"}, s.limit);
        v(Field{"min_limit", "", "the value must be at least the limit (min:)"}, s.min_limit);
        v(Field{"unit", "", "the unit of the values"}, s.unit);
        v(Field{"quantile", "1", "the quantile the bound is on"}, s.quantile);
        v(Field{"quantile_bound", "", "the quantile is at most (min: at least) this at the look confidence"},
          s.quantile_bound);
        v(Field{"quantile_rank", "", "quantile_bound is the quantile_rank-th smallest value (min: largest)"},
          s.quantile_rank);
        v(Field{"mean", "", "mean of the value over every run flown"}, s.mean);
        v(Field{"sd", "", "its standard deviation"}, s.sd);
        v(Field{"min", "", "its smallest value"}, s.min);
        v(Field{"max", "", "its largest value"}, s.max);
        v(Field{"worst_run", "", "the run (0-based) with the worst value"}, s.worst_run);
        v(Field{"values", "", "every run's value, in run order"}, s.values);
    }
};

struct StatisticsSummary {
    std::vector<std::string> seed_keys;
    std::int64_t first_seed = 0, max_runs = 0, batch = 0, looks = 0;
    double pass_probability = 0, confidence = 0, look_confidence = 0;
    std::int64_t runs = 0;  // flown
    std::string stopped;    // why no more runs were flown
    std::vector<std::int64_t> kept_runs;  // runs with full outputs in runs/
    std::int64_t failing_runs = 0, failing_runs_not_kept = 0;
    double run_realtime_factor_p50 = 0;  // the runs' own simulated over wall time, median
    double wall_s = 0;
    bool identical_runs = false;  // every run came out the same: the claims are withheld
    std::vector<CheckStatistics> checks;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"seed_keys", "", "the seeds varied; run i sets key j to first_seed + i + 1000003 j"}, s.seed_keys);
        v(Field{"first_seed", "", "run 0's seed"}, s.first_seed);
        v(Field{"max_runs", "runs", "the most runs"}, s.max_runs);
        v(Field{"batch", "runs", "runs between looks"}, s.batch);
        v(Field{"looks", "", "looks the error is split over"}, s.looks);
        v(Field{"pass_probability", "1", "the probability each check must pass with"}, s.pass_probability);
        v(Field{"confidence", "1", "the confidence the claim is shown at"}, s.confidence);
        v(Field{"look_confidence", "1", "each look's confidence: 1 - (1 - confidence) / looks"}, s.look_confidence);
        v(Field{"runs", "runs", "runs flown"}, s.runs);
        v(Field{"stopped", "", "why no more runs were flown"}, s.stopped);
        v(Field{"kept_runs", "", "runs (0-based) whose full outputs are in runs/"}, s.kept_runs);
        v(Field{"failing_runs", "runs", "runs in which a check failed or the run ended early"}, s.failing_runs);
        v(Field{"failing_runs_not_kept", "runs", "of them, those past keep_failing_runs (metrics in runs.csv only)"},
          s.failing_runs_not_kept);
        v(Field{"run_realtime_factor_p50", "1", "median over the runs of simulated over wall time", fields::kMachine},
          s.run_realtime_factor_p50);
        v(Field{"wall_s", "s", "wall time of all the runs", fields::kMachine}, s.wall_s);
        v(Field{"identical_runs", "",
                "every run came out identical in every check value and metric: the runs are one sample, and each "
                "check's decision is withheld"},
          s.identical_runs);
        v(Field{"checks", "", "each check's decision"}, s.checks);
    }
};

// "attitude MSE <= 25 deg^2 with probability >= 0.95, shown at 90 %
// confidence: 100 of 100 runs passed (lower bound 0.955)", and its fail and
// undecided forms, with the quantile statement after it.
std::string claim_text(const CheckStatistics& c, const StatisticsSummary& s);

}  // namespace hilbench::bench
