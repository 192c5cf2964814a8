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

}  // namespace hilbench::stats
