// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Monte Carlo studies' draws summed up (scenario_library.hpp runs them): the delay sweep of
// 4.3.5 (how many draws stay stable, the largest stable and smallest unstable T_m) and the
// parameter uncertainty of 4.3.6 (per group the stable and over-rating counts and the worst case
// of each figure). `velbench scenario` prints them; docs/scenarios.md lists the keys.
//
// Usage:
//   const auto draws = RunDelaySweep(setup, spec, run, 200);
//   const DelaySweepSummary s = SummarizeDelaySweep(draws, 200);
//   if (s.interrupted) ...  s.stable_draws, s.largest_stable_Tm_s
//
//   const auto runs = RunParameterUncertainty(setup, spec, run, 50);
//   for (const UncertaintyGroupSummary& g : SummarizeParameterUncertainty(runs, 50).groups) ...

#include <limits>
#include <string>
#include <vector>

#include "velbench/scenario/scenario_library.hpp"

namespace velbench::scenario {

struct DelaySweepSummary {
  int draws = 0;         ///< draws run
  int stable_draws = 0;  ///< of them stable
  double largest_stable_Tm_s = 0.0;
  double smallest_unstable_Tm_s = std::numeric_limits<double>::infinity();  ///< +inf: every draw stable
  double wall_s = 0.0;                                                      ///< over all draws
  bool interrupted = false;  ///< fewer draws than requested, or the last one stopped early
};

/// `requested_draws`: the draws asked for (a stopped sweep returns fewer).
DelaySweepSummary SummarizeDelaySweep(const std::vector<DelayDraw>& draws, int requested_draws);

/// One group of the parameter-uncertainty study: worst cases over its draws.
struct UncertaintyGroupSummary {
  std::string group;  ///< "nominal", "J_Pt2W", "K_Ax" or "paired"
  int runs = 0, stable = 0, over_rating = 0;
  double worst_peak_error_after_event_rad_s = 0.0, worst_recovery_time_s = 0.0;
  double worst_rms_error_after_event_rad_s = 0.0, max_machine_moment_nm = 0.0;
};

struct UncertaintySummary {
  std::vector<UncertaintyGroupSummary> groups;  ///< in the order the draws first name them
  int runs = 0, expected_runs = 0;              ///< run; 1 + 3 draws_per_group asked for
  bool interrupted = false;                     ///< fewer runs than asked for, or the last stopped early
};

UncertaintySummary SummarizeParameterUncertainty(const std::vector<UncertaintyDraw>& draws, int draws_per_group);

}  // namespace velbench::scenario
