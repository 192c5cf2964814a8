#pragma once
// A sequential verdict over seeds: is a check's pass probability at least
// p0? Runs come in batches; after each batch ("a look") the exact one-sided
// Clopper-Pearson bounds (stats.hpp) on the pass probability are compared
// with p0 at the look confidence, and the check stops as soon as one bound
// settles it.
//
// Error rates. With L looks and a stated confidence c, every look uses
// c_look = 1 - (1 - c) / L (a Bonferroni split of the error over the looks,
// fixed before the first run). At each look P(lower > p) <= 1 - c_look and
// P(upper < p) <= 1 - c_look, whatever p is, so over all looks:
//   - a check whose true pass probability is below p0 passes with
//     probability at most 1 - c;
//   - a check whose true pass probability is p0 or more fails with
//     probability at most 1 - c.
// The price of the split is runs: with no failure, 0.95 at 90 % confidence
// needs at least 45 runs at a single look and 90 with ten. A check that reaches
// max_runs with neither bound settled is undecided.
#include <cstdint>

#include "hilbench/common/enum_table.hpp"

namespace hilbench::stats {

struct SequentialPlan {
    double pass_probability = 0.95;  // p0: the probability a check must pass with
    double confidence = 0.9;         // c: the confidence the claim is shown at
    long batch = 20;                 // runs between looks
    long max_runs = 200;             // the last look
};

enum class Decision : std::uint8_t { kPending, kPass, kFail, kUndecided };
inline constexpr EnumName<Decision> kDecisionNames[] = {
    {Decision::kPending, "pending"}, {Decision::kPass, "pass"}, {Decision::kFail, "fail"}, {Decision::kUndecided, "undecided"}};

// The number of looks: ceil(max_runs / batch).
long looks(const SequentialPlan& p);
// The confidence each look's bounds are computed at.
double look_confidence(const SequentialPlan& p);
// True when `runs` is a look: a multiple of batch, or max_runs.
bool is_look(const SequentialPlan& p, long runs);
// The runs after which the next look comes, from `runs` flown.
long next_look(const SequentialPlan& p, long runs);

struct Judgement {
    Decision decision = Decision::kPending;
    double lower = 0, upper = 1;  // the bounds at the look confidence
};

// The pass counts that settle a look of `runs` at confidence look_conf:
// pass when passes >= pass_from (runs + 1: none does), fail when passes <=
// fail_to (-1: none does). The same decisions as the bounds below (lower >=
// p0 exactly when P(Binomial(runs, p0) >= passes) <= 1 - look_conf), from
// the binomial cdf at p0 alone.
struct Boundary {
    long pass_from = 0, fail_to = -1;
};
Boundary boundary(double pass_probability, long runs, double look_conf);

// The judgement at a look from `passes` of `runs`: pass when lower >= p0,
// fail when upper < p0, undecided when neither and runs == max_runs,
// pending otherwise. Requires 1 <= runs <= max_runs, 0 <= passes <= runs.
Judgement judge(const SequentialPlan& p, long passes, long runs);

}  // namespace hilbench::stats
