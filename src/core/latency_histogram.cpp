// SPDX-License-Identifier: Apache-2.0
// The fixed-size duration histogram (latency_histogram.hpp).
#include "velbench/core/latency_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace velbench::core {
namespace {

// 1-based rank of the q-quantile among n values: ceil(q*n), at least 1. The small tolerance keeps
// q*n that should be an integer (0.99 * 1000) from rounding up to the next rank.
std::int64_t Rank(double q, std::int64_t n) {
  q = std::clamp(q, 0.0, 1.0);
  const double r = q * static_cast<double>(n);
  const double nearest = std::round(r);
  const double k = std::abs(r - nearest) <= 1e-9 * std::max(1.0, r) ? nearest : std::ceil(r);
  return std::clamp(static_cast<std::int64_t>(k), std::int64_t{1}, n);
}

}  // namespace

LatencyHistogram::LatencyHistogram(const LatencyHistogramOptions& options) : bin_ns_(options.bin_ns) {
  if (options.bin_ns < 1) throw std::invalid_argument("LatencyHistogram: bin_ns must be >= 1");
  if (options.bins < 1) throw std::invalid_argument("LatencyHistogram: bins must be >= 1");
  counts_.assign(static_cast<std::size_t>(options.bins), 0);
}

std::int64_t LatencyHistogram::ValueForBin(std::int64_t bin) const {
  if (bin >= static_cast<std::int64_t>(counts_.size())) return max_;
  return std::min((bin + 1) * bin_ns_, max_);
}

std::int64_t LatencyHistogram::Percentile(double q) const {
  if (count_ == 0) return 0;
  const std::int64_t rank = Rank(q, count_);
  std::int64_t cumulative = 0;
  const std::int64_t last = std::min<std::int64_t>(max_ / bin_ns_, static_cast<std::int64_t>(counts_.size()) - 1);
  for (std::int64_t i = 0; i <= last; ++i) {
    cumulative += counts_[static_cast<std::size_t>(i)];
    if (cumulative >= rank) return ValueForBin(i);
  }
  return max_;  // the rank is among the overflows
}

LatencySummary LatencyHistogram::Summarize() const {
  LatencySummary s;
  s.count = count_;
  s.overflow = overflow_;
  if (count_ == 0) return s;
  s.min_ns = min_;
  s.max_ns = max_;
  s.mean_ns = mean();
  const std::int64_t ranks[3] = {Rank(0.5, count_), Rank(0.99, count_), Rank(0.999, count_)};
  std::int64_t* out[3] = {&s.p50_ns, &s.p99_ns, &s.p999_ns};
  for (auto* o : out) *o = max_;  // stays so for ranks among the overflows
  // The RT thread summarises every few hundred milliseconds: stopping at the max's bin keeps
  // this to a few hundred bins for typical latencies instead of all 10,000.
  const std::int64_t last = std::min<std::int64_t>(max_ / bin_ns_, static_cast<std::int64_t>(counts_.size()) - 1);
  std::int64_t cumulative = 0;
  int found = 0;
  for (std::int64_t i = 0; i <= last && found < 3; ++i) {
    cumulative += counts_[static_cast<std::size_t>(i)];
    while (found < 3 && cumulative >= ranks[found]) *out[found++] = ValueForBin(i);
  }
  return s;
}

void LatencyHistogram::Merge(const LatencyHistogram& other) {
  if (other.bin_ns_ != bin_ns_ || other.counts_.size() != counts_.size()) {
    throw std::invalid_argument("LatencyHistogram::Merge: different bin geometry");
  }
  if (other.count_ == 0) return;
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
  overflow_ += other.overflow_;
  sum_ += other.sum_;
  count_ += other.count_;
}

void LatencyHistogram::Reset() {
  std::fill(counts_.begin(), counts_.end(), 0);
  overflow_ = count_ = min_ = max_ = sum_ = 0;
}

}  // namespace velbench::core
