// SPDX-License-Identifier: Apache-2.0
// Sweep specs (docs/sweeps.md): what the loader rejects before any point runs (file, line, key),
// and the expansion: fixed order, per-point seeds and draws that depend only on the spec's seed
// and the point's index, a hash that names the inputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "test_support.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/sweep/sweep.hpp"

namespace velbench::sweep {
namespace {

namespace fs = std::filesystem;

// Writes `text` to a spec file of this test and returns its path.
std::string WriteSpec(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / ("velbench_sweep_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / (std::string(info->name()) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

const char* kSmallGrid =
    "study: scenario\n"
    "scenario: torque-inversion\n"
    "duration_s: 0.5\n"
    "controllers: [PI, LQI]\n"
    "grid:\n"
    "  sensor.T_m_s: {from: 1.0e-3, to: 2.0e-3, steps: 3}\n"
    "  plant.J_W_kgm2: {values: [0.1243, 0.2]}\n"
    "metric: stable\n";

// Expects LoadSweepSpec(text) to fail at the spec's `line` naming `key`.
void ExpectSpecError(const std::string& text, int line, const std::string& key) {
  const std::string path = WriteSpec(text);
  try {
    (void)LoadSweepSpec(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const io::ConfigError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(SweepSpec, ShippedSpecsLoadAndExpandToTheirProduct) {
  for (const char* name : {"delay_boundary", "param_uncertainty", "consumption"}) {
    const SweepSpec spec = LoadSweepSpec(velbench::testing::SourcePath(std::string("config/sweeps/") + name + ".yaml"));
    std::size_t expected = spec.configs.size() * std::max<std::size_t>(1, spec.controllers.size()) *
                           std::max<std::size_t>(1, spec.cycles.size()) * std::max(1, spec.draws);
    for (const GridAxis& a : spec.grid) expected *= a.values.size();
    EXPECT_EQ(ExpandSweep(spec).size(), expected) << name;
  }
}

TEST(SweepSpec, UnknownTopLevelKeyNamesItsLine) { ExpectSpecError(std::string(kSmallGrid) + "drawz: 3\n", 9, "drawz"); }

TEST(SweepSpec, UnknownConfigurationKeyNamesTheSpecLine) {
  ExpectSpecError("study: scenario\nscenario: torque-inversion\ngrid:\n  plant.J_W_kgm3: {values: [0.2]}\n", 4,
                  "plant.J_W_kgm3");
}

TEST(SweepSpec, WrongTypeOfASweptValueNamesTheSpecLine) {
  ExpectSpecError("study: scenario\nscenario: torque-inversion\ngrid:\n  sensor.T_m_s: {values: [1.0e-3, fast]}\n", 4,
                  "sensor.T_m_s");
}

TEST(SweepSpec, OutOfRangeSetValueNamesTheSpecLine) {
  ExpectSpecError("study: scenario\nscenario: torque-inversion\nset:\n  plant.J_W_kgm2: 1.0e9\n", 4, "plant.J_W_kgm2");
}

TEST(SweepSpec, EmptyRangesAreErrors) {
  const std::string head = "study: scenario\nscenario: torque-inversion\ngrid:\n";
  ExpectSpecError(head + "  sensor.T_m_s: {values: []}\n", 4, "grid.sensor.T_m_s.values");
  ExpectSpecError(head + "  sensor.T_m_s: {from: 1.0e-3, to: 2.0e-3, steps: 0}\n", 4, "grid.sensor.T_m_s.steps");
  ExpectSpecError(head + "  sensor.T_m_s: {from: 1.0e-3, to: 1.0e-3, steps: 4}\n", 4, "grid.sensor.T_m_s.to");
  ExpectSpecError(head + "  sensor.T_m_s: {from: 1.0e-3, to: 2.0e-3, steps: 2}\ncontrollers: []\n", 5, "controllers");
  ExpectSpecError(
      "study: scenario\nscenario: torque-inversion\nmonte_carlo:\n  draws: 5\n  parameters:\n"
      "    plant.J_W_kgm2: {distribution: uniform, from: 1.5, to: 0.5, scale: true}\n",
      6, "monte_carlo.parameters.plant.J_W_kgm2.to");
}

TEST(SweepSpec, AValueGivenTwiceIsAnError) {
  const std::string head = "study: scenario\nscenario: torque-inversion\n";
  ExpectSpecError(head + "grid:\n  plant.J_W_kgm2: {values: [0.2, 0.3, 0.2]}\n", 4, "grid.plant.J_W_kgm2.values");
  ExpectSpecError(head + "grid:\n  plant.J_W_kgm2: {from: 0.2, to: 0.2000000000000001, steps: 10}\n", 4,
                  "grid.plant.J_W_kgm2.steps");
  ExpectSpecError(head + "controllers: [PI, LQ, PI]\n", 3, "controllers");
  ExpectSpecError(head + "seeds: [1, 2, 1]\n", 3, "seeds");
}

TEST(SweepSpec, NamesAreCheckedAtLoad) {
  ExpectSpecError("study: scenario\nscenario: torque-inversion\ncontrollers: [PI, PID]\n", 3, "controllers");
  ExpectSpecError("study: scenario\nscenario: delay-sweep\n", 2, "scenario");
  ExpectSpecError("study: scenario\nscenario: torque-inversion\nmetric: stabel\n", 3, "metric");
  ExpectSpecError("study: street\ncycles: [nedc, wltc_class9]\n", 2, "cycles");
}

TEST(SweepExpand, GridOrderFirstAxisSlowestAndEveryPointDistinct) {
  const SweepSpec spec = LoadSweepSpec(WriteSpec(kSmallGrid));
  const std::vector<SweepPoint> points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 2u * 3u * 2u);
  std::set<std::string> hashes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].index, static_cast<std::int64_t>(i));
    hashes.insert(points[i].hash);
  }
  EXPECT_EQ(hashes.size(), points.size());
  EXPECT_EQ(points[0].controller, "PI");
  EXPECT_EQ(points[6].controller, "LQI");
  ASSERT_EQ(points[1].overrides.size(), 2u);
  EXPECT_EQ(points[0].overrides[0].value, points[1].overrides[0].value);  // J_W varies fastest
  EXPECT_NE(points[0].overrides[1].value, points[1].overrides[1].value);
  EXPECT_EQ(points[1].overrides[1].source, spec.path);
  EXPECT_EQ(points[1].overrides[1].line, 7);
}

TEST(SweepExpand, DrawsAndSeedsDependOnlyOnTheSpecSeedAndIndex) {
  const std::string mc =
      "study: scenario\nscenario: torque-inversion\nseed: 7\nmonte_carlo:\n  draws: DRAWS\n  parameters:\n"
      "    plant.K_Ax_nm_per_rad: {distribution: uniform, from: 0.5, to: 1.5, scale: true}\n"
      "    plant.J_W_kgm2: {distribution: normal, mean: 0.2, std: 0.01}\n";
  auto with = [&](const std::string& draws) {
    std::string text = mc;
    text.replace(text.find("DRAWS"), 5, draws);
    return ExpandSweep(LoadSweepSpec(WriteSpec(text)));
  };
  const auto ten = with("10");
  const auto twenty = with("20");
  const auto again = with("10");
  for (std::size_t i = 0; i < ten.size(); ++i) {
    EXPECT_EQ(ten[i].seed, twenty[i].seed);
    EXPECT_EQ(ten[i].hash, twenty[i].hash);
    EXPECT_EQ(ten[i].overrides[0].value, again[i].overrides[0].value);
    const double k = std::stod(ten[i].overrides[0].value);
    EXPECT_GE(k, 0.5 * 7700.0);
    EXPECT_LE(k, 1.5 * 7700.0);
  }
  EXPECT_NE(ten[0].seed, ten[1].seed);
  EXPECT_NE(ten[0].overrides[1].value, ten[1].overrides[1].value);
}

TEST(SweepExpand, HashNamesTheInputsNotTheIndexOrTheSpecLine) {
  SweepPoint p = ExpandSweep(LoadSweepSpec(WriteSpec(kSmallGrid)))[3];
  const SweepPoint round_trip = PointFromJson(PointToJson(p));
  EXPECT_EQ(PointToJson(round_trip), PointToJson(p));
  // Moving the grid one line down in the spec keeps every hash.
  const auto moved = ExpandSweep(LoadSweepSpec(WriteSpec(std::string("# a comment\n") + kSmallGrid)));
  EXPECT_EQ(moved[3].hash, p.hash);
  EXPECT_NE(moved[3].overrides[0].line, p.overrides[0].line);
}

TEST(SweepRun, APointGivesTheSameMetricsEveryRunAndABadValueNamesTheSpec) {
  const SweepSpec spec = LoadSweepSpec(WriteSpec(kSmallGrid));
  SweepPoint p = ExpandSweep(spec)[0];
  const nlohmann::json a = RunSweepPoint(p);
  const nlohmann::json b = RunSweepPoint(PointFromJson(PointToJson(p)));
  EXPECT_EQ(a["metrics"], b["metrics"]);
  EXPECT_DOUBLE_EQ(a["metrics"]["duration_s"].get<double>(), 0.5);
  EXPECT_GT(a["wall_s"].get<double>(), 0.0);
  p.overrides[1].value = "-1";
  try {
    (void)RunSweepPoint(p);
    ADD_FAILURE() << "J_W = -1 ran";
  } catch (const io::ConfigError& e) {
    EXPECT_EQ(e.file(), spec.path);
    EXPECT_EQ(e.line(), 7);
  }
}

TEST(SweepRun, AStreetPointRunsItsVehicleAndCycleWithTheSweptValue) {
  const SweepSpec spec =
      LoadSweepSpec(WriteSpec("study: street\nvehicles: [nissan_leaf_40kwh]\ncycles: [nedc]\n"
                              "grid:\n  ambient_K: {values: [263.15, 298.15]}\n"));
  const std::vector<SweepPoint> points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 2u);
  const nlohmann::json cold = RunSweepPoint(points[0]);
  EXPECT_EQ(cold["metrics"]["cycle"], "nedc");
  EXPECT_GT(cold["metrics"]["consumption_wh_per_km"].get<double>(), 0.0);
  EXPECT_FALSE(cold["metrics"].contains("wall_s"));  // the point's own is at the top
  SweepPoint bad = points[1];
  bad.overrides[0].value = "1000";  // outside [200, 350] K
  EXPECT_THROW((void)RunSweepPoint(bad), io::ConfigError);
}

}  // namespace
}  // namespace velbench::sweep
