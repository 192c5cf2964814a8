#pragma once
// Order statistics for the latency and jitter figures.
#include <vector>

namespace hilbench::stats {

// The p-quantile (0 <= p <= 1) by the nearest-rank method: the smallest
// sample with at least p of the samples at or below it; 0 for no samples.
double percentile(std::vector<double> samples, double p);

}  // namespace hilbench::stats
