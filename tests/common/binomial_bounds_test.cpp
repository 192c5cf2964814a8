// The exact binomial bounds of a verdict over seeds, against an independent
// implementation: the reference values are scipy 1.10's beta.ppf (the
// Clopper-Pearson bounds are quantiles of a beta distribution) and
// binom.cdf, computed once and written here; and against the closed forms
// at the edges (k = n: lower = (1 - c)^(1/n); k = 0: upper = 1 - (1 - c)^(1/n)).
#include <gtest/gtest.h>

#include <cmath>

#include "hilbench/common/stats.hpp"

using namespace hilbench;

namespace {
constexpr double kBoundTol = 1e-9;  // bisection and log-space summation, far below any verdict's resolution
}

TEST(BinomialBounds, ClopperPearsonMatchesTheBetaQuantiles) {
    struct Case {
        long k, n;
        double lower90, upper90;  // scipy.stats.beta.ppf(0.1, k, n-k+1), beta.ppf(0.9, k+1, n-k)
    } cases[] = {
        {8, 10, 0.5503961113264141, 0.9454713800023292},
        {95, 100, 0.9092285303859299, 0.9754796396211219},
        {190, 200, 0.9240102118265292, 0.9686732680281226},
        {3, 20, 0.05641789624311603, 0.3041868114074787},
    };
    for (const auto& c : cases) {
        EXPECT_NEAR(stats::clopper_pearson_lower(c.k, c.n, 0.9), c.lower90, kBoundTol) << c.k << "/" << c.n;
        EXPECT_NEAR(stats::clopper_pearson_upper(c.k, c.n, 0.9), c.upper90, kBoundTol) << c.k << "/" << c.n;
    }
}

TEST(BinomialBounds, TheEdgesHaveTheirClosedForms) {
    for (long n : {1L, 10L, 45L, 300L}) {
        for (double conf : {0.9, 0.95, 0.99}) {
            EXPECT_NEAR(stats::clopper_pearson_lower(n, n, conf), std::pow(1 - conf, 1.0 / static_cast<double>(n)),
                        kBoundTol);
            EXPECT_NEAR(stats::clopper_pearson_upper(0, n, conf), 1 - std::pow(1 - conf, 1.0 / static_cast<double>(n)),
                        kBoundTol);
            EXPECT_EQ(stats::clopper_pearson_lower(0, n, conf), 0.0);
            EXPECT_EQ(stats::clopper_pearson_upper(n, n, conf), 1.0);
        }
    }
    // 45 passes of 45 show p >= 0.95 at 90 %; 44 do not.
    EXPECT_GE(stats::clopper_pearson_lower(45, 45, 0.9), 0.95);
    EXPECT_LT(stats::clopper_pearson_lower(44, 44, 0.9), 0.95);
}

TEST(BinomialBounds, QuantileRanksMatchTheBinomialCdf) {
    // The smallest r with binom.cdf(r - 1, n, q) >= c (scipy), 0 when none.
    EXPECT_EQ(stats::quantile_upper_bound_rank(100, 0.95, 0.9), 99);
    EXPECT_EQ(stats::quantile_upper_bound_rank(59, 0.95, 0.95), 59);
    EXPECT_EQ(stats::quantile_upper_bound_rank(45, 0.95, 0.9), 45);
    EXPECT_EQ(stats::quantile_upper_bound_rank(20, 0.95, 0.9), 0) << "20 samples cannot bound the 95th percentile";
    EXPECT_NEAR(stats::binomial_cdf(3, 10, 0.5), 176.0 / 1024.0, 1e-15);
    EXPECT_EQ(stats::binomial_cdf(-1, 10, 0.5), 0.0);
    EXPECT_EQ(stats::binomial_cdf(10, 10, 0.5), 1.0);
}

TEST(BinomialBounds, TheTextbookExactIntervals) {
    // Exact (Clopper-Pearson) two-sided 95 % intervals as binomial tables
    // print them, to four decimals: each end is a one-sided 97.5 % bound.
    constexpr double kPrinted = 5e-5;
    struct Case {
        long k, n;
        double lo, hi;
    } cases[] = {{5, 10, 0.1871, 0.8129}, {1, 10, 0.0025, 0.4450}, {0, 10, 0.0, 0.3085}};
    for (const auto& c : cases) {
        EXPECT_NEAR(stats::clopper_pearson_lower(c.k, c.n, 0.975), c.lo, kPrinted) << c.k << "/" << c.n;
        EXPECT_NEAR(stats::clopper_pearson_upper(c.k, c.n, 0.975), c.hi, kPrinted) << c.k << "/" << c.n;
    }
}
