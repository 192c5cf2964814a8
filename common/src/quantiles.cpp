#include "hilbench/common/quantiles.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench::stats {
namespace {

constexpr double kLow = 0.01;    // bucket 0 holds everything at or below this
constexpr double kHigh = 1e9;    // the last bucket holds everything above this
const double kLogStep = std::log(1.01);

}  // namespace

StreamingQuantiles::StreamingQuantiles()
    : counts_(static_cast<std::size_t>(std::ceil(std::log(kHigh / kLow) / kLogStep)) + 2, 0) {}

std::size_t StreamingQuantiles::bucket(double v) const {
    if (!(v > kLow)) return 0;
    if (v > kHigh) return counts_.size() - 1;
    const auto b = static_cast<std::size_t>(std::ceil(std::log(v / kLow) / kLogStep));
    return std::min(b, counts_.size() - 2);
}

double StreamingQuantiles::upper_edge(std::size_t b) const {
    if (b + 1 >= counts_.size()) return max_;
    return kLow * std::exp(static_cast<double>(b) * kLogStep);
}

void StreamingQuantiles::add(double v) {
    ++counts_[bucket(v)];
    max_ = n_ == 0 ? v : std::max(max_, v);
    ++n_;
}

double StreamingQuantiles::percentile(double p) const {
    if (n_ == 0) return 0;
    const double rank = std::clamp(std::ceil(p * static_cast<double>(n_)), 1.0, static_cast<double>(n_));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < counts_.size(); ++b) {
        seen += counts_[b];
        if (static_cast<double>(seen) >= rank) return std::min(upper_edge(b), max_);
    }
    return max_;
}

}  // namespace hilbench::stats
