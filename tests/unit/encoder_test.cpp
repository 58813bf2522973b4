// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace velbench::bench {
namespace {

TEST(Encoder, IdealPassesSpeedThrough) {
  Encoder e({}, 1e-4);
  EXPECT_EQ(e.Step(12.34), 12.34);
  EXPECT_EQ(e.resolution_rad_s(), 0.0);
}

TEST(Encoder, QuantisedSpeedAveragesToTrueSpeed) {
  Encoder e({.counts_per_rev = 4096}, 1e-4);
  const double resolution = 2.0 * std::numbers::pi / 4096 / 1e-4;  // 15.3 rad/s per count per step
  EXPECT_NEAR(e.resolution_rad_s(), resolution, 1e-9);
  double sum = 0.0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    const double w = e.Step(50.0);
    EXPECT_NEAR(std::fmod(std::abs(w) + 1e-9, resolution), 0.0, 1e-6);  // whole counts only
    sum += w;
  }
  EXPECT_NEAR(sum / n, 50.0, resolution / n * 2.0);  // counts are conserved over the run
}

TEST(Encoder, RejectsNegativeResolution) { EXPECT_THROW(Encoder({.counts_per_rev = -1}, 1e-4), std::invalid_argument); }

}  // namespace
}  // namespace velbench::bench
