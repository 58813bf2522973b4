// SPDX-License-Identifier: Apache-2.0
#include "velbench/scenario/monte_carlo_summary.hpp"

#include <algorithm>

namespace velbench::scenario {

DelaySweepSummary SummarizeDelaySweep(const std::vector<DelayDraw>& draws, int requested_draws) {
  DelaySweepSummary s;
  s.draws = static_cast<int>(draws.size());
  s.interrupted = s.draws < requested_draws || (!draws.empty() && draws.back().run.interrupted);
  for (const DelayDraw& d : draws) {
    s.wall_s += d.run.wall_s;
    if (d.run.stable) {
      ++s.stable_draws;
      s.largest_stable_Tm_s = std::max(s.largest_stable_Tm_s, d.T_m_s);
    } else {
      s.smallest_unstable_Tm_s = std::min(s.smallest_unstable_Tm_s, d.T_m_s);
    }
  }
  return s;
}

UncertaintySummary SummarizeParameterUncertainty(const std::vector<UncertaintyDraw>& draws, int draws_per_group) {
  UncertaintySummary s;
  s.runs = static_cast<int>(draws.size());
  s.expected_runs = 1 + 3 * draws_per_group;
  s.interrupted = s.runs < s.expected_runs || (!draws.empty() && draws.back().run.interrupted);
  for (const UncertaintyDraw& d : draws) {
    auto it = std::find_if(s.groups.begin(), s.groups.end(), [&](const auto& g) { return g.group == d.group; });
    if (it == s.groups.end()) {
      s.groups.push_back({.group = d.group});
      it = s.groups.end() - 1;
    }
    UncertaintyGroupSummary& g = *it;
    ++g.runs;
    g.stable += d.run.stable ? 1 : 0;
    g.over_rating += d.over_rating ? 1 : 0;
    g.worst_peak_error_after_event_rad_s =
        std::max(g.worst_peak_error_after_event_rad_s, d.run.peak_error_after_event_rad_s);
    g.worst_recovery_time_s = std::max(g.worst_recovery_time_s, d.run.recovery_time_s);
    g.worst_rms_error_after_event_rad_s =
        std::max(g.worst_rms_error_after_event_rad_s, d.run.rms_error_after_event_rad_s);
    g.max_machine_moment_nm = std::max(g.max_machine_moment_nm, d.run.max_machine_moment_nm);
  }
  return s;
}

}  // namespace velbench::scenario
