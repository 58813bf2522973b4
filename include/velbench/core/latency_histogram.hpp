// SPDX-License-Identifier: Apache-2.0
#pragma once
// A fixed-size histogram of durations for the real-time code: the rt loop's wake-up latency and
// compute time (rt/rt_loop.hpp) and the drives' round trip (drive/udp_drive_bench.hpp) are
// recorded every period (10 kHz), so recording must be O(1), lock-free and allocation-free.
// All storage is allocated (and zeroed, so its pages are touched before mlockall) in the
// constructor; Record, Merge and Reset never allocate.
//
// Bins are `bin_ns` wide from 0 to `bins * bin_ns` (default 1 µs bins up to 10 ms); a value at or
// above the range only counts in `overflow()`; the exact maximum, minimum and sum are kept for
// every value, so max() and mean() are exact even for overflows.
//
// Percentiles are quantised to the bin width and conservative: Percentile(q) is the upper edge of
// the bin that holds the ceil(q*count)-th smallest value (never below the true order statistic,
// at most one bin above it), capped at the exact max(). A rank that falls among the overflows
// returns max() (all we know is "at least the range").
//
// Usage:
//   LatencyHistogram h;                         // 10,000 x 1 µs bins, 80 kB
//   h.Record(wake_ns - deadline_ns);            // negative values count as 0
//   std::int64_t p99 = h.Percentile(0.99);      // ns
//   LatencySummary s = h.Summarize();           // p50/p99/p99.9/max/mean/count in one pass
//   total.Merge(h);  h.Reset();                 // same geometry required
//
// Not thread-safe: one writer; other threads read a published LatencySummary (see RtLoop).

#include <cstdint>
#include <vector>

namespace velbench::core {

struct LatencyHistogramOptions {
  std::int64_t bin_ns = 1000;  ///< bin width (1 µs: finer than any Linux wake-up jitter we care about)
  int bins = 10000;            ///< range = bins * bin_ns (10 ms: 100 periods at 10 kHz)
};

/// What the statistics consumers need, trivially copyable (published across threads).
struct LatencySummary {
  std::int64_t count = 0;
  std::int64_t p50_ns = 0, p99_ns = 0, p999_ns = 0;
  std::int64_t min_ns = 0, max_ns = 0;  ///< exact; 0 when empty
  double mean_ns = 0.0;                 ///< exact; 0 when empty
  std::int64_t overflow = 0;            ///< values at or above the histogram range
};

class LatencyHistogram {
 public:
  /// Throws std::invalid_argument unless bin_ns >= 1 and bins >= 1.
  explicit LatencyHistogram(const LatencyHistogramOptions& options = {});

  void Record(std::int64_t ns) {
    if (ns < 0) ns = 0;  // a clock that never runs backwards cannot wake early; guard anyway
    const std::int64_t bin = ns / bin_ns_;
    if (bin < static_cast<std::int64_t>(counts_.size())) {
      ++counts_[static_cast<std::size_t>(bin)];
    } else {
      ++overflow_;
    }
    if (count_ == 0 || ns < min_) min_ = ns;
    if (ns > max_) max_ = ns;
    sum_ += ns;
    ++count_;
  }

  /// q in [0, 1] (clamped); 0 when empty. See the header comment for the exact definition.
  std::int64_t Percentile(double q) const;
  /// p50, p99, p99.9, min, max, mean, count, overflow in one scan that stops at the max's bin.
  LatencySummary Summarize() const;

  /// Adds `other`'s counts. Throws std::invalid_argument if the bin geometry differs.
  void Merge(const LatencyHistogram& other);
  void Reset();

  std::int64_t count() const { return count_; }
  std::int64_t overflow() const { return overflow_; }
  std::int64_t max() const { return max_; }
  std::int64_t min() const { return count_ == 0 ? 0 : min_; }
  double mean() const { return count_ == 0 ? 0.0 : static_cast<double>(sum_) / static_cast<double>(count_); }
  std::int64_t bin_ns() const { return bin_ns_; }
  int bins() const { return static_cast<int>(counts_.size()); }
  std::int64_t range_ns() const { return bin_ns_ * static_cast<std::int64_t>(counts_.size()); }
  /// Count of bin i, [i*bin_ns, (i+1)*bin_ns).
  std::int64_t bin_count(int i) const { return counts_[static_cast<std::size_t>(i)]; }

 private:
  // The value reported for a rank (1-based) found in bin `bin`, or among the overflows.
  std::int64_t ValueForBin(std::int64_t bin) const;

  std::int64_t bin_ns_;
  std::vector<std::int64_t> counts_;
  std::int64_t overflow_ = 0;
  std::int64_t count_ = 0;
  std::int64_t min_ = 0, max_ = 0;
  std::int64_t sum_ = 0;  // ns; 9.2e18 ns = 292 years of summed latency, no overflow in practice
};

}  // namespace velbench::core
