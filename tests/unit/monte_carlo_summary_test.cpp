// SPDX-License-Identifier: Apache-2.0
// The Monte Carlo studies summed up (scenario/monte_carlo_summary.hpp): stable counts, the
// largest stable / smallest unstable T_m, worst cases per group in first-seen order, and a run
// with fewer draws than asked for (or a last one stopped early) as interrupted.
#include "velbench/scenario/monte_carlo_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace velbench::scenario {
namespace {

DelayDraw Delay(double T_m_s, bool stable, double wall_s = 0.5) {
  DelayDraw d;
  d.T_m_s = T_m_s;
  d.run.stable = stable;
  d.run.wall_s = wall_s;
  return d;
}

TEST(MonteCarloSummary, DelaySweep) {
  const std::vector<DelayDraw> draws = {Delay(1e-3, true), Delay(4e-3, false), Delay(2.5e-3, true),
                                        Delay(3e-3, false, 0.25)};
  const DelaySweepSummary s = SummarizeDelaySweep(draws, 4);
  EXPECT_EQ(s.draws, 4);
  EXPECT_EQ(s.stable_draws, 2);
  EXPECT_EQ(s.largest_stable_Tm_s, 2.5e-3);
  EXPECT_EQ(s.smallest_unstable_Tm_s, 3e-3);
  EXPECT_EQ(s.wall_s, 1.75);
  EXPECT_FALSE(s.interrupted);
  EXPECT_TRUE(SummarizeDelaySweep(draws, 5).interrupted);

  const DelaySweepSummary all_stable = SummarizeDelaySweep({Delay(1e-3, true)}, 1);
  EXPECT_TRUE(std::isinf(all_stable.smallest_unstable_Tm_s));
  std::vector<DelayDraw> stopped = {Delay(1e-3, true)};
  stopped.back().run.interrupted = true;
  EXPECT_TRUE(SummarizeDelaySweep(stopped, 1).interrupted);
  EXPECT_EQ(SummarizeDelaySweep({}, 3).draws, 0);
}

UncertaintyDraw Draw(const char* group, bool stable, double peak, double moment, bool over_rating = false) {
  UncertaintyDraw d;
  d.group = group;
  d.run.stable = stable;
  d.run.peak_error_after_event_rad_s = peak;
  d.run.recovery_time_s = peak / 10.0;
  d.run.rms_error_after_event_rad_s = peak / 5.0;
  d.run.max_machine_moment_nm = moment;
  d.over_rating = over_rating;
  return d;
}

TEST(MonteCarloSummary, ParameterUncertaintyGroups) {
  const std::vector<UncertaintyDraw> draws = {Draw("nominal", true, 3.0, 1900),       Draw("J_Pt2W", true, 3.5, 1800),
                                              Draw("J_Pt2W", false, 2.0, 2600, true), Draw("K_Ax", true, 3.8, 2400),
                                              Draw("K_Ax", true, 3.1, 2450),          Draw("paired", true, 3.7, 2200),
                                              Draw("paired", true, 3.6, 2100)};
  const UncertaintySummary s = SummarizeParameterUncertainty(draws, 2);
  EXPECT_EQ(s.runs, 7);
  EXPECT_EQ(s.expected_runs, 7);
  EXPECT_FALSE(s.interrupted);
  ASSERT_EQ(s.groups.size(), 4u);
  EXPECT_EQ(s.groups[0].group, "nominal");
  EXPECT_EQ(s.groups[3].group, "paired");
  const UncertaintyGroupSummary& j = s.groups[1];
  EXPECT_EQ(j.group, "J_Pt2W");
  EXPECT_EQ(j.runs, 2);
  EXPECT_EQ(j.stable, 1);
  EXPECT_EQ(j.over_rating, 1);
  EXPECT_EQ(j.worst_peak_error_after_event_rad_s, 3.5);
  EXPECT_EQ(j.worst_recovery_time_s, 0.35);
  EXPECT_EQ(j.worst_rms_error_after_event_rad_s, 0.7);
  EXPECT_EQ(j.max_machine_moment_nm, 2600);
  EXPECT_TRUE(SummarizeParameterUncertainty(draws, 3).interrupted);  // 7 of 10 runs
}

}  // namespace
}  // namespace velbench::scenario
