// SPDX-License-Identifier: Apache-2.0
// Issue 18: any configuration key set by its dotted path (io::ConfigOverride) before the file is
// read, for the Python API and the sweep points; errors in an override name its source and line.
#include <gtest/gtest.h>

#include <string>

#include "velbench/io/config_path.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::io {
namespace {

std::string BenchPath() { return loop::DefaultBenchConfigPath(); }

// The error text of loading the default bench with `overrides`; empty if it loads.
std::string BenchError(const ConfigOverrides& overrides) {
  try {
    loop::LoadBenchConfig(BenchPath(), overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigOverride, SetsAnExistingKey) {
  const loop::BenchConfig nominal = loop::LoadBenchConfig(BenchPath());
  const loop::BenchConfig changed = loop::LoadBenchConfig(BenchPath(), {{.key = "plant.J_W_kgm2", .value = "0.2"}});
  EXPECT_DOUBLE_EQ(nominal.loop.plant.J_W_kgm2, 0.1243);
  EXPECT_DOUBLE_EQ(changed.loop.plant.J_W_kgm2, 0.2);
  EXPECT_DOUBLE_EQ(changed.loop.plant.J_M_kgm2, nominal.loop.plant.J_M_kgm2);  // the rest as in the file
}

TEST(ConfigOverride, LaterOverridesWinAndOptionalSectionsAreCreated) {
  const loop::BenchConfig cfg = loop::LoadBenchConfig(
      BenchPath(), {{.key = "sensor.T_m_s", .value = "1e-3"}, {.key = "sensor.T_m_s", .value = "2e-3"}});
  EXPECT_DOUBLE_EQ(cfg.loop.T_m_s, 2e-3);
  const vehicle::VehicleParams v =
      vehicle::LoadVehicle("a_class_research_ev", {{.key = "ambient_K", .value = "268.15"}});
  EXPECT_DOUBLE_EQ(v.ambient_K, 268.15);
}

TEST(ConfigOverride, BadValueNamesTheOverrideSourceLineAndKey) {
  const std::string e = BenchError({{.key = "plant.J_W_kgm2", .value = "-1", .source = "sweeps/x.yaml", .line = 7}});
  EXPECT_EQ(e.rfind("sweeps/x.yaml:7: plant.J_W_kgm2: must be > 0", 0), 0U) << e;
  EXPECT_NE(e.find("(overriding " + BenchPath() + ")"), std::string::npos) << e;
  const std::string text = BenchError({{.key = "plant.J_W_kgm2", .value = "heavy", .source = "s.yaml", .line = 3}});
  EXPECT_EQ(text.rfind("s.yaml:3: plant.J_W_kgm2: expected a finite number, got 'heavy'", 0), 0U) << text;
}

TEST(ConfigOverride, UnknownKeyIsAnErrorAtTheOverride) {
  const std::string e = BenchError({{.key = "plant.J_X_kgm2", .value = "1", .source = "s.yaml", .line = 12}});
  EXPECT_EQ(e.rfind("s.yaml:12: plant.J_X_kgm2: unknown key", 0), 0U) << e;
  const std::string section = BenchError({{.key = "plantt.J_W_kgm2", .value = "1", .source = "s.yaml", .line = 4}});
  EXPECT_EQ(section.rfind("s.yaml:4: plantt: unknown key", 0), 0U) << section;
}

TEST(ConfigOverride, MalformedKeysAndValuesAreErrors) {
  EXPECT_EQ(BenchError({{.key = "plant..J_W_kgm2", .value = "1", .source = "cli", .line = 1}})
                .rfind("cli:1: plant..J_W_kgm2: an override key is a dotted path", 0),
            0U);
  EXPECT_EQ(BenchError({{.key = "plant.J_W_kgm2.x", .value = "1", .source = "cli", .line = 1}})
                .rfind("cli:1: plant.J_W_kgm2: is not a mapping in " + BenchPath(), 0),
            0U);
  EXPECT_EQ(BenchError({{.key = "plant.J_W_kgm2", .value = "[1, 2", .source = "cli", .line = 2}})
                .rfind("cli:2: plant.J_W_kgm2: YAML syntax error in the value", 0),
            0U);
}

TEST(ConfigOverride, ANestedMappingValueIsLocatedAtItsOverride) {
  const std::string e =
      BenchError({{.key = "drive", .value = "{alpha_t_rad_s: 1800, T_d_s: -1}", .source = "s.yaml", .line = 2}});
  EXPECT_EQ(e.rfind("s.yaml:2: drive.T_d_s: must be >= 0", 0), 0U) << e;
}

}  // namespace
}  // namespace velbench::io
