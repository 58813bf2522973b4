// SPDX-License-Identifier: Apache-2.0
// Coverage report of NARX identification data (spec ch5 §6.5 step 2, §11 B4, Fig 5.21).
#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>

#include "velbench/narx/narx_coverage.hpp"
#include "velbench/narx/narx_data.hpp"

namespace velbench::narx {
namespace {

/// pedal = 0, 1, ..., 100 %; the other signals affine in the pedal, so every percentile is known.
NarxData Ramp() {
  NarxData d;
  d.name = "ramp";
  for (int k = 0; k <= 100; ++k) {
    const double sd = k;
    d.Push(0.01 * k, 0.3 * sd, sd, 3.0 * sd, 2.0 * sd);
  }
  return d;
}

long long Sum(const std::vector<long long>& v) { return std::accumulate(v.begin(), v.end(), 0LL); }

bool Mentions(const std::vector<std::string>& warnings, const std::string& text) {
  for (const auto& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(NarxCoverage, B4_MinMaxMeanAndPercentilesOfARamp) {
  const NarxCoverage c = ComputeCoverage(Ramp());
  EXPECT_EQ(c.samples, 101u);
  const SignalCoverage& pedal = c.signals[0];
  EXPECT_EQ(pedal.signal, "pedal_pct");
  EXPECT_EQ(pedal.min, 0.0);
  EXPECT_EQ(pedal.max, 100.0);
  EXPECT_DOUBLE_EQ(pedal.mean, 50.0);
  // 101 evenly spaced samples: the p-th percentile is p itself.
  for (std::size_t k = 0; k < kCoveragePercentiles.size(); ++k)
    EXPECT_NEAR(pedal.percentiles[k], kCoveragePercentiles[k], 1e-12);
  const SignalCoverage& me = c.signals[1];
  EXPECT_EQ(me.signal, "me_nm");
  EXPECT_EQ(me.unit, "N*m");
  EXPECT_NEAR(me.percentiles[3], 100.0, 1e-12);  // p50 = 2 * 50
  EXPECT_EQ(c.signals[2].signal, "vx_m_s");
  EXPECT_NEAR(c.signals[2].max, 30.0, 1e-12);
  EXPECT_EQ(c.signals[3].signal, "omega_rad_s");
}

TEST(NarxCoverage, PercentilesInterpolateLikeNumPy) {
  NarxData d;
  for (double sd : {4.0, 1.0, 3.0, 2.0}) d.Push(0.0, 0.0, sd, 0.0, 0.0);
  const SignalCoverage pedal = ComputeCoverage(d).signals[0];
  // numpy.percentile([1, 2, 3, 4], [1, 5, 25, 50, 75, 95, 99])
  const double expected[] = {1.03, 1.15, 1.75, 2.5, 3.25, 3.85, 3.97};
  for (std::size_t k = 0; k < kCoveragePercentiles.size(); ++k)
    EXPECT_NEAR(pedal.percentiles[k], expected[k], 1e-12) << k;
  EXPECT_DOUBLE_EQ(pedal.mean, 2.5);
}

TEST(NarxCoverage, B4_HistogramsAndGridCountEverySampleOnce) {
  const NarxCoverage c = ComputeCoverage(Ramp());
  // Pedal 0..100 in 5 % bins: 20 bins of 5 samples, 100 % joins the last bin [95, 100].
  EXPECT_EQ(c.pedal_histogram.axis.bins, 20);
  EXPECT_EQ(c.pedal_histogram.counts.front(), 5);
  EXPECT_EQ(c.pedal_histogram.counts.back(), 6);
  EXPECT_EQ(Sum(c.pedal_histogram.counts), 101);
  // M_e 0..200 in 10 N*m bins.
  EXPECT_EQ(c.me_histogram.axis.lower, 0.0);
  EXPECT_EQ(c.me_histogram.axis.bins, 20);
  EXPECT_EQ(Sum(c.me_histogram.counts), 101);
  // The grid: M_e = 2 SD is a diagonal, so 10 % x 20 N*m cells are hit only on it.
  EXPECT_EQ(c.grid.pedal_pct.bins, 10);
  EXPECT_EQ(c.grid.me_nm.bins, 10);
  EXPECT_EQ(Sum(c.grid.counts), 101);
  EXPECT_EQ(c.grid.occupied_cells(), 10);
  for (int i = 0; i < 10; ++i) EXPECT_GT(c.grid.at(i, i), 0) << i;
}

TEST(NarxCoverage, BinAxisIsAnchoredAtMultiplesOfTheWidth) {
  const BinAxis a = BinAxis::Covering(-47.9, 210.0, 20.0);
  EXPECT_EQ(a.lower, -60.0);
  EXPECT_EQ(a.bins, 14);
  EXPECT_EQ(a.Index(-60.0), 0);
  EXPECT_EQ(a.Index(-40.0), 1);
  EXPECT_EQ(a.Index(210.0), 13);
  EXPECT_EQ(a.Index(a.upper()), 13);
  EXPECT_EQ(a.Index(220.5), -1);
  EXPECT_EQ(a.Index(-60.5), -1);
  EXPECT_EQ(BinAxis::Covering(3.0, 3.0, 10.0).bins, 1);  // a constant signal still has a bin
  EXPECT_THROW(BinAxis::Covering(0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeCoverage(NarxData{}), std::invalid_argument);
}

TEST(NarxCoverage, B4_ValidationBeyondTheTrainingRangeWarnsNamingTheSignal) {
  const NarxCoverage train = ComputeCoverage(Ramp());
  NarxData validation = Ramp();
  validation.me_nm[50] = 230.0;  // training max 200 N*m
  validation.vx_m_s[3] = -2.0;   // training min 0 m/s
  const NarxCoverageComparison c = CompareCoverage(train, validation);
  ASSERT_EQ(c.ranges.size(), 4u);
  EXPECT_EQ(c.ranges[1].signal, "me_nm");
  EXPECT_DOUBLE_EQ(c.ranges[1].above, 30.0);
  EXPECT_EQ(c.ranges[1].below, 0.0);
  EXPECT_DOUBLE_EQ(c.ranges[2].below, 2.0);
  EXPECT_TRUE(Mentions(c.warnings, "me_nm max 230 N*m is above the training max 200 N*m by 30 N*m"))
      << c.warnings.front();
  EXPECT_TRUE(Mentions(c.warnings, "vx_m_s min -2 m/s is below the training min 0 m/s by 2 m/s"));
  EXPECT_FALSE(Mentions(c.warnings, "validation pedal_pct"));
  // 230 N*m is outside the training grid as well: that sample is in an unseen cell.
  EXPECT_EQ(c.unseen_cell_samples, 1);
  EXPECT_TRUE(Mentions(c.warnings, "cells"));
}

TEST(NarxCoverage, B4_ValidationInsideTheTrainingRangeGivesNoWarning) {
  const NarxCoverage train = ComputeCoverage(Ramp());
  NarxData validation;
  for (int k = 10; k <= 77; ++k) validation.Push(0.01 * k, 0.3 * k, k, 3.0 * k, 2.0 * k);
  const NarxCoverageComparison c = CompareCoverage(train, validation);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
  EXPECT_EQ(c.unseen_cell_samples, 0);
  for (const RangeExcess& r : c.ranges) EXPECT_TRUE(r.below == 0.0 && r.above == 0.0) << r.signal;
}

// Inside every range, yet an (SD, M_e) combination training never saw (Fig 5.21: SD alone does
// not determine M_e, so the pair matters).
TEST(NarxCoverage, UnseenOperatingPointInsideTheRangesWarns) {
  const NarxCoverage train = ComputeCoverage(Ramp());
  NarxData validation;
  for (int k = 0; k < 4; ++k) validation.Push(0.01 * k, 10.0, k < 3 ? 20.0 * k : 95.0, 30.0, k < 3 ? 40.0 * k : 5.0);
  const NarxCoverageComparison c = CompareCoverage(train, validation);
  EXPECT_EQ(c.unseen_cell_samples, 1);
  EXPECT_DOUBLE_EQ(c.unseen_cell_fraction, 0.25);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("25.00 % of the validation samples (1)"), std::string::npos) << c.warnings[0];
  NarxCoverageOptions tolerant;
  tolerant.max_unseen_cell_fraction = 0.3;
  EXPECT_TRUE(CompareCoverage(ComputeCoverage(Ramp(), tolerant), validation).warnings.empty());
}

// The shipped synthetic data (spec §6.6): training sweeps the full pedal range, validation stays
// inside it in pedal and moment and in the visited (SD, M_e) cells. (Its speed peaks 0.23 m/s
// above the training's: docs/identification.md.)
TEST(NarxCoverage, B4_ShippedSyntheticDataCoversTheValidation) {
  const NarxData train = GenerateNarxData(NarxDataOptions::Training(1));
  const NarxData validation = GenerateNarxData(NarxDataOptions::Validation(1));
  const NarxCoverage c = ComputeCoverage(train);
  EXPECT_LT(c.signals[0].min, 1e-6);
  EXPECT_GT(c.signals[0].max, 100.0 - 1e-6);
  const NarxCoverageComparison v = CompareCoverage(c, validation);
  EXPECT_EQ(v.ranges[0].above, 0.0);
  EXPECT_EQ(v.ranges[1].above, 0.0);
  EXPECT_EQ(v.ranges[1].below, 0.0);
  EXPECT_EQ(v.unseen_cell_samples, 0);
}

}  // namespace
}  // namespace velbench::narx
