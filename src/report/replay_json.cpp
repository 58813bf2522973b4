// SPDX-License-Identifier: Apache-2.0
#include "velbench/report/replay_json.hpp"

#include "velbench/replay/dissertation_targets.hpp"
#include "velbench/vehicle/result_checks.hpp"

namespace velbench::report {

nlohmann::json StreetJson(const vehicle::StreetSummary& s) {
  const auto& e = s.energy;
  return {{"model", "street"},
          {"vehicle", s.vehicle},
          {"cycle", s.cycle},
          {"mode", s.mode},
          {"step_s", s.step_s},
          {"steps", s.steps},
          {"wall_s", s.wall_s},
          {"duration_s", s.duration_s},
          {"distance_m", s.distance_m},
          {"cycle_distance_m", s.cycle_distance_m},
          {"battery_energy_j", e.battery_j},
          {"terminal_energy_j", e.terminal_j},
          {"consumption_wh_per_km", s.consumption_wh_per_km},
          {"regen_energy_j", e.regen_j},
          {"regen_share", s.regen_share},
          {"initial_soc", s.initial_soc},
          {"final_soc", s.final_soc},
          {"wheel_energy_j", e.wheel_j},
          {"wheel_traction_energy_j", e.wheel_traction_j},
          {"wheel_braking_energy_j", e.wheel_braking_j},
          {"losses_j",
           {{"motor", e.loss_motor_j},
            {"inverter", e.loss_inverter_j},
            {"gear", e.loss_gear_j},
            {"battery", e.loss_battery_j},
            {"brake", e.loss_brake_j},
            {"aux", e.aux_j}}},
          {"friction_brake_energy_j", e.friction_brake_j},
          {"unserved_energy_j", e.unserved_j},
          {"energy_balance_residual", s.BalanceResidual()},
          {"battery_voltage_v", {{"min", s.min_voltage_v}, {"max", s.max_voltage_v}}},
          {"battery_current_a", {{"min", s.min_current_a}, {"max", s.max_current_a}}},
          {"voltage_limited_steps", s.voltage_limited_steps},
          {"motor_limited_steps", s.motor_limited_steps},
          {"friction_limit_steps", s.friction_limit_steps},
          {"soc_range", {{"min", s.min_soc}, {"max", s.max_soc}}},
          {"interrupted", s.interrupted},
          {"max_speed_error_kmh", s.max_speed_error_kmh},
          {"tolerance_violations", s.tolerance_violations}};
}

nlohmann::json VelReplayJson(const replay::VelReplayResult& r, const std::string& controller, double step_s) {
  auto metric = [](const replay::SignalMetrics& m) {
    return nlohmann::json{{"pearson", m.pearson}, {"rmse", m.rmse}, {"samples", m.samples}};
  };
  nlohmann::json j = {{"bench", "vel"},
                      {"level", r.level},
                      {"cycle", r.name},
                      {"vehicle", r.vehicle},
                      {"controller", controller},
                      {"step_s", step_s},
                      {"steps", r.steps},
                      {"wall_s", r.wall_s},
                      {"duration_s", r.duration_s},
                      {"interrupted", r.interrupted},
                      {"tripped", r.tripped},
                      {"trip_reason", r.trip_reason},
                      {"drive_moment_peak_nm", r.drive_moment_peak_nm},
                      {"metrics",
                       {{"wheel_speed_fl", metric(r.wheel_speed_fl)},
                        {"wheel_speed_fr", metric(r.wheel_speed_fr)},
                        {"drive_moment", metric(r.drive_moment)},
                        {"mech_power", metric(r.mech_power)}}},
                      {"energy",
                       {{"street_j", r.street_energy_j},
                        {"bench_j", r.bench_energy_j},
                        {"diff_pct", r.energy_diff_pct},
                        {"reference_chain_j", r.reference_chain_energy_j}}},
                      {"soc", {{"street_final", r.final_soc_street}, {"bench_final", r.final_soc_bench}}}};
  if (const auto t = replay::DissertationTargetsFor(r)) {
    const nlohmann::json speed = {{"pearson_min", t->speed_pearson_min}, {"rmse_max", t->speed_rmse_max}};
    j["targets"] = {{"source", t->source},
                    {"wheel_speed_fl", speed},
                    {"wheel_speed_fr", speed},
                    {"drive_moment", {{"pearson_min", t->moment_pearson_min}, {"rmse_max", t->moment_rmse_max}}},
                    {"energy", {{"diff_pct_max", t->energy_diff_pct_max}}}};
  }
  j["energy"]["balance_residual"] = vehicle::EnergyBalanceResidual(r.bench_energy);
  return j;
}

nlohmann::json RollerSummaryJson(const roller::RollerSummary& s, const roller::RollerOptions& opt) {
  const auto& e = s.energy;
  nlohmann::json j = {{"bench", "roller"},
                      {"vehicle", s.vehicle},
                      {"cycle", s.cycle},
                      {"friction", s.friction},
                      {"step_s", s.step_s},
                      {"steps", s.steps},
                      {"duration_s", s.duration_s},
                      {"distance_m", s.distance_m},
                      {"battery_energy_j", s.battery_j},
                      {"battery_energy_wh", s.battery_j / 3600.0},
                      {"mean_battery_power_w", s.mean_battery_power_w},
                      {"consumption_wh_per_km", s.consumption_wh_per_km},
                      {"final_soc", s.final_soc},
                      {"energy",
                       {{"wheel_j", e.wheel_j},
                        {"wheel_traction_j", e.wheel_traction_j},
                        {"wheel_braking_j", e.wheel_braking_j},
                        {"regen_j", e.regen_j},
                        {"loss_gear_j", e.loss_gear_j},
                        {"loss_motor_j", e.loss_motor_j},
                        {"loss_inverter_j", e.loss_inverter_j},
                        {"loss_battery_j", e.loss_battery_j},
                        {"aux_j", e.aux_j}}},
                      {"roller",
                       {{"radius_m", opt.geometry.roller_radius_m},
                        {"patch_length_m", s.roller_patch_length_m},
                        {"rr_factor", s.roller_rr_factor},
                        {"rr_roller_j", s.rr_roller_j},
                        {"rr_flat_j", s.rr_flat_j},
                        {"restraint_height_m", opt.restraint_height_m},
                        {"max_restraint_force_n", s.max_restraint_force_n},
                        {"min_front_axle_load_n", s.min_front_axle_load_n},
                        {"traction_limit_steps", s.traction_limit_steps}}},
                      {"road_load",
                       {{"source", s.road_load_source},
                        {"f0_n", s.road_load.f0_n},
                        {"f1_n_per_m_s", s.road_load.f1_n_per_m_s},
                        {"f2_n_per_m2_s2", s.road_load.f2_n_per_m2_s2}}},
                      {"slip", {{"max", s.max_slip}, {"min", s.min_slip}, {"rms", s.rms_slip}}},
                      {"speed_tracking", {{"rmse_kmh", s.speed_rmse_kmh}, {"max_error_kmh", s.max_speed_error_kmh}}},
                      {"street",
                       {{"compared", s.street_compared},
                        {"battery_energy_j", s.street_battery_j},
                        {"mean_battery_power_w", s.street_mean_battery_power_w},
                        {"power_rmse_w", s.deviation.rmse_w},
                        {"power_mean_diff_w", s.deviation.mean_w},
                        {"power_pearson", s.deviation.pearson},
                        {"energy_diff_pct", s.deviation.energy_diff_pct},
                        {"samples", s.deviation.samples}}},
                      {"wall_s", s.wall_s},
                      {"street_wall_s", s.street_wall_s},
                      {"interrupted", s.interrupted}};
  j["energy"]["balance_residual"] = vehicle::EnergyBalanceResidual(e);
  return j;
}

nlohmann::json PedalLogJson(const std::string& path, const replay::ManeuverInputs& in) {
  return {{"path", path},
          {"frames", in.pedal_log->frames.size()},
          {"malformed_lines", in.pedal_log->malformed_lines},
          {"covered_from_s", in.pedal_stats->covered_from_s},
          {"covered_to_s", in.pedal_stats->covered_to_s},
          {"coverage_warning", in.pedal_stats->coverage_warning}};
}

}  // namespace velbench::report
