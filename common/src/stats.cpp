#include "hilbench/common/stats.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench::stats {

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const double rank = std::ceil(p * static_cast<double>(v.size())) - 1;
    const auto i = static_cast<std::size_t>(std::clamp(rank, 0.0, static_cast<double>(v.size() - 1)));
    return v[i];
}

double binomial_cdf(long k, long n, double p) {
    if (k < 0) return 0.0;
    if (k >= n) return 1.0;
    if (p <= 0.0) return 1.0;
    if (p >= 1.0) return 0.0;
    const double lp = std::log(p), lq = std::log1p(-p);
    const double lgn = std::lgamma(static_cast<double>(n) + 1.0);
    double sum = 0.0;
    for (long i = 0; i <= k; ++i) {
        const double di = static_cast<double>(i);
        sum += std::exp(lgn - std::lgamma(di + 1.0) - std::lgamma(static_cast<double>(n - i) + 1.0) + di * lp +
                        static_cast<double>(n - i) * lq);
    }
    return std::min(sum, 1.0);
}

namespace {

// The p in [0, 1] where f (monotone) crosses target, by bisection to 1e-12.
template <class F>
double solve(F f, double target, bool increasing) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((f(mid) < target) == increasing ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

double clopper_pearson_lower(long k, long n, double confidence) {
    if (k <= 0) return 0.0;
    // The p at which k or more successes have probability 1 - confidence.
    return solve([&](double p) { return 1.0 - binomial_cdf(k - 1, n, p); }, 1.0 - confidence, true);
}

double clopper_pearson_upper(long k, long n, double confidence) {
    if (k >= n) return 1.0;
    // The p at which k or fewer successes have probability 1 - confidence.
    return solve([&](double p) { return binomial_cdf(k, n, p); }, 1.0 - confidence, false);
}

long quantile_upper_bound_rank(long n, double q, double confidence) {
    for (long r = 1; r <= n; ++r) {
        if (binomial_cdf(r - 1, n, q) >= confidence) return r;
    }
    return 0;
}

}  // namespace hilbench::stats
