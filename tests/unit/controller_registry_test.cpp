// SPDX-License-Identifier: Apache-2.0
// Every row of the controller registry through each place a controller goes: its names, its LCM
// code, the loop analysis `velbench analyze` runs, a short scenario and the bench daemon's core.
// A new row is checked here without a new test (docs/design-notes.md, "How to add a controller").
#include "velbench/control/controller_registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>
#include <velbench/controller_status_t.hpp>

#include "velbench/control/bench_analysis.hpp"
#include "velbench/bench/simulated_bench.hpp"
#include "velbench/daemon/bench_core.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/scenario/scenario_library.hpp"
#include "velbench/scenario/scenario_runner.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::control {

// gtest prints a parameter by its name (not as 64 bytes).
void PrintTo(const ControllerEntry& e, std::ostream* os) { *os << e.name; }

namespace {

const loop::BenchConfig& Config() {
  static const loop::BenchConfig config = loop::LoadBenchConfig(loop::DefaultBenchConfigPath());
  return config;
}

// The constants of lcmtypes/velbench/controller_status_t.lcm by registry name. A new controller
// adds its constant to the .lcm file and here.
const std::map<std::string, std::int8_t>& LcmConstants() {
  static const std::map<std::string, std::int8_t> constants{{"PI", velbench::controller_status_t::PI},
                                                            {"LQ", velbench::controller_status_t::LQ},
                                                            {"LQI", velbench::controller_status_t::LQI},
                                                            {"LQI*", velbench::controller_status_t::LQI_STAR}};
  return constants;
}

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool Finite(const FrequencyReport& r) {
  return std::isfinite(r.Ms) && std::isfinite(r.Ms_omega_rad_s) && std::isfinite(r.phase_margin_deg) &&
         !std::isnan(r.gain_margin_db) && std::isfinite(r.bandwidth_rad_s) && std::isfinite(r.T_peak) &&
         std::isfinite(r.noise_gain_at_1e5) && std::isfinite(r.noise_cl_peak);
}

class RegistryEntry : public ::testing::TestWithParam<ControllerEntry> {};

TEST_P(RegistryEntry, NamesParseBackToTheEntry) {
  const ControllerEntry& e = GetParam();
  EXPECT_STREQ(ToString(e.kind), e.name);
  EXPECT_EQ(ParseAxleControllerKind(e.name), e.kind);
  EXPECT_EQ(ParseAxleControllerKind(Lowercase(e.name)), e.kind);
  if (e.alias != nullptr) {
    EXPECT_EQ(ParseAxleControllerKind(Lowercase(e.alias)), e.kind);
  }
  EXPECT_EQ(FindController(e.kind).name, e.name);
  EXPECT_GT(std::string(e.description).size(), 10u);
}

TEST_P(RegistryEntry, LcmCodeIsTheMessageConstant) {
  const ControllerEntry& e = GetParam();
  const auto it = LcmConstants().find(e.name);
  ASSERT_NE(it, LcmConstants().end()) << e.name << ": add its constant to lcmtypes/velbench/controller_status_t.lcm "
                                      << "and to LcmConstants() in this test";
  EXPECT_EQ(e.lcm_code, it->second) << e.name;
}

// What `velbench analyze` computes for this entry (AnalyzeBench calls the same function).
TEST_P(RegistryEntry, LoopAnalysisGivesFiniteFigures) {
  const ControllerEntry& e = GetParam();
  const loop::BenchConfig& cfg = Config();
  const LoopDelays delays{cfg.loop.drive.alpha_t_rad_s, cfg.loop.T_d_s, cfg.loop.T_m_s, false};
  const ControllerAnalysis a = AnalyzeController(cfg.PlantModel(), e, cfg.Controllers(), delays);
  EXPECT_EQ(a.kind, e.kind);
  ASSERT_NE(a.gains.forms, nullptr);
  for (const NamedGain& g : a.gains.forms->Gains(a.gains)) EXPECT_TRUE(g.value.allFinite()) << e.name << " " << g.name;
  ASSERT_GT(a.closed_loop_poles.size(), 0);
  EXPECT_TRUE(a.closed_loop_poles.allFinite()) << e.name;
  EXPECT_LT(a.closed_loop_poles.real().maxCoeff(), 0.0) << e.name;
  EXPECT_TRUE(Finite(a.ideal)) << e.name;
  EXPECT_TRUE(Finite(a.with_delays)) << e.name;
  EXPECT_TRUE(std::isfinite(a.spectral_abscissa)) << e.name;
  EXPECT_TRUE(a.stable) << e.name;  // the default bench: every controller stable
  EXPECT_GT(a.max_stable_Tm_s, cfg.loop.T_m_s) << e.name;
}

// A shortened S1 (the moment inversion at 1.2 s instead of 4 s) on the simulated bench.
TEST_P(RegistryEntry, RunsAScenario) {
  const ControllerEntry& e = GetParam();
  const loop::BenchSetup setup = loop::BenchSetup::FromConfig(Config());
  scenario::ScenarioSpec spec = scenario::FindScenario("torque-inversion")->make();
  spec.duration_s = 2.0;
  spec.drive_moment = scenario::SmoothProfile(1000.0);
  spec.drive_moment.To(1.2, 0.0, -1000.0);
  spec.event_time_s = 1.2;
  const scenario::RunSummary r = scenario::RunScenario(setup, spec, {.controller = e.kind, .record_every = 0});
  EXPECT_EQ(r.controller, e.kind);
  EXPECT_EQ(r.steps, std::llround(spec.duration_s / setup.step_s)) << e.name;
  EXPECT_FALSE(r.tripped) << e.name;
  EXPECT_TRUE(std::isfinite(r.rms_error_rad_s)) << e.name;
  EXPECT_LT(r.peak_error_rad_s, 20.0) << e.name;  // the wheels follow the 104.7 rad/s ramp
  EXPECT_GT(r.max_command_nm, 0.0) << e.name;
}

// The bench daemon's core with this controller, the car's pedal at 20 % for 500 periods.
TEST_P(RegistryEntry, DrivesTheDaemonCore) {
  const ControllerEntry& e = GetParam();
  const loop::BenchSetup setup = loop::BenchSetup::FromConfig(Config());
  bench::SimulatedTwoWheelBench hardware(setup.bench);
  hardware.Configure();
  hardware.Activate();
  daemon::BenchCore core(setup, vehicle::LoadVehicleConfig(vehicle::DefaultVehiclePath()), hardware,
                         {.controller = e.kind});
  EXPECT_EQ(core.controller().kind(), e.kind);
  daemon::CarInputs in;
  in.accel_pedal_pct = 20.0;
  in.pedal_age_s = in.brake_age_s = 0.001;
  for (int k = 0; k < 500; ++k) core.Step(in);
  EXPECT_FALSE(core.faulted()) << e.name;
  EXPECT_TRUE(std::isfinite(core.SpeedRmse(0)) && std::isfinite(core.SpeedRmse(1))) << e.name;
  EXPECT_TRUE(std::isfinite(core.MomentRmse())) << e.name;
}

std::string TestName(const ::testing::TestParamInfo<ControllerEntry>& info) {
  std::string name;
  for (const char c : std::string(info.param.name))
    name += std::isalnum(static_cast<unsigned char>(c)) ? std::string(1, c) : "Star";
  return name;
}

INSTANTIATE_TEST_SUITE_P(ControllerRegistry, RegistryEntry,
                         ::testing::ValuesIn(ControllerRegistry().begin(), ControllerRegistry().end()), TestName);

TEST(ControllerRegistry, KindsNamesAndCodesAreUnique) {
  std::set<AxleControllerKind> kinds;
  std::set<std::string> names;
  std::set<int> codes;
  for (const ControllerEntry& e : ControllerRegistry()) {
    EXPECT_TRUE(kinds.insert(e.kind).second) << e.name;
    EXPECT_TRUE(names.insert(Lowercase(e.name)).second) << e.name;
    if (e.alias != nullptr) {
      EXPECT_TRUE(names.insert(Lowercase(e.alias)).second) << e.alias;
    }
    EXPECT_TRUE(codes.insert(e.lcm_code).second) << e.name;
  }
  EXPECT_EQ(LcmConstants().size(), ControllerRegistry().size());
}

TEST(ControllerRegistry, UnknownNameListsTheRegistry) {
  EXPECT_EQ(ControllerNameList(), "PI, LQ, LQI or LQI*");
  try {
    ParseAxleControllerKind("MPC");
    FAIL() << "MPC parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown controller 'MPC' (expected PI, LQ, LQI or LQI*)");
  }
  EXPECT_THROW(ParseAxleControllerKind("LQ*"), std::invalid_argument);
  EXPECT_THROW(ParseAxleControllerKind("*"), std::invalid_argument);
  EXPECT_THROW(ParseAxleControllerKind(""), std::invalid_argument);
}

// `velbench analyze` lists the entries with their own speed loop, in registry order.
TEST(ControllerRegistry, AnalyzeListsTheEntriesWithTheirOwnSpeedLoop) {
  const loop::BenchConfig& cfg = Config();
  const BenchAnalysis a = AnalyzeBench(cfg.PlantModel(), cfg.Controllers(), LoopDelays{});
  std::vector<AxleControllerKind> expected;
  for (const ControllerEntry& e : ControllerRegistry()) {
    if (e.in_analyze_report) expected.push_back(e.kind);
  }
  std::vector<AxleControllerKind> listed;
  for (const ControllerAnalysis& c : a.controllers) listed.push_back(c.kind);
  EXPECT_EQ(listed, expected);
}

}  // namespace
}  // namespace velbench::control
