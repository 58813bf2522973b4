// SPDX-License-Identifier: Apache-2.0
// `velbench replay --bench roller`: a drive cycle on the chassis roller dynamometer (ch. 3), with
// the LuGre tire-roller friction or without, against the street model (docs/roller.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "velbench/io/csv_writer.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/replay_command.hpp"
#include "velbench/roller/roller_dyno.hpp"
#include "velbench/report/replay_json.hpp"
#include "velbench/run_verdict.hpp"
#include "velbench/scenario_command.hpp"
#include "velbench/terminal_progress.hpp"
#include "velbench/app/summary_json.hpp"

namespace velbench::app {
namespace {

constexpr const char* kRollerRadiusFlag = "--roller-radius";
constexpr const char* kRestraintHeightFlag = "--restraint-height";
constexpr const char* kRoadLoadFlag = "--road-load";
constexpr const char* kNoStreetFlag = "--no-street";

// --road-load onto `opt`: "street-fit" (or empty), "dyno-set", or "F0,F1,F2" (N, N/(m/s),
// N/(m/s)^2, any finite values) as the given coefficients. Returns why `text` is malformed, or "".
std::string ApplyRoadLoad(const std::string& text, roller::RollerOptions& opt) {
  using Source = roller::RollerOptions::RoadLoadSource;
  if (text.empty() || text == "street-fit") {
    opt.road_load_source = Source::kStreetFit;
    return {};
  }
  if (text == "dyno-set") {
    opt.road_load_source = Source::kDynoSet;
    return {};
  }
  const std::string expected = "expected street-fit, dyno-set or F0,F1,F2 (three numbers: N, N/(m/s), N/(m/s)^2)";
  const std::vector<std::string_view> cells = io::SplitCells(text);
  if (cells.size() != 3) return expected + ", got " + io::Quote(text);
  double f[3] = {};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!io::ParseNumber(cells[i], f[i]) || !std::isfinite(f[i])) {
      return "'" + std::string(cells[i]) + "' is not a finite number; " + expected;
    }
  }
  opt.road_load = roller::RoadLoadCoefficients{f[0], f[1], f[2]};
  return {};
}

// A finite number > 0 (or >= 0 with `zero_ok`); CLI11 prefixes the message with the flag.
CLI::Validator FiniteLength(bool zero_ok) {
  const std::string bound = zero_ok ? ">= 0" : "> 0";
  return CLI::Validator(
      [zero_ok, bound](std::string& text) -> std::string {
        double x = 0.0;
        if (io::ParseNumber(text, x) && std::isfinite(x) && (zero_ok ? x >= 0.0 : x > 0.0)) return {};
        return "expected a finite length in m " + bound + ", got " + io::Quote(text);
      },
      "M " + bound);
}

}  // namespace

void AddRollerReplayOptions(CLI::App& cmd, ReplayOptions& o) {
  cmd.add_option(kRollerRadiusFlag, o.roller_radius_m, "roller: roller radius R_r in m (default 0.5; eq. 3.2, 3.11)")
      ->check(FiniteLength(false));
  cmd.add_option(kRestraintHeightFlag, o.restraint_height_m,
                 "roller: restraint height h_rest in m (default 0.3; eq. 3.3)")
      ->check(FiniteLength(true));
  cmd.add_option(kRoadLoadFlag, o.road_load,
                 "roller: bench road load street-fit (default), dyno-set, or F0,F1,F2 in N, N/(m/s), N/(m/s)^2")
      ->check(CLI::Validator(
          [](std::string& text) {
            roller::RollerOptions scratch;
            return ApplyRoadLoad(text, scratch);
          },
          "street-fit|dyno-set|F0,F1,F2"));
  cmd.add_flag(kNoStreetFlag, o.no_street, "roller: skip the street-model comparison");
}

const char* GivenRollerOnlyFlag(const ReplayOptions& o) {
  if (!o.friction.empty()) return "--friction";
  if (o.roller_radius_m) return kRollerRadiusFlag;
  if (o.restraint_height_m) return kRestraintHeightFlag;
  if (!o.road_load.empty()) return kRoadLoadFlag;
  if (o.no_street) return kNoStreetFlag;
  return nullptr;
}

namespace {

// The flags onto the roller options (the record interval comes from --rate, after the cycle loads).
roller::RollerOptions RollerOptionsFrom(const ReplayOptions& o) {
  roller::RollerOptions opt;
  opt.friction =
      o.friction == "none" ? roller::RollerOptions::Friction::kNone : roller::RollerOptions::Friction::kLugre;
  if (o.roller_radius_m) opt.geometry.roller_radius_m = *o.roller_radius_m;
  if (o.restraint_height_m) opt.restraint_height_m = *o.restraint_height_m;
  if (const std::string error = ApplyRoadLoad(o.road_load, opt); !error.empty()) {
    throw std::invalid_argument(std::string(kRoadLoadFlag) + ": " + error);
  }
  opt.compare_street = !o.no_street;
  opt.stop = o.stop;
  return opt;
}

void PrintRollerSummary(const roller::RollerSummary& s, const roller::RollerOptions& opt) {
  std::printf("replay %s on the roller dynamometer, %s, friction %s: %lld steps in %.3f s wall\n", s.cycle.c_str(),
              s.vehicle.c_str(), s.friction.c_str(), s.steps, s.wall_s);
  std::printf("  battery energy          %.4f kWh, mean power %.0f W, %.1f Wh/km\n", s.battery_j / 3.6e6,
              s.mean_battery_power_w, s.consumption_wh_per_km);
  std::printf(
      "  roller                  radius %g m: rolling resistance x%.4f (%.1f kJ vs %.1f kJ flat road), patch %.4f "
      "m\n",
      opt.geometry.roller_radius_m, s.roller_rr_factor, s.rr_roller_j / 1e3, s.rr_flat_j / 1e3,
      s.roller_patch_length_m);
  std::printf("  restraint               height %g m: max force %.0f N, min front axle load %.0f N\n",
              opt.restraint_height_m, s.max_restraint_force_n, s.min_front_axle_load_n);
  std::printf("  slip                    max %.4f, min %.4f, rms %.5f; traction limit exceeded in %lld steps\n",
              s.max_slip, s.min_slip, s.rms_slip, s.traction_limit_steps);
  std::printf("  road-load simulation    %s: F0 %.1f N, F1 %.3f N/(m/s), F2 %.4f N/(m/s)^2\n",
              s.road_load_source.c_str(), s.road_load.f0_n, s.road_load.f1_n_per_m_s, s.road_load.f2_n_per_m2_s2);
  if (s.street_compared) {
    std::printf("  vs street model         energy %+.2f %% (street %.4f kWh), battery power RMSE %.0f W, rho %.5f\n",
                s.deviation.energy_diff_pct, s.street_battery_j / 3.6e6, s.deviation.rmse_w, s.deviation.pearson);
  }
  std::printf("  speed tracking          RMSE %.3f km/h, max %.2f km/h\n", s.speed_rmse_kmh, s.max_speed_error_kmh);
  if (s.interrupted) std::printf("  INTERRUPTED             after %.1f s\n", s.duration_s);
}

}  // namespace

int RunRollerReplay(const ReplayOptions& o) {
  roller::RollerOptions opt = RollerOptionsFrom(o);
  const io::DriveCycle cycle = io::LoadDriveCycle(o.cycle);
  const vehicle::VehicleParams vehicle =
      vehicle::LoadVehicle(o.vehicle.empty() ? vehicle::DefaultVehiclePath() : o.vehicle);
  const double rate_hz = o.rate_hz == 0.0 ? 10.0 : o.rate_hz;
  if (!(rate_hz > 0.0)) throw std::invalid_argument("--rate must be > 0");
  opt.record_interval_s = 1.0 / rate_hz;
  core::TimeSeries series;
  const roller::RollerSummary s = roller::RunRollerDyno(vehicle, cycle, opt, o.csv.empty() ? nullptr : &series);
  if (!o.csv.empty()) io::WriteTimeSeriesCsv(o.csv, series);
  nlohmann::json j = report::RollerSummaryJson(s, opt);
  const RunVerdict verdict = JudgeRun(j, roller::CheckRollerResult(s), RunEvents{s.interrupted, false, ""});
  if (o.json) {
    if (!o.csv.empty()) j["csv"] = o.csv;
    std::cout << SummaryJsonText(j) << "\n";
  } else {
    PrintRollerSummary(s, opt);
    if (!o.csv.empty()) std::printf("  time series             %s (%zu rows)\n", o.csv.c_str(), series.rows());
  }
  std::fflush(stdout);
  PrintVerdict(verdict);
  return verdict.exit_code();
}

}  // namespace velbench::app
