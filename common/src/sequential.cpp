#include "hilbench/common/sequential.hpp"

#include <algorithm>

#include "hilbench/common/stats.hpp"

namespace hilbench::stats {

long looks(const SequentialPlan& p) { return (p.max_runs + p.batch - 1) / p.batch; }

double look_confidence(const SequentialPlan& p) {
    return 1.0 - (1.0 - p.confidence) / static_cast<double>(looks(p));
}

bool is_look(const SequentialPlan& p, long runs) { return runs > 0 && (runs % p.batch == 0 || runs == p.max_runs); }

long next_look(const SequentialPlan& p, long runs) { return std::min(p.max_runs, (runs / p.batch + 1) * p.batch); }

Boundary boundary(double p0, long runs, double look_conf) {
    const double alpha = 1.0 - look_conf;
    Boundary b;
    // P(X >= k) at p0 falls with k: the first k where it is <= alpha.
    long lo = 0, hi = runs + 1;
    while (lo < hi) {
        const long mid = (lo + hi) / 2;
        if (1.0 - binomial_cdf(mid - 1, runs, p0) <= alpha) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    b.pass_from = lo;
    // P(X <= k) at p0 rises with k: the last k where it is < alpha.
    lo = -1, hi = runs;
    while (lo < hi) {
        const long mid = (lo + hi + 1) / 2;
        if (binomial_cdf(mid, runs, p0) < alpha) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    b.fail_to = lo;
    return b;
}

Judgement judge(const SequentialPlan& p, long passes, long runs) {
    const double c = look_confidence(p);
    Judgement j;
    j.lower = clopper_pearson_lower(passes, runs, c);
    j.upper = clopper_pearson_upper(passes, runs, c);
    const Boundary b = boundary(p.pass_probability, runs, c);
    if (passes >= b.pass_from) {
        j.decision = Decision::kPass;
    } else if (passes <= b.fail_to) {
        j.decision = Decision::kFail;
    } else if (runs >= p.max_runs) {
        j.decision = Decision::kUndecided;
    }
    return j;
}

}  // namespace hilbench::stats
