// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx_coverage_report.hpp"

#include <string>

namespace velbench::app {
namespace {

// "p1" ... "p99" (snprintf: GCC 12's -Wrestrict misfires on "p" + std::to_string at -O3).
std::string PercentileKey(double pct) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "p%g", pct);
  return buf;
}

double Percent(long long count, std::size_t total) {
  return 100.0 * static_cast<double>(count) / static_cast<double>(total);
}

void PrintHistogram(std::FILE* out, const char* title, const char* unit, const narx::Histogram& h,
                    std::size_t samples) {
  std::fprintf(out, "  %s histogram (%g %s bins)\n", title, h.axis.width, unit);
  for (int k = 0; k < h.axis.bins; ++k) {
    const double lo = h.axis.lower + k * h.axis.width;
    const long long n = h.counts[static_cast<std::size_t>(k)];
    std::fprintf(out, "    [%7g, %7g%c %9lld %6.2f %%\n", lo, lo + h.axis.width, k + 1 == h.axis.bins ? ']' : ')', n,
                 Percent(n, samples));
  }
}

// Rows: M_e from the top bin down (as in a scatter plot); columns: pedal bins.
void PrintGrid(std::FILE* out, const narx::NarxCoverage& c, const narx::NarxCoverage* train) {
  const narx::OccupancyGrid& g = c.grid;
  std::fprintf(out, "  SD-vs-M_e occupancy (samples per cell of %g %% x %g N*m; '.' empty%s)\n", g.pedal_pct.width,
               g.me_nm.width, train ? ", '*' no training sample" : "");
  std::fprintf(out, "    %-13s", "M_e \\ SD %");
  for (int i = 0; i < g.pedal_pct.bins; ++i) std::fprintf(out, " %6g ", g.pedal_pct.lower + i * g.pedal_pct.width);
  std::fprintf(out, "\n");
  for (int j = g.me_nm.bins - 1; j >= 0; --j) {
    const double me_lo = g.me_nm.lower + j * g.me_nm.width;
    std::fprintf(out, "    [%5g, %5g)", me_lo, me_lo + g.me_nm.width);
    for (int i = 0; i < g.pedal_pct.bins; ++i) {
      const long long n = g.at(i, j);
      // Looked up by the cell centre: the bins of both records are aligned (multiples of the width).
      bool unseen = false;
      if (train && n > 0) {
        const int ti = train->grid.pedal_pct.Index(g.pedal_pct.lower + (i + 0.5) * g.pedal_pct.width);
        const int tj = train->grid.me_nm.Index(me_lo + 0.5 * g.me_nm.width);
        unseen = ti < 0 || tj < 0 || train->grid.at(ti, tj) == 0;
      }
      if (n == 0)
        std::fprintf(out, " %6s ", ".");
      else
        std::fprintf(out, " %6lld%c", n, unseen ? '*' : ' ');
    }
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "    %d of %d cells occupied\n", g.occupied_cells(), g.pedal_pct.bins * g.me_nm.bins);
}

nlohmann::json AxisJson(const narx::BinAxis& a) { return {{"lower", a.lower}, {"width", a.width}, {"bins", a.bins}}; }

nlohmann::json HistogramJson(const narx::Histogram& h) { return {{"axis", AxisJson(h.axis)}, {"counts", h.counts}}; }

// One row per pedal bin, one column per moment bin.
nlohmann::json GridCountsJson(const narx::OccupancyGrid& g) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < g.pedal_pct.bins; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < g.me_nm.bins; ++j) row.push_back(g.at(i, j));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

void PrintCoverageRanges(std::FILE* out, const narx::NarxCoverage& c) {
  std::fprintf(out, "  %-12s %-5s %9s", "signal", "unit", "min");
  for (double p : narx::kCoveragePercentiles) std::fprintf(out, " %8s", PercentileKey(p).c_str());
  std::fprintf(out, " %9s %9s\n", "max", "mean");
  for (const narx::SignalCoverage& s : c.signals) {
    std::fprintf(out, "  %-12s %-5s %9.3f", s.signal.c_str(), s.unit.c_str(), s.min);
    for (double v : s.percentiles) std::fprintf(out, " %8.3f", v);
    std::fprintf(out, " %9.3f %9.3f\n", s.max, s.mean);
  }
}

void PrintCoverageReport(std::FILE* out, const narx::NarxCoverage& c, const narx::NarxCoverage* train) {
  std::fprintf(out, "coverage of %s: %zu samples (%.1f s)\n", c.name.c_str(), c.samples, c.duration_s);
  PrintCoverageRanges(out, c);
  PrintHistogram(out, "pedal SD", "%", c.pedal_histogram, c.samples);
  PrintHistogram(out, "M_e", "N*m", c.me_histogram, c.samples);
  PrintGrid(out, c, train);
}

void PrintCoverageComparison(std::FILE* out, const narx::NarxCoverageComparison& c) {
  std::fprintf(out, "  validation vs training range\n");
  for (const narx::RangeExcess& r : c.ranges) {
    std::fprintf(out, "    %-12s training %9.3f .. %9.3f %-5s validation %9.3f .. %9.3f%s\n", r.signal.c_str(),
                 r.train_min, r.train_max, r.unit.c_str(), r.validation_min, r.validation_max,
                 r.below > 0.0 || r.above > 0.0 ? "   OUTSIDE" : "   inside");
  }
  std::fprintf(out, "    (SD, M_e) cells without training samples: %lld validation samples (%.2f %%)\n",
               c.unseen_cell_samples, 100.0 * c.unseen_cell_fraction);
  if (c.warnings.empty()) std::fprintf(out, "    no coverage warnings\n");
  for (const std::string& w : c.warnings) std::fprintf(out, "    WARNING: %s\n", w.c_str());
}

void WarnCoverage(const narx::NarxCoverageComparison& c) {
  for (const std::string& w : c.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

nlohmann::json CoverageJson(const narx::NarxCoverage& c) {
  nlohmann::json signals = nlohmann::json::object();
  for (const narx::SignalCoverage& s : c.signals) {
    nlohmann::json pct = nlohmann::json::object();
    for (std::size_t k = 0; k < s.percentiles.size(); ++k)
      pct[PercentileKey(narx::kCoveragePercentiles[k])] = s.percentiles[k];
    signals[s.signal] = {{"unit", s.unit}, {"min", s.min}, {"max", s.max}, {"mean", s.mean}, {"percentiles", pct}};
  }
  return {{"name", c.name},
          {"samples", c.samples},
          {"duration_s", c.duration_s},
          {"signals", signals},
          {"histograms", {{"pedal_pct", HistogramJson(c.pedal_histogram)}, {"me_nm", HistogramJson(c.me_histogram)}}},
          {"grid",
           {{"pedal_pct", AxisJson(c.grid.pedal_pct)},
            {"me_nm", AxisJson(c.grid.me_nm)},
            {"counts", GridCountsJson(c.grid)},
            {"occupied_cells", c.grid.occupied_cells()}}}};
}

nlohmann::json CoverageComparisonJson(const narx::NarxCoverageComparison& c) {
  nlohmann::json ranges = nlohmann::json::object();
  for (const narx::RangeExcess& r : c.ranges) {
    ranges[r.signal] = {{"unit", r.unit},
                        {"train_min", r.train_min},
                        {"train_max", r.train_max},
                        {"validation_min", r.validation_min},
                        {"validation_max", r.validation_max},
                        {"below", r.below},
                        {"above", r.above}};
  }
  return {{"ranges", ranges},
          {"unseen_cell_samples", c.unseen_cell_samples},
          {"unseen_cell_fraction", c.unseen_cell_fraction},
          {"warnings", c.warnings}};
}

}  // namespace velbench::app
