#pragma once
// Percentiles of a stream in constant memory: a histogram with buckets 1 %
// wide on a log scale from 0.01 to 1e9 (about 2 800 buckets, 22 kB), so a
// 24-hour run's latency figures need no list of every sample. A reported
// percentile is the upper edge of its bucket, clamped to the largest sample
// seen: at most 1 % above the exact nearest-rank value; max and count are
// exact.
#include <cstdint>
#include <vector>

namespace hilbench::stats {

class StreamingQuantiles {
public:
    StreamingQuantiles();
    void add(double v);
    [[nodiscard]] std::uint64_t count() const { return n_; }
    [[nodiscard]] bool empty() const { return n_ == 0; }
    [[nodiscard]] double max() const { return n_ ? max_ : 0.0; }
    // Nearest rank, as stats::percentile, to within one bucket (1 %).
    [[nodiscard]] double percentile(double p) const;

private:
    [[nodiscard]] std::size_t bucket(double v) const;
    [[nodiscard]] double upper_edge(std::size_t b) const;
    std::vector<std::uint64_t> counts_;
    std::uint64_t n_ = 0;
    double max_ = 0;
};

}  // namespace hilbench::stats
