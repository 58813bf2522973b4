// SPDX-License-Identifier: Apache-2.0
#pragma once
// The dissertation's figures for a bench replay, and a run judged against them. A level-2 or
// level-3 run on a WLTC class-3 cycle has targets: the level-2 result on WLTP class 3 (ch. 5
// §5.1.4, Figs 5.12/5.13, spec ch5 §8) and the energy bound; level 3 has its own drive
// moment figures (Fig. 5.30), its wheel speeds have no number (Fig. 5.32: "same as level 2"), so
// level 2's apply (spec ch5 §11 C12).
//
// Two of the level-2 figures, the drive moment's ρ and the energy bound, are out of reach with
// the moment loop's published gains (eq. 4.30: k_FF 0.2, k_I,M 8): docs/replay.md, "Results: WLTC
// 3b, level 2", shows why, with an ideal-bench bound. A miss of those is kOutOfReach, and the
// summary points to that evidence; any other miss is kMissed (a regression or a changed setup).
//
// Usage:
//   if (const auto t = DissertationTargetsFor(result)) {
//     const TargetJudgement j = JudgeAgainstTargets(result, *t);
//     std::printf("... >= %.4f, <= %.2f  %s\n", t->moment_pearson_min, t->moment_rmse_max,
//                 VerdictText(j.drive_moment_pearson, j.drive_moment_rmse).c_str());
//   }

#include <optional>
#include <string>

#include "velbench/replay/vel_replay.hpp"

namespace velbench::replay {

struct DissertationTargets {
  double speed_pearson_min = 0.99999, speed_rmse_max = 0.067;  ///< each wheel speed
  double moment_pearson_min = 0.9995, moment_rmse_max = 1.95;  ///< drive moment, motor level
  double energy_diff_pct_max = 0.5;                            ///< |bench - street| / street
  const char* source = "dissertation ch. 5 (Figs 5.12, 5.13): level 2, WLTP class 3";
  /// The figures docs/replay.md shows to be out of reach with eq. 4.30's gains (level 2).
  bool moment_pearson_out_of_reach = true, energy_out_of_reach = true;
};

/// The targets of a run: level 2 or 3 on a WLTC class-3 cycle (its name starts "wltc_class3");
/// none for other runs.
std::optional<DissertationTargets> DissertationTargetsFor(const VelReplayResult& r);

enum class TargetVerdict {
  kMet,
  kOutOfReach,  ///< missed; docs/replay.md shows it out of reach with eq. 4.30's gains
  kMissed,      ///< missed, and no known reason
};

struct TargetJudgement {
  TargetVerdict wheel_speed_fl = TargetVerdict::kMet, wheel_speed_fr = TargetVerdict::kMet;  ///< ρ and RMSE
  TargetVerdict drive_moment_pearson = TargetVerdict::kMet, drive_moment_rmse = TargetVerdict::kMet;
  TargetVerdict energy = TargetVerdict::kMet;
};

TargetJudgement JudgeAgainstTargets(const VelReplayResult& r, const DissertationTargets& t);

/// Where the evidence for kOutOfReach is.
inline constexpr const char* kOutOfReachEvidence = "docs/replay.md, \"Results: WLTC 3b, level 2\"";

/// The text after a row's target in the summary: "met", "MISSED", or "not reached with eq. 4.30's
/// gains (docs/replay.md, "Results: WLTC 3b, level 2")".
std::string VerdictText(TargetVerdict v);
/// For a row with a ρ and an RMSE figure judged apart: "met", "MISSED" (either missed), or e.g.
/// "RMSE met; ρ not reached with eq. 4.30's gains (docs/replay.md, ...)".
std::string VerdictText(TargetVerdict pearson, TargetVerdict rmse);

}  // namespace velbench::replay
