// SPDX-License-Identifier: Apache-2.0
#include "velbench/report/scenario_json.hpp"

#include <cmath>

#include "velbench/bench/safety_monitor.hpp"
#include "velbench/control/controller_kind.hpp"

namespace velbench::report {

nlohmann::json ScenarioRunJson(const scenario::RunSummary& r) {
  return {{"scenario", r.scenario},
          {"controller", control::ToString(r.controller)},
          {"seed", r.seed},
          {"steps", r.steps},
          {"duration_s", r.duration_s},
          {"wall_s", r.wall_s},
          {"peak_error_rad_s", r.peak_error_rad_s},
          {"peak_error_after_event_rad_s", r.peak_error_after_event_rad_s},
          {"recovery_time_s", r.recovery_time_s},
          {"offset_before_event_rad_s", r.offset_before_event_rad_s},
          {"offset_end_rad_s", r.offset_end_rad_s},
          {"rms_error_rad_s", r.rms_error_rad_s},
          {"rms_error_after_event_rad_s", r.rms_error_after_event_rad_s},
          {"max_machine_moment_nm", r.max_machine_moment_nm},
          {"rms_machine_moment_nm", r.rms_machine_moment_nm},
          {"max_command_nm", r.max_command_nm},
          {"saturated", r.saturated},
          {"machine_moment_std_end_nm", r.machine_moment_std_end_nm},
          {"drive_moment_error_end_nm", r.drive_moment_error_end_nm},
          {"oscillation_early_rad_s", r.oscillation_early_rad_s},
          {"oscillation_late_rad_s", r.oscillation_late_rad_s},
          {"stable", r.stable},
          {"interrupted", r.interrupted},
          {"tripped", r.tripped},
          {"trip_reason", bench::ToString(r.trip_reason)},
          {"trip_time_s", r.tripped ? nlohmann::json(r.trip_time_s) : nlohmann::json()}};
}

nlohmann::json DelaySweepJson(const scenario::RunOptions& run, const std::vector<scenario::DelayDraw>& draws,
                              const scenario::DelaySweepSummary& s) {
  nlohmann::json j = {
      {"scenario", "delay-sweep"},
      {"controller", control::ToString(run.controller)},
      {"seed", run.seed},
      {"draws", s.draws},
      {"stable_draws", s.stable_draws},
      {"largest_stable_Tm_s", s.largest_stable_Tm_s},
      {"interrupted", s.interrupted},
      {"smallest_unstable_Tm_s",
       std::isfinite(s.smallest_unstable_Tm_s) ? nlohmann::json(s.smallest_unstable_Tm_s) : nlohmann::json()},
      {"wall_s", s.wall_s}};
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& d : draws)
    rows.push_back({{"T_m_s", d.T_m_s},
                    {"stable", d.run.stable},
                    {"peak_error_after_event_rad_s", d.run.peak_error_after_event_rad_s}});
  j["runs"] = rows;
  return j;
}

nlohmann::json UncertaintyJson(const scenario::RunOptions& run, int draws_per_group,
                               const scenario::UncertaintySummary& s) {
  nlohmann::json j = {{"scenario", "param-uncertainty"},
                      {"controller", control::ToString(run.controller)},
                      {"seed", run.seed},
                      {"draws_per_group", draws_per_group}};
  for (const auto& g : s.groups) {
    j["groups"][g.group] = {{"runs", g.runs},
                            {"stable", g.stable},
                            {"over_rating", g.over_rating},
                            {"worst_peak_error_after_event_rad_s", g.worst_peak_error_after_event_rad_s},
                            {"worst_recovery_time_s", g.worst_recovery_time_s},
                            {"worst_rms_error_after_event_rad_s", g.worst_rms_error_after_event_rad_s},
                            {"max_machine_moment_nm", g.max_machine_moment_nm}};
  }
  return j;
}

}  // namespace velbench::report
