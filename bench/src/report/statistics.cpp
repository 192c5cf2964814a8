#include "report/statistics.hpp"

#include <cstdio>

namespace hilbench::bench {
namespace {

std::string g(double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

std::string percent(double p) { return g(100 * p) + " %"; }

}  // namespace

std::string claim_text(const CheckStatistics& c, const StatisticsSummary& s) {
    const std::string cond = c.name + (c.min_limit ? " >= " : " <= ") + g(c.limit) + (c.unit.empty() ? "" : " " + c.unit);
    std::string t = cond + " with probability >= " + g(s.pass_probability) + ", at " + percent(s.confidence) + " confidence: ";
    const std::string counts = std::to_string(c.passes) + " of " + std::to_string(c.runs) + " runs passed";
    if (c.decision == "withheld") {
        return cond + ": withheld; all " + std::to_string(s.runs) +
               " runs came out identical in every check value and metric, so they are one sample, not " +
               std::to_string(s.runs) + " (the seed keys vary nothing this outcome depends on)";
    }
    if (c.decision == "pass") {
        t += "shown; " + counts + ", lower bound " + g(c.lower_bound) + " >= " + g(s.pass_probability);
    } else if (c.decision == "fail") {
        t += "refuted; " + counts + ", upper bound " + g(c.upper_bound) + " < " + g(s.pass_probability);
    } else {
        t += "undecided; " + counts + ", bounds [" + g(c.lower_bound) + ", " + g(c.upper_bound) + "] hold " +
             g(s.pass_probability);
    }
    t += " (each look at " + g(s.look_confidence) + ")";
    if (c.quantile_bound) {
        t += "; the " + g(100 * c.quantile) + "th percentile of " + c.name + " is " + (c.min_limit ? ">= " : "<= ") +
             g(*c.quantile_bound) + (c.unit.empty() ? "" : " " + c.unit) + " at " + percent(s.confidence) +
             " confidence (order statistic " + std::to_string(c.quantile_rank) + " of " + std::to_string(c.values.size()) +
             ")";
    } else if (!c.values.empty()) {
        t += "; " + std::to_string(c.values.size()) + " runs are too few to bound its " + g(100 * c.quantile) +
             "th percentile";
    }
    return t;
}

}  // namespace hilbench::bench
