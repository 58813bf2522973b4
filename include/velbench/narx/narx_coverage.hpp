// SPDX-License-Identifier: Apache-2.0
#pragma once
// Coverage of NARX identification data (spec ch5 §6.5 step 2 "check coverage", §11 B4, Fig 5.21):
// which operating points a record excites, and whether a validation record stays inside what the
// training record taught the model. A sigmoid network extrapolates poorly, so a validation fit on
// pedal or moment values the training never reached measures extrapolation, not identification.
//
// Per record (ComputeCoverage):
//   signals      pedal_pct, me_nm, vx_m_s, omega_rad_s (this order): min, max, mean and the
//                percentiles kCoveragePercentiles (linear interpolation between order statistics,
//                NumPy's default), so a single kick-down does not hide behind the max;
//   histograms   pedal SD and M_e in fixed-width bins (Fig 5.21 a-d);
//   grid         SD-vs-M_e occupancy, samples per coarse cell (the scatter of Fig 5.21 as a table).
// Bins are anchored at multiples of their width (bin k covers [k w, (k+1) w)), so the bins of two
// records line up; the record's maximum, when it sits exactly on an edge, goes into the last bin
// (pedal 100 % is in [90, 100] with 10 % bins, not in a bin of its own).
//
// Validation against training (CompareCoverage): per signal, how far the validation min/max go
// beyond the training min/max, and the validation samples whose (SD, M_e) cell holds no training
// sample. Both yield warnings (plain sentences naming the signal and the amounts).
//
// Usage:
//   NarxCoverage train_cov = ComputeCoverage(train);
//   NarxCoverageComparison c = CompareCoverage(train_cov, validation);
//   for (const std::string& w : c.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

#include <array>
#include <string>
#include <vector>

#include "velbench/narx/narx_data.hpp"

namespace velbench::narx {

inline constexpr std::array<double, 7> kCoveragePercentiles = {1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0};

struct NarxCoverageOptions {
  double histogram_pedal_pct = 5.0;  ///< pedal histogram bin width
  double histogram_me_nm = 10.0;     ///< M_e histogram bin width
  double grid_pedal_pct = 10.0;      ///< occupancy grid cell, pedal axis
  double grid_me_nm = 20.0;          ///< occupancy grid cell, moment axis
  /// Warn when more than this fraction of the validation samples lie in cells training never saw
  /// (0: any such sample warns).
  double max_unseen_cell_fraction = 0.0;
};

/// Fixed-width bins covering a record's range: bin k is [lower + k width, lower + (k+1) width).
struct BinAxis {
  double lower = 0.0, width = 1.0;
  int bins = 0;
  double upper() const { return lower + width * bins; }
  /// The bin of x, or -1 outside [lower, upper]; x == upper goes into the last bin.
  int Index(double x) const;
  /// Bins from floor(min / width) * width up to max (at least one).
  static BinAxis Covering(double min, double max, double width);
};

struct Histogram {
  BinAxis axis;
  std::vector<long long> counts;  ///< per bin; they sum to the record's samples
};

/// Samples per (pedal, moment) cell; counts[i * me_nm.bins + j] for pedal bin i, moment bin j.
struct OccupancyGrid {
  BinAxis pedal_pct, me_nm;
  std::vector<long long> counts;
  long long at(int pedal_bin, int me_bin) const {
    return counts[static_cast<std::size_t>(pedal_bin) * static_cast<std::size_t>(me_nm.bins) +
                  static_cast<std::size_t>(me_bin)];
  }
  int occupied_cells() const;
};

struct SignalCoverage {
  std::string signal;  ///< the CSV column name: pedal_pct, me_nm, vx_m_s, omega_rad_s
  std::string unit;    ///< "%", "N*m", "m/s", "rad/s"
  double min = 0.0, max = 0.0, mean = 0.0;
  std::array<double, kCoveragePercentiles.size()> percentiles{};  ///< at kCoveragePercentiles
};

struct NarxCoverage {
  std::string name;
  std::size_t samples = 0;
  double duration_s = 0.0;
  NarxCoverageOptions options;
  std::array<SignalCoverage, 4> signals;  ///< pedal_pct, me_nm, vx_m_s, omega_rad_s
  Histogram pedal_histogram, me_histogram;
  OccupancyGrid grid;
};

/// Throws std::invalid_argument for an empty record or a bin width that is not > 0.
NarxCoverage ComputeCoverage(const NarxData& data, const NarxCoverageOptions& options = {});

/// How far one validation signal goes beyond the training range (0 where it stays inside).
struct RangeExcess {
  std::string signal, unit;
  double train_min = 0.0, train_max = 0.0, validation_min = 0.0, validation_max = 0.0;
  double below = 0.0;  ///< train_min - validation_min when the validation goes lower, else 0
  double above = 0.0;  ///< validation_max - train_max when the validation goes higher, else 0
};

struct NarxCoverageComparison {
  std::vector<RangeExcess> ranges;    ///< every signal, in NarxCoverage::signals order
  long long unseen_cell_samples = 0;  ///< validation samples in a (SD, M_e) cell without training samples
  double unseen_cell_fraction = 0.0;  ///< of all validation samples
  std::vector<std::string> warnings;  ///< one sentence each, without a "warning:" prefix
};

/// The training coverage's options (bins, threshold) apply.
NarxCoverageComparison CompareCoverage(const NarxCoverage& train, const NarxData& validation);

}  // namespace velbench::narx
