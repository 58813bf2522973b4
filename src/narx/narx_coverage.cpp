// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx/narx_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

namespace velbench::narx {

int BinAxis::Index(double x) const {
  if (!(x >= lower && x <= upper())) return -1;
  const int k = static_cast<int>(std::floor((x - lower) / width));
  return std::clamp(k, 0, bins - 1);  // the clamp puts x == upper (and rounding) into the range
}

BinAxis BinAxis::Covering(double min, double max, double width) {
  if (!(width > 0.0)) throw std::invalid_argument("coverage: bin width must be > 0");
  BinAxis a;
  a.width = width;
  a.lower = std::floor(min / width) * width;
  a.bins = std::max(1, static_cast<int>(std::ceil((max - a.lower) / width)));
  return a;
}

int OccupancyGrid::occupied_cells() const {
  return static_cast<int>(std::count_if(counts.begin(), counts.end(), [](long long c) { return c > 0; }));
}

namespace {

// NumPy's default ("linear"): position (n - 1) p / 100 between the order statistics.
double PercentileOfSorted(const std::vector<double>& sorted, double pct) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * pct / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

SignalCoverage Describe(const char* signal, const char* unit, const std::vector<double>& x) {
  SignalCoverage s;
  s.signal = signal;
  s.unit = unit;
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  for (std::size_t k = 0; k < kCoveragePercentiles.size(); ++k)
    s.percentiles[k] = PercentileOfSorted(sorted, kCoveragePercentiles[k]);
  return s;
}

Histogram Count(const std::vector<double>& x, double min, double max, double width) {
  Histogram h;
  h.axis = BinAxis::Covering(min, max, width);
  h.counts.assign(static_cast<std::size_t>(h.axis.bins), 0);
  for (double v : x) ++h.counts[static_cast<std::size_t>(h.axis.Index(v))];
  return h;
}

// One entry per signal of NarxCoverage::signals, with the record's column.
struct Column {
  const char* signal;
  const char* unit;
  const std::vector<double> NarxData::*values;
};
constexpr std::array<Column, 4> kColumns = {{{"pedal_pct", "%", &NarxData::pedal_pct},
                                             {"me_nm", "N*m", &NarxData::me_nm},
                                             {"vx_m_s", "m/s", &NarxData::vx_m_s},
                                             {"omega_rad_s", "rad/s", &NarxData::omega_rad_s}}};

// "validation me_nm max 230 N*m is above the training max 210 N*m by 20 N*m"
std::string RangeWarning(const RangeExcess& r, bool below) {
  const char* bound = below ? "min" : "max";
  char buf[256];
  std::snprintf(buf, sizeof buf, "validation %s %s %.4g %s is %s the training %s %.4g %s by %.4g %s", r.signal.c_str(),
                bound, below ? r.validation_min : r.validation_max, r.unit.c_str(), below ? "below" : "above", bound,
                below ? r.train_min : r.train_max, r.unit.c_str(), below ? r.below : r.above, r.unit.c_str());
  return buf;
}

}  // namespace

NarxCoverage ComputeCoverage(const NarxData& data, const NarxCoverageOptions& options) {
  if (data.size() == 0) throw std::invalid_argument("coverage: the record '" + data.name + "' has no samples");
  NarxCoverage c;
  c.name = data.name;
  c.samples = data.size();
  c.duration_s = static_cast<double>(data.size()) * data.sample_period_s;
  c.options = options;
  for (std::size_t k = 0; k < kColumns.size(); ++k)
    c.signals[k] = Describe(kColumns[k].signal, kColumns[k].unit, data.*kColumns[k].values);
  const SignalCoverage& pedal = c.signals[0];
  const SignalCoverage& me = c.signals[1];
  c.pedal_histogram = Count(data.pedal_pct, pedal.min, pedal.max, options.histogram_pedal_pct);
  c.me_histogram = Count(data.me_nm, me.min, me.max, options.histogram_me_nm);
  OccupancyGrid& g = c.grid;
  g.pedal_pct = BinAxis::Covering(pedal.min, pedal.max, options.grid_pedal_pct);
  g.me_nm = BinAxis::Covering(me.min, me.max, options.grid_me_nm);
  g.counts.assign(static_cast<std::size_t>(g.pedal_pct.bins) * static_cast<std::size_t>(g.me_nm.bins), 0);
  for (std::size_t t = 0; t < data.size(); ++t)
    ++g.counts[static_cast<std::size_t>(g.pedal_pct.Index(data.pedal_pct[t])) * static_cast<std::size_t>(g.me_nm.bins) +
               static_cast<std::size_t>(g.me_nm.Index(data.me_nm[t]))];
  return c;
}

NarxCoverageComparison CompareCoverage(const NarxCoverage& train, const NarxData& validation) {
  if (validation.size() == 0)
    throw std::invalid_argument("coverage: the validation record '" + validation.name + "' has no samples");
  NarxCoverageComparison out;
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    const std::vector<double>& v = validation.*kColumns[k].values;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    RangeExcess r;
    r.signal = train.signals[k].signal;
    r.unit = train.signals[k].unit;
    r.train_min = train.signals[k].min;
    r.train_max = train.signals[k].max;
    r.validation_min = *lo;
    r.validation_max = *hi;
    r.below = std::max(0.0, r.train_min - r.validation_min);
    r.above = std::max(0.0, r.validation_max - r.train_max);
    if (r.below > 0.0) out.warnings.push_back(RangeWarning(r, true));
    if (r.above > 0.0) out.warnings.push_back(RangeWarning(r, false));
    out.ranges.push_back(r);
  }
  const OccupancyGrid& g = train.grid;
  for (std::size_t t = 0; t < validation.size(); ++t) {
    const int i = g.pedal_pct.Index(validation.pedal_pct[t]);
    const int j = g.me_nm.Index(validation.me_nm[t]);
    if (i < 0 || j < 0 || g.at(i, j) == 0) ++out.unseen_cell_samples;
  }
  out.unseen_cell_fraction = static_cast<double>(out.unseen_cell_samples) / static_cast<double>(validation.size());
  if (out.unseen_cell_samples > 0 && out.unseen_cell_fraction > train.options.max_unseen_cell_fraction) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%.2f %% of the validation samples (%lld) lie in (pedal_pct, me_nm) cells of %g %% x %g N*m without "
                  "a training sample",
                  100.0 * out.unseen_cell_fraction, out.unseen_cell_samples, train.options.grid_pedal_pct,
                  train.options.grid_me_nm);
    out.warnings.emplace_back(buf);
  }
  return out;
}

}  // namespace velbench::narx
