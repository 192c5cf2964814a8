#pragma once
// Order statistics for the latency and jitter figures, and the exact
// binomial bounds a verdict over seeds is stated with.
#include <vector>

namespace hilbench::stats {

// The p-quantile (0 <= p <= 1) by the nearest-rank method: the smallest
// sample with at least p of the samples at or below it; 0 for no samples.
double percentile(std::vector<double> samples, double p);

// P(X <= k) for X ~ Binomial(n, p), summed exactly in log space.
double binomial_cdf(long k, long n, double p);

// One-sided Clopper-Pearson bounds on a probability from k successes in n
// trials: the probability is >= lower (or <= upper) with `confidence`.
// lower is 0 for k = 0, upper is 1 for k = n. Requires 0 <= k <= n, n >= 1
// and 0 < confidence < 1.
double clopper_pearson_lower(long k, long n, double confidence);
double clopper_pearson_upper(long k, long n, double confidence);

// Distribution-free bound on a quantile from n samples: the smallest rank
// r (1-based, the r-th smallest sample) such that the q-quantile lies at or
// below that sample with `confidence`, i.e. P(Binomial(n, q) <= r - 1) >=
// confidence. 0 when n samples are too few for any rank to do.
long quantile_upper_bound_rank(long n, double q, double confidence);

}  // namespace hilbench::stats
