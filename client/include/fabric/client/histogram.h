// A fixed-bin histogram of durations, for percentiles measured inside the real-time loop
// without storing samples: Add is O(1) and allocation-free; the bins are allocated once.
#pragma once

#include <cstdint>
#include <vector>

namespace fabric::client {

class DurationHistogram {
 public:
  // Bins of `bin_ns` from 0 to bin_ns * num_bins; longer samples land in an overflow bin whose
  // percentile reports the largest sample.
  DurationHistogram(std::int64_t bin_ns = 1000, int num_bins = 50000);

  void Add(std::int64_t ns) noexcept;
  // Empties it, keeping its bins (for a histogram of one interval after another).
  void Clear() noexcept;
  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  double mean_ns() const { return count_ ? static_cast<double>(sum_ns_) / count_ : 0.0; }
  // The upper edge of the bin holding the q-quantile (0 < q <= 1), ns: an upper bound within one
  // bin width; 0 when empty.
  std::int64_t Percentile(double q) const;

 private:
  std::int64_t bin_ns_;
  std::vector<std::uint64_t> bins_;  // (num_bins + 1), the last one is the overflow
  std::uint64_t count_ = 0;
  std::int64_t sum_ns_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace fabric::client
