// SPDX-License-Identifier: Apache-2.0
#include "velbench/replay/dissertation_targets.hpp"

#include <cmath>

namespace velbench::replay {
namespace {

TargetVerdict Judge(bool met, bool out_of_reach) {
  if (met) return TargetVerdict::kMet;
  return out_of_reach ? TargetVerdict::kOutOfReach : TargetVerdict::kMissed;
}

std::string NotReached() { return std::string("not reached with eq. 4.30's gains (") + kOutOfReachEvidence + ")"; }

}  // namespace

std::optional<DissertationTargets> DissertationTargetsFor(const VelReplayResult& r) {
  if (r.level < 2 || r.name.rfind("wltc_class3", 0) != 0) return std::nullopt;
  DissertationTargets t;
  if (r.level == 3) {
    t.moment_pearson_min = 0.996;
    t.moment_rmse_max = 1.882;
    t.source = "dissertation ch. 5 (Fig. 5.30; speeds: Figs 5.13/5.32): level 3, WLTP class 3";
    t.moment_pearson_out_of_reach = false;  // level 3 reaches them (docs/identification.md)
    t.energy_out_of_reach = false;
  }
  return t;
}

TargetJudgement JudgeAgainstTargets(const VelReplayResult& r, const DissertationTargets& t) {
  auto speed = [&](const SignalMetrics& m) {
    return Judge(m.pearson >= t.speed_pearson_min && m.rmse <= t.speed_rmse_max, false);
  };
  TargetJudgement j;
  j.wheel_speed_fl = speed(r.wheel_speed_fl);
  j.wheel_speed_fr = speed(r.wheel_speed_fr);
  j.drive_moment_pearson = Judge(r.drive_moment.pearson >= t.moment_pearson_min, t.moment_pearson_out_of_reach);
  j.drive_moment_rmse = Judge(r.drive_moment.rmse <= t.moment_rmse_max, false);
  j.energy = Judge(std::abs(r.energy_diff_pct) <= t.energy_diff_pct_max, t.energy_out_of_reach);
  return j;
}

std::string VerdictText(TargetVerdict v) {
  switch (v) {
    case TargetVerdict::kMet:
      return "met";
    case TargetVerdict::kOutOfReach:
      return NotReached();
    case TargetVerdict::kMissed:
      return "MISSED";
  }
  return "MISSED";
}

std::string VerdictText(TargetVerdict pearson, TargetVerdict rmse) {
  if (pearson == TargetVerdict::kMissed || rmse == TargetVerdict::kMissed) return "MISSED";
  if (pearson == rmse) return VerdictText(pearson);  // both met, or both out of reach
  return pearson == TargetVerdict::kMet ? "ρ met; RMSE " + NotReached() : "RMSE met; ρ " + NotReached();
}

}  // namespace velbench::replay
