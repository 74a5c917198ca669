#include "fabric/client/histogram.h"

#include <algorithm>
#include <cmath>

namespace fabric::client {

DurationHistogram::DurationHistogram(std::int64_t bin_ns, int num_bins)
    : bin_ns_(bin_ns > 0 ? bin_ns : 1),
      bins_(static_cast<std::size_t>(std::max(num_bins, 1)) + 1, 0) {}

void DurationHistogram::Add(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  const std::size_t overflow = bins_.size() - 1;
  const std::size_t bin = std::min(static_cast<std::size_t>(ns / bin_ns_), overflow);
  ++bins_[bin];
  ++count_;
  sum_ns_ += ns;
  max_ns_ = std::max(max_ns_, ns);
}

void DurationHistogram::Clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  sum_ns_ = 0;
  max_ns_ = 0;
}

std::int64_t DurationHistogram::Percentile(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * count_));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      if (b == bins_.size() - 1) return max_ns_;
      return std::min<std::int64_t>(static_cast<std::int64_t>(b + 1) * bin_ns_, max_ns_);
    }
  }
  return max_ns_;
}

}  // namespace fabric::client
