// SPDX-License-Identifier: Apache-2.0
// The dissertation's figures for a bench replay (replay/dissertation_targets.hpp): which runs have
// them, the figures per level, and the verdicts: met, out of reach with eq. 4.30's gains (the two
// level-2 figures docs/replay.md explains), or missed.
#include "velbench/replay/dissertation_targets.hpp"

#include <gtest/gtest.h>

#include <string>

namespace velbench::replay {
namespace {

// The level-2 WLTC 3b figures of docs/replay.md (tests/golden/summaries/replay_vel_l2_wltc3b.json).
VelReplayResult Level2Wltc3b() {
  VelReplayResult r;
  r.name = "wltc_class3b";
  r.level = 2;
  r.wheel_speed_fl = {.pearson = 0.9999992, .rmse = 0.041, .samples = 180000};
  r.wheel_speed_fr = r.wheel_speed_fl;
  r.drive_moment = {.pearson = 0.999114, .rmse = 1.130, .samples = 180000};
  r.energy_diff_pct = 0.5175;
  return r;
}

TEST(DissertationTargets, OnlyLevel2And3OnAClass3CycleHaveTargets) {
  VelReplayResult r = Level2Wltc3b();
  EXPECT_TRUE(DissertationTargetsFor(r).has_value());
  r.name = "wltc_class3a";
  EXPECT_TRUE(DissertationTargetsFor(r).has_value());
  r.name = "nedc";
  EXPECT_FALSE(DissertationTargetsFor(r).has_value());
  r = Level2Wltc3b();
  r.level = 1;
  EXPECT_FALSE(DissertationTargetsFor(r).has_value());
  r.level = 3;
  const auto t3 = DissertationTargetsFor(r);
  ASSERT_TRUE(t3.has_value());
  EXPECT_EQ(t3->moment_pearson_min, 0.996);  // Fig. 5.30
  EXPECT_EQ(t3->moment_rmse_max, 1.882);
  EXPECT_EQ(t3->speed_rmse_max, 0.067);  // level 2's (Fig. 5.32: "same as level 2")
}

TEST(DissertationTargets, TheLevel2MissesAreOutOfReachWithEq430sGains) {
  const VelReplayResult r = Level2Wltc3b();
  const TargetJudgement j = JudgeAgainstTargets(r, *DissertationTargetsFor(r));
  EXPECT_EQ(j.wheel_speed_fl, TargetVerdict::kMet);
  EXPECT_EQ(j.wheel_speed_fr, TargetVerdict::kMet);
  EXPECT_EQ(j.drive_moment_rmse, TargetVerdict::kMet);
  EXPECT_EQ(j.drive_moment_pearson, TargetVerdict::kOutOfReach);
  EXPECT_EQ(j.energy, TargetVerdict::kOutOfReach);
  EXPECT_EQ(VerdictText(j.wheel_speed_fl), "met");
  const std::string energy = VerdictText(j.energy);
  EXPECT_EQ(energy, "not reached with eq. 4.30's gains (docs/replay.md, \"Results: WLTC 3b, level 2\")");
  EXPECT_EQ(VerdictText(j.drive_moment_pearson, j.drive_moment_rmse), "RMSE met; ρ " + energy);
}

TEST(DissertationTargets, OtherMissesAreMissed) {
  VelReplayResult r = Level2Wltc3b();
  r.wheel_speed_fr.rmse = 0.08;
  r.drive_moment.rmse = 2.0;
  TargetJudgement j = JudgeAgainstTargets(r, *DissertationTargetsFor(r));
  EXPECT_EQ(j.wheel_speed_fl, TargetVerdict::kMet);
  EXPECT_EQ(j.wheel_speed_fr, TargetVerdict::kMissed);
  EXPECT_EQ(VerdictText(j.wheel_speed_fr), "MISSED");
  EXPECT_EQ(VerdictText(j.drive_moment_pearson, j.drive_moment_rmse), "MISSED");
  // Level 3 reaches its figures: a miss there has no known reason.
  r = Level2Wltc3b();
  r.level = 3;
  r.drive_moment.pearson = 0.99;
  r.energy_diff_pct = -0.6;
  j = JudgeAgainstTargets(r, *DissertationTargetsFor(r));
  EXPECT_EQ(j.drive_moment_pearson, TargetVerdict::kMissed);
  EXPECT_EQ(j.energy, TargetVerdict::kMissed);
  r.drive_moment.pearson = 0.9988;
  r.energy_diff_pct = -0.42;
  j = JudgeAgainstTargets(r, *DissertationTargetsFor(r));
  EXPECT_EQ(VerdictText(j.drive_moment_pearson, j.drive_moment_rmse), "met");
  EXPECT_EQ(VerdictText(j.energy), "met");
}

}  // namespace
}  // namespace velbench::replay
