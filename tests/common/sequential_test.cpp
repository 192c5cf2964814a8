// The sequential verdict's stated error rates, by simulation: a Bernoulli
// stub with a known pass probability p plays the seeds, the rule judges it
// at its looks, and the share of wrong decisions over many repetitions must
// stay within 1 - confidence (sequential.hpp). A rule that ignores the
// repeated looks (every look at the stated confidence) is planted to show
// the simulation catches an inflated error rate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hilbench/common/sequential.hpp"
#include "hilbench/common/stats.hpp"

using namespace hilbench;
using stats::Decision;

namespace {

constexpr int kRepetitions = 1000;
// The simulation's own uncertainty: a rate is "within alpha" unless the
// exact lower bound on it, at this confidence, lies above alpha.
constexpr double kSimulationConfidence = 0.999;

struct Tally {
    int pass = 0, fail = 0, undecided = 0;
    long runs = 0;  // summed over repetitions: the mean stop point
};

// The rule's boundaries at every look (judge() decides by the same ones:
// SequentialVerdict.BoundariesAreTheBoundsDecisions).
std::vector<stats::Boundary> boundaries(const stats::SequentialPlan& plan, double look_conf) {
    std::vector<stats::Boundary> b(static_cast<std::size_t>(plan.max_runs) + 1);
    for (long n = 1; n <= plan.max_runs; ++n) {
        if (stats::is_look(plan, n)) b[static_cast<std::size_t>(n)] = stats::boundary(plan.pass_probability, n, look_conf);
    }
    return b;
}

// Flies one verdict on the stub.
Decision fly(const stats::SequentialPlan& plan, const std::vector<stats::Boundary>& b, double p, std::mt19937_64& rng,
             long& runs) {
    std::bernoulli_distribution seed_passes(p);
    long passes = 0;
    for (runs = 1; runs <= plan.max_runs; ++runs) {
        passes += seed_passes(rng) ? 1 : 0;
        if (!stats::is_look(plan, runs)) continue;
        if (passes >= b[static_cast<std::size_t>(runs)].pass_from) return Decision::kPass;
        if (passes <= b[static_cast<std::size_t>(runs)].fail_to) return Decision::kFail;
    }
    runs = plan.max_runs;
    return Decision::kUndecided;
}

// look_conf < 0: the rule's own.
Tally simulate(const stats::SequentialPlan& plan, double p, std::uint64_t seed, double look_conf = -1) {
    std::mt19937_64 rng(seed);
    const auto b = boundaries(plan, look_conf < 0 ? stats::look_confidence(plan) : look_conf);
    Tally t;
    for (int i = 0; i < kRepetitions; ++i) {
        long runs = 0;
        switch (fly(plan, b, p, rng, runs)) {
            case Decision::kPass: ++t.pass; break;
            case Decision::kFail: ++t.fail; break;
            default: ++t.undecided; break;
        }
        t.runs += runs;
    }
    return t;
}

// The wrong decisions at p: pass when p < p0, fail when p >= p0.
int wrong(const stats::SequentialPlan& plan, double p, const Tally& t) {
    return p < plan.pass_probability ? t.pass : t.fail;
}

bool rate_within(int wrong_count, double alpha) {
    return stats::clopper_pearson_lower(wrong_count, kRepetitions, kSimulationConfidence) <= alpha;
}

}  // namespace

TEST(SequentialVerdict, ErrorRatesStayWithinTheStatedOnes) {
    // The shipped statistical scenarios' plan, and one with more, smaller looks.
    for (const stats::SequentialPlan plan : {stats::SequentialPlan{0.95, 0.9, 20, 200}, stats::SequentialPlan{0.95, 0.9, 5, 400},
                                             stats::SequentialPlan{0.9, 0.95, 50, 500}}) {
        const double alpha = 1 - plan.confidence;
        for (const double p : {0.90, 0.93, 0.95, 0.97, 0.99}) {
            const Tally t = simulate(plan, p, 0x5eed + static_cast<std::uint64_t>(p * 1000));
            const int w = wrong(plan, p, t);
            std::printf("p0 %.2f c %.2f batch %ld max %ld | p %.2f: pass %d fail %d undecided %d, mean stop %.0f runs\n",
                        plan.pass_probability, plan.confidence, plan.batch, plan.max_runs, p, t.pass, t.fail,
                        t.undecided, static_cast<double>(t.runs) / kRepetitions);
            EXPECT_TRUE(rate_within(w, alpha)) << "p = " << p << ": " << w << " wrong of " << kRepetitions;
            EXPECT_EQ(t.pass + t.fail + t.undecided, kRepetitions);
        }
    }
}

TEST(SequentialVerdict, ClearCasesAreDecidedTheRightWay) {
    // Far from p0 the rule decides, and decides right, well before max_runs.
    const stats::SequentialPlan plan{0.95, 0.9, 20, 200};
    const Tally good = simulate(plan, 0.999, 1);
    EXPECT_GE(good.pass, 950);
    EXPECT_LE(static_cast<double>(good.runs) / kRepetitions, 120.0);
    const Tally bad = simulate(plan, 0.7, 2);
    EXPECT_GE(bad.fail, 990);
    EXPECT_LE(static_cast<double>(bad.runs) / kRepetitions, 40.0);
}

TEST(SequentialVerdict, ThePlantedUncorrectedRuleIsCaught) {
    // Every look at the stated confidence: with 80 looks a p exactly at p0 is
    // failed far more often than 1 - c, and the check above says so.
    const stats::SequentialPlan plan{0.95, 0.9, 5, 400};
    const Tally t = simulate(plan, 0.95, 3, plan.confidence);
    std::printf("uncorrected, p = p0: fail %d of %d\n", t.fail, kRepetitions);
    EXPECT_FALSE(rate_within(t.fail, 1 - plan.confidence));
    // The rule itself on the same stub stays within.
    EXPECT_TRUE(rate_within(simulate(plan, 0.95, 3).fail, 1 - plan.confidence));
}

TEST(SequentialVerdict, BoundariesAreTheBoundsDecisions) {
    // judge()'s decision from the cdf at p0 is the one the Clopper-Pearson
    // bounds it reports would give, at every count of a few looks.
    const stats::SequentialPlan plan{0.95, 0.9, 20, 200};
    for (long n : {20L, 60L, 100L, 200L}) {
        for (long k = 0; k <= n; ++k) {
            const auto j = stats::judge(plan, k, n);
            const Decision by_bounds = j.lower >= plan.pass_probability ? Decision::kPass
                                       : j.upper < plan.pass_probability ? Decision::kFail
                                       : n == plan.max_runs              ? Decision::kUndecided
                                                                         : Decision::kPending;
            // The bisection's 1e-12 can only matter exactly at p0.
            if (std::abs(j.lower - plan.pass_probability) > 1e-9 && std::abs(j.upper - plan.pass_probability) > 1e-9) {
                EXPECT_EQ(j.decision, by_bounds) << k << " of " << n;
            }
        }
    }
}

TEST(SequentialVerdict, LooksAndJudgementsAtTheEdges) {
    const stats::SequentialPlan plan{0.95, 0.9, 20, 50};
    EXPECT_EQ(stats::looks(plan), 3);
    EXPECT_NEAR(stats::look_confidence(plan), 1 - 0.1 / 3, 1e-15);
    EXPECT_TRUE(stats::is_look(plan, 20));
    EXPECT_TRUE(stats::is_look(plan, 50));
    EXPECT_FALSE(stats::is_look(plan, 45));
    EXPECT_EQ(stats::next_look(plan, 0), 20);
    EXPECT_EQ(stats::next_look(plan, 40), 50);
    // 20 of 20 is not yet enough for 0.95 (lower = (1/30)^(1/20) = 0.844).
    const auto j20 = stats::judge(plan, 20, 20);
    EXPECT_EQ(j20.decision, Decision::kPending);
    EXPECT_NEAR(j20.lower, std::pow(0.1 / 3, 1.0 / 20), 1e-9);
    // 15 of 20: the upper bound is below 0.95, a fail.
    EXPECT_EQ(stats::judge(plan, 15, 20).decision, Decision::kFail);
    // 49 of 50 at the last look: neither bound settles it.
    EXPECT_EQ(stats::judge(plan, 49, 50).decision, Decision::kUndecided);
    EXPECT_EQ(enum_name(stats::kDecisionNames, Decision::kUndecided), std::string("undecided"));
}
