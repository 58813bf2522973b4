// SPDX-License-Identifier: Apache-2.0
// Issue 14: wrong results must not leave with exit 0. Each test is one item of the issue with its
// input (or its minimal form); exit codes from core/exit_codes.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/core/step_count.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/result_checks.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace {

using velbench::testing::RunCli;
using velbench::testing::RunCliStdout;
namespace core = velbench::core;
namespace vehicle = velbench::vehicle;

std::string WriteFile(const std::string& name, const std::string& text) {
  std::string path = (std::filesystem::temp_directory_path() / ("velbench_validity_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

nlohmann::json StreetJson(const std::string& cycle, const std::string& mode, int* status) {
  const std::string err = WriteFile("street.err", "");
  const auto r = RunCliStdout("replay --model street --quiet --json --mode " + mode + " --cycle " + cycle, err);
  *status = r.status;
  return nlohmann::json::parse(r.out);
}

// Item 1: 32 km/h to standstill in 2 s (4.4 m/s², 71 % of what the driven axle's tires transmit).
// Before: wheel energy 10.5 MJ for 142 m, motor losses -23.7 MJ, residual 29.8, exit 0 (the
// braked wheel overshot the Magic Formula's peak, whose force reverses beyond kappa 0.22 with
// E_x = 1.37, and ran away backwards). Now it agrees with forward mode and closes its balance.
TEST(ResultValidity, HardStopInBackwardModeIsRightAndAgreesWithForward) {
  const std::string cycle = WriteFile("hard_stop.csv", "time_s,speed_kmh\n0,0\n10,32\n20,32\n22,0\n30,0\n");
  int status = -1;
  const nlohmann::json b = StreetJson(cycle, "backward", &status);
  ASSERT_EQ(status, core::kExitOk) << b.dump(2);
  const nlohmann::json f = StreetJson(cycle, "forward", &status);
  ASSERT_EQ(status, core::kExitOk);
  EXPECT_TRUE(b["valid"].get<bool>());
  EXPECT_LT(b["energy_balance_residual"].get<double>(), 1e-12);
  EXPECT_EQ(b["friction_limit_steps"].get<long long>(), 0);
  for (const char* loss : {"motor", "inverter", "gear", "battery", "brake"})
    EXPECT_GE(b["losses_j"][loss].get<double>(), 0.0) << loss;
  // The wheels' work is of the order of the kinetic energy (1/2 m v² = 60 kJ) plus the road load,
  // not megajoules; backward and forward consumption within 2 % (the 3 s stop: 0.2 %).
  EXPECT_LT(b["wheel_traction_energy_j"].get<double>(), 2e5);
  EXPECT_NEAR(b["consumption_wh_per_km"].get<double>() / f["consumption_wh_per_km"].get<double>(), 1.0, 0.02);
}

// Item 1, beyond the limit: 32 km/h to 0 in 1 s (8.9 m/s²) asks more of the driven axle than its
// two tires transmit (backward mode puts all braking there, eq. 2.2): invalid, exit 3, and says so.
TEST(ResultValidity, StopBeyondTheDrivenAxlesFrictionIsInvalid) {
  const std::string cycle = WriteFile("stop_1s.csv", "time_s,speed_kmh\n0,0\n10,32\n20,32\n21,0\n30,0\n");
  const auto r = RunCli("replay --model street --quiet --cycle " + cycle);
  EXPECT_EQ(r.status, core::kExitInvalidResult) << r.out;
  EXPECT_NE(r.out.find("RESULTS INVALID"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("more of the driven wheels than the tires transmit"), std::string::npos) << r.out;
  int status = -1;
  const nlohmann::json j = StreetJson(cycle, "backward", &status);
  EXPECT_EQ(status, core::kExitInvalidResult);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_EQ(j["invalid_reasons"].size(), 1u);
  EXPECT_GT(j["friction_limit_steps"].get<long long>(), 0);
}

// Item 2: the checks themselves, on bookings that break each one.
TEST(ResultValidity, EnergyChecksCatchEachKindOfBadBooking) {
  vehicle::StreetEnergy e;
  e.battery_j = 100.0;
  e.wheel_j = 90.0;
  e.loss_motor_j = 10.0;
  e.wheel_braking_j = -20.0;
  e.regen_j = 10.0;
  vehicle::EnergyMeterStats st;
  st.min_soc = 0.5;
  st.max_soc = 0.9;
  st.min_voltage_v = 300.0;
  auto problems = [&](const vehicle::StreetEnergy& energy, const vehicle::EnergyMeterStats& stats) {
    vehicle::ResultCheck c;
    vehicle::CheckEnergyFigures(energy, stats, "test", c);
    return c.problems;
  };
  EXPECT_TRUE(problems(e, st).empty());
  vehicle::StreetEnergy open_balance = e;
  open_balance.loss_motor_j = 9.0;  // residual 1 %
  ASSERT_EQ(problems(open_balance, st).size(), 1u);
  EXPECT_NE(problems(open_balance, st)[0].find("energy balance does not close"), std::string::npos);
  vehicle::EnergyMeterStats empty = st;
  empty.min_soc = -1e-3;
  EXPECT_NE(problems(e, empty).at(0).find("SOC left [0, 1]"), std::string::npos);
  vehicle::EnergyMeterStats dead = st;
  dead.min_voltage_v = -1655.6;
  EXPECT_NE(problems(e, dead).at(0).find("battery voltage fell to -1655.6 V"), std::string::npos);
  vehicle::StreetEnergy over = e;
  over.regen_j = 30.0;  // 150 % of the braking energy
  over.battery_j = 100.0;
  EXPECT_NE(problems(over, st).at(0).find("regenerated share is 150 %"), std::string::npos);
  vehicle::StreetEnergy nan = e;
  nan.aux_j = std::nan("");
  EXPECT_NE(problems(nan, st).at(0).find("not finite"), std::string::npos);
}

// Item 3: elevation 120 -> 1210 -> 122 m in 10 s steps at 30 km/h (an 85 degree slope).
TEST(ResultValidity, ElevationTypoIsAGradeErrorNamingTheLine) {
  const std::string cycle =
      WriteFile("elevation.csv", "time_s,speed_kmh,elevation_m\n0,30,120\n10,30,1210\n20,30,122\n30,30,122\n");
  const auto r = RunCli("replay --model street --quiet --cycle " + cycle);
  EXPECT_EQ(r.status, core::kExitBadInput) << r.out;
  EXPECT_NE(r.out.find(cycle + ":3: elevation_m: 120 -> 1210 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("grades beyond 45 %"), std::string::npos) << r.out;
  const std::string pct = WriteFile("slope.csv", "time_s,speed_kmh,slope_pct\n0,30,0\n10,30,60\n");
  const auto p = RunCli("replay --model street --quiet --cycle " + pct);
  EXPECT_EQ(p.status, core::kExitBadInput) << p.out;
  EXPECT_NE(p.out.find(pct + ":3: slope_pct: 60 is a grade of 60 %"), std::string::npos) << p.out;
}

// Item 4: time_min 1e307 (x 60 = inf) and time_s 1e300 printed "-9223372036854775808 steps".
TEST(ResultValidity, AbsurdTimesAreRejectedNamingTheLine) {
  for (const std::string& column : {std::string("time_min"), std::string("time_s")}) {
    const std::string value = column == "time_min" ? "1e307" : "1e300";
    const std::string cycle = WriteFile(column + ".csv", column + ",speed_kmh\n0,0\n" + value + ",10\n");
    const auto r = RunCli("replay --model street --quiet --cycle " + cycle);
    EXPECT_EQ(r.status, core::kExitBadInput) << r.out;
    EXPECT_NE(r.out.find(cycle + ":3: " + column + ": " + value), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("-9223372036854775808"), std::string::npos) << r.out;
  }
  EXPECT_THROW(core::StepCount(1e9, 1e-300, "run"), std::invalid_argument);
  EXPECT_THROW(core::StepCount(std::nan(""), 1e-3, "run"), std::invalid_argument);
  EXPECT_EQ(core::StepCount(1e9, 1e-3, "run"), 1000000000000LL);
}

// Item 5: an empty battery cannot start a run (initial_soc below the cells' empty point, where
// the OCV falls to cell_v_min: SOC 0.014 for the LiFePO4 cell at 25 °C).
TEST(ResultValidity, EmptyBatteryCannotStart) {
  vehicle::VehicleParams v;
  const double empty = vehicle::Battery::EmptySoc(v.battery, v.ambient_K - 273.15);
  EXPECT_GT(empty, 0.005);
  EXPECT_LT(empty, 0.03);
  v.initial_soc = 0.5 * empty;
  EXPECT_THROW(vehicle::RequireChargedBattery(v), std::invalid_argument);
  v.initial_soc = 0.9;
  EXPECT_NO_THROW(vehicle::RequireChargedBattery(v));
  std::ifstream in(std::string(VELBENCH_SOURCE_DIR) + "/config/vehicles/a_class_research_ev.yaml");
  std::string line, text;
  while (std::getline(in, line))
    text += (line.find("initial_soc:") != std::string::npos ? "  initial_soc: 0.005" : line) + "\n";
  const std::string path = WriteFile("empty_battery.yaml", text);
  const auto r = RunCli("replay --model street --quiet --cycle nedc --vehicle " + path);
  EXPECT_EQ(r.status, core::kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("the battery is empty"), std::string::npos) << r.out;
}

// Item 6: a tripped replay is not a successful one (the published gains on J_W = 0.464 diverge).
TEST(ResultValidity, SafetyTripHasItsOwnExitCode) {
  const std::string cycle = WriteFile("trip.csv", "time_s,speed_kmh\n0,0\n10,32\n20,32\n23,0\n30,0\n");
  const auto r = RunCli("replay --bench vel --quiet --config " + std::string(VELBENCH_SOURCE_DIR) +
                        "/config/bench/table_jw0464.yaml --cycle " + cycle);
  EXPECT_EQ(r.status, core::kExitSafetyTrip) << r.out;
  EXPECT_NE(r.out.find("SAFETY TRIP"), std::string::npos) << r.out;
}

// Item 17: a very long cycle may run, but says up front how long it will take; SIGINT stops it
// with the partial summary (exit 130).
TEST(ResultValidity, LongRunPrintsItsExpectedWallTime) {
  const std::string cycle = WriteFile("long.csv", "time_s,speed_kmh\n0,0\n1e9,10\n");
  const auto r = velbench::testing::RunShell("timeout --preserve-status -s INT 4 " + std::string(VELBENCH_CLI) +
                                             " replay --model street --quiet --cycle " + cycle + " 2>&1");
  EXPECT_EQ(r.status, core::kExitInterrupted) << r.out;
  EXPECT_NE(r.out.find("expected wall time about"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("INTERRUPTED"), std::string::npos) << r.out;
}

}  // namespace
