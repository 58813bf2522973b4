#include "velbench/replay_command.hpp"

#include "velbench/scenario_command.hpp"
#include "velbench/terminal_progress.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "velbench/io/csv_writer.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/io/bench_config.hpp"
#include "velbench/io/vehicle_config.hpp"
#include "velbench/replay/vel_replay.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::app {
namespace {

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
          {"losses_j", {{"motor", e.loss_motor_j}, {"inverter", e.loss_inverter_j}, {"gear", e.loss_gear_j},
                        {"battery", e.loss_battery_j}, {"brake", e.loss_brake_j}, {"aux", e.aux_j}}},
          {"friction_brake_energy_j", e.friction_brake_j},
          {"unserved_energy_j", e.unserved_j},
          {"energy_balance_residual", s.BalanceResidual()},
          {"battery_voltage_v", {{"min", s.min_voltage_v}, {"max", s.max_voltage_v}}},
          {"battery_current_a", {{"min", s.min_current_a}, {"max", s.max_current_a}}},
          {"voltage_limited_steps", s.voltage_limited_steps},
          {"motor_limited_steps", s.motor_limited_steps},
          {"interrupted", s.interrupted},
          {"max_speed_error_kmh", s.max_speed_error_kmh},
          {"tolerance_violations", s.tolerance_violations}};
}

void PrintStreet(const vehicle::StreetSummary& s) {
  const auto& e = s.energy;
  const double kwh = 1.0 / 3.6e6;
  std::printf("replay %s: street model, %s, %s mode, step %g s: %lld steps in %.3f s wall (%.0fx real time)\n",
              s.cycle.c_str(), s.vehicle.c_str(), s.mode.c_str(), s.step_s, s.steps, s.wall_s,
              s.wall_s > 0 ? s.duration_s / s.wall_s : 0.0);
  std::printf("  distance                %.1f m (cycle %.1f m) in %.0f s\n", s.distance_m, s.cycle_distance_m, s.duration_s);
  std::printf("  battery energy          %.4f kWh (at the terminals %.4f kWh)\n", e.battery_j * kwh, e.terminal_j * kwh);
  std::printf("  consumption             %.1f Wh/km\n", s.consumption_wh_per_km);
  std::printf("  regenerated             %.4f kWh, %.1f %% of the braking energy at the wheels\n", e.regen_j * kwh, 100.0 * s.regen_share);
  std::printf("  SOC                     %.4f -> %.4f\n", s.initial_soc, s.final_soc);
  std::printf("  wheel energy            %.4f kWh (traction %.4f, braking %.4f)\n", e.wheel_j * kwh, e.wheel_traction_j * kwh, e.wheel_braking_j * kwh);
  std::printf("  losses                  motor %.4f, inverter %.4f, gear %.4f, battery %.4f, brakes %.4f kWh\n",
              e.loss_motor_j * kwh, e.loss_inverter_j * kwh, e.loss_gear_j * kwh, e.loss_battery_j * kwh, e.loss_brake_j * kwh);
  std::printf("  auxiliaries             %.4f kWh\n", e.aux_j * kwh);
  std::printf("  battery                 %.1f .. %.1f V, %.1f .. %.1f A%s\n", s.min_voltage_v, s.max_voltage_v,
              s.min_current_a, s.max_current_a, s.voltage_limited_steps ? " (VOLTAGE LIMITED)" : "");
  if (s.mode == "forward") {
    std::printf("  speed tracking          max |v - v_ref| %.2f km/h, %lld samples outside +-2 km/h / +-1 s\n",
                s.max_speed_error_kmh, s.tolerance_violations);
  }
  if (s.motor_limited_steps) std::printf("  motor at its limit      %lld steps\n", s.motor_limited_steps);
  std::printf("  energy balance          closes to %.1e (battery = wheel + losses + aux)\n", s.BalanceResidual());
  if (s.interrupted) std::printf("  INTERRUPTED             after %.1f s of the cycle; the figures cover that part\n", s.duration_s);
}

int RunVel(const ReplayOptions& o) {
  if (o.level != 2) throw std::invalid_argument("replay --bench vel: only --level 2 is available so far");
  const io::DriveCycle cycle = io::LoadDriveCycle(o.cycle);
  const vehicle::VehicleParams vehicle = io::LoadVehicle(o.vehicle.empty() ? io::DefaultVehiclePath() : o.vehicle);
  const scenario::BenchSetup setup =
      scenario::BenchSetup::FromConfig(io::LoadBenchConfig(o.config.empty() ? io::DefaultBenchConfigPath() : o.config));
  replay::VelReplayOptions opt;
  opt.stop = o.stop;
  TerminalProgress progress("replay " + cycle.name + " on the VEL bench", o.quiet);
  opt.progress = &progress;
  const replay::VelReplayResult r = replay::RunVelReplay(setup, vehicle, cycle, opt);
  progress.Done();
  if (!o.csv.empty()) io::WriteTimeSeriesCsv(o.csv, r.series);
  auto metric = [](const replay::SignalMetrics& m) { return nlohmann::json{{"pearson", m.pearson}, {"rmse", m.rmse}}; };
  if (o.json) {
    nlohmann::json j = {{"bench", "vel"}, {"level", 2}, {"cycle", r.cycle}, {"vehicle", r.vehicle}, {"steps", r.steps},
                        {"wall_s", r.wall_s}, {"duration_s", r.duration_s}, {"interrupted", r.interrupted},
                        {"tripped", r.tripped}, {"trip_reason", r.trip_reason},
                        {"metrics", {{"wheel_speed_fl", metric(r.wheel_speed_fl)}, {"wheel_speed_fr", metric(r.wheel_speed_fr)},
                                     {"drive_moment", metric(r.drive_moment)}, {"mech_power", metric(r.mech_power)}}},
                        {"energy", {{"street_j", r.street_energy_j}, {"bench_j", r.bench_energy_j}, {"diff_pct", r.energy_diff_pct}}}};
    if (!o.csv.empty()) j["csv"] = o.csv;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("replay %s on the VEL bench, level 2 (LQI*, 10 kHz, dead times on): %lld steps in %.2f s wall (%.0fx real time)\n",
                r.cycle.c_str(), r.steps, r.wall_s, r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0);
    std::printf("  %-16s %12s %14s\n", "bench vs street", "Pearson", "RMSE");
    std::printf("  %-16s %12.7f %11.4f rad/s\n", "wheel speed FL", r.wheel_speed_fl.pearson, r.wheel_speed_fl.rmse);
    std::printf("  %-16s %12.7f %11.4f rad/s\n", "wheel speed FR", r.wheel_speed_fr.pearson, r.wheel_speed_fr.rmse);
    std::printf("  %-16s %12.7f %11.4f N·m (motor level)\n", "drive moment", r.drive_moment.pearson, r.drive_moment.rmse);
    std::printf("  %-16s %12.7f %11.1f W\n", "mech. power", r.mech_power.pearson, r.mech_power.rmse);
    std::printf("  energy           street %.4f kWh, bench %.4f kWh, difference %+.3f %%\n", r.street_energy_j / 3.6e6,
                r.bench_energy_j / 3.6e6, r.energy_diff_pct);
    if (r.tripped) std::printf("  SAFETY TRIP      %s\n", r.trip_reason.c_str());
    if (r.interrupted) std::printf("  INTERRUPTED      after %.1f s\n", r.duration_s);
    if (!o.csv.empty()) std::printf("  time series      %s (%zu rows)\n", o.csv.c_str(), r.series.rows());
  }
  return r.interrupted ? kExitInterrupted : 0;
}

}  // namespace

int RunReplay(const ReplayOptions& o) {
  if (o.cycle.empty()) throw std::invalid_argument("replay: --cycle NAME|FILE is required");
  if (o.bench == "vel") return RunVel(o);
  if (!o.bench.empty()) throw std::invalid_argument("replay: --bench must be vel");
  if (o.model != "street") throw std::invalid_argument("replay: --model must be street (or use --bench vel)");
  const io::DriveCycle cycle = io::LoadDriveCycle(o.cycle);
  const vehicle::VehicleParams vehicle = io::LoadVehicle(o.vehicle.empty() ? io::DefaultVehiclePath() : o.vehicle);
  vehicle::StreetOptions opt;
  if (o.mode != "backward" && o.mode != "forward") throw std::invalid_argument("--mode must be backward or forward");
  opt.mode = o.mode == "forward" ? vehicle::StreetOptions::Mode::kForward : vehicle::StreetOptions::Mode::kBackward;
  if (o.integrator != "fixed" && o.integrator != "arkode") throw std::invalid_argument("--integrator must be fixed or arkode");
  opt.wheel_integrator = o.integrator == "arkode" ? vehicle::StreetOptions::WheelIntegrator::kArkode
                                                  : vehicle::StreetOptions::WheelIntegrator::kFixed;
  opt.step_s = o.step_s;
  opt.stop = o.stop;
  TerminalProgress progress("replay " + cycle.name, o.quiet);
  opt.progress = &progress;
  if (!(o.rate_hz > 0.0)) throw std::invalid_argument("--rate must be > 0");
  opt.record_interval_s = o.csv.empty() ? 0.0 : std::max(o.step_s, 1.0 / o.rate_hz);
  const vehicle::StreetModel model(vehicle, opt);
  core::TimeSeries series;
  const vehicle::StreetSummary s = model.Run(cycle, o.csv.empty() ? nullptr : &series);
  progress.Done();
  if (!o.csv.empty()) io::WriteTimeSeriesCsv(o.csv, series);
  if (o.json) {
    nlohmann::json j = StreetJson(s);
    if (!o.csv.empty()) j["csv"] = o.csv;
    std::cout << j.dump(2) << "\n";
  } else {
    PrintStreet(s);
    if (!o.csv.empty()) std::printf("  time series             %s (%zu rows)\n", o.csv.c_str(), series.rows());
  }
  return s.interrupted ? kExitInterrupted : 0;
}

CLI::App* AddReplayCommand(CLI::App& app, ReplayOptions& o) {
  CLI::App* cmd = app.add_subcommand("replay", "Replay a drive cycle through a model (street: ch. 2)");
  cmd->add_option("--model", o.model, "street (default)");
  cmd->add_option("--bench", o.bench, "vel: replay on the simulated VEL bench (model level 2)");
  cmd->add_option("--level", o.level, "VEL model level (2)");
  cmd->add_option("--config", o.config, "bench configuration for --bench vel")->check(CLI::ExistingFile);
  cmd->add_option("--cycle", o.cycle, "a shipped cycle (wltc_class1|2|2_3phase|3a|3b, nedc) or a CSV file");
  cmd->add_option("--vehicle", o.vehicle, "vehicle name (config/vehicles/NAME.yaml) or file (default a_class_research_ev)");
  cmd->add_option("--mode", o.mode, "backward (speed -> moments, default) or forward (driver model)");
  cmd->add_option("--step", o.step_s, "model step in s (default 1e-3)");
  cmd->add_option("--integrator", o.integrator, "wheel/tire states: fixed (linearly implicit Euler, default) or arkode");
  cmd->add_option("--csv", o.csv, "write the time series");
  cmd->add_option("--rate", o.rate_hz, "CSV sample rate in Hz (default 10)");
  cmd->add_flag("--json", o.json, "print the summary as JSON (keys: docs/street-model.md)");
  cmd->add_flag("--quiet", o.quiet, "no progress bar on stderr");
  return cmd;
}

}  // namespace velbench::app
