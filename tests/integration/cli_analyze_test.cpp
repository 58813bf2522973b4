// SPDX-License-Identifier: Apache-2.0
// `velbench analyze` as a separate process: exit codes, JSON keys, configuration errors.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using velbench::testing::RunCli;
using Result = velbench::testing::CliResult;

std::string Source(const std::string& rel) { return std::string(VELBENCH_SOURCE_DIR) + "/" + rel; }

TEST(CliAnalyze, DefaultBenchJsonHasDocumentedKeys) {
  const Result r = RunCli("analyze --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["plant"]["poles"].size(), 5u);
  for (const char* c : {"PI", "LQ", "LQI"}) {
    const auto& cj = j["controllers"][c];
    for (const char* key :
         {"closed_loop_poles", "Ms", "phase_margin_deg", "gain_margin_db", "max_stable_Tm_s", "stable"}) {
      EXPECT_TRUE(cj.contains(key)) << c << "." << key;
    }
    EXPECT_TRUE(cj["stable"].get<bool>()) << c;
  }
  EXPECT_EQ(j["controllers"]["LQ"]["K"].size(), 5u);
  EXPECT_EQ(j["controllers"]["LQI"]["K"].size(), 6u);
  EXPECT_NEAR(j["controllers"]["PI"]["Ms"].get<double>(), 2.38, 0.01);  // ch4a §7.2
}

// ch4a §3.3: `analyze` flags the published gains on the J_W = 0.464 plant as unstable.
TEST(CliAnalyze, DetectsPublishedGainsUnstableOnTableHubInertia) {
  const Result r = RunCli("analyze --json --config " + Source("config/bench/table_jw0464.yaml"));
  EXPECT_EQ(r.status, 3) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["all_stable"].get<bool>());
  EXPECT_FALSE(j["controllers"]["LQ"]["stable"].get<bool>());
  EXPECT_FALSE(j["controllers"]["LQI"]["stable"].get<bool>());
  const Result text = RunCli("analyze --config " + Source("config/bench/table_jw0464.yaml"));
  EXPECT_NE(text.out.find("NO (unstable)"), std::string::npos) << text.out;
}

class CliConfigErrors : public ::testing::TestWithParam<std::array<std::string, 3>> {};

TEST_P(CliConfigErrors, ExitNonZeroNamingFileLineAndKey) {
  const auto& [match, replacement, expected] = GetParam();
  std::ifstream in(Source("config/bench/default.yaml"));
  std::string line, text;
  while (std::getline(in, line)) {
    if (line.find(match) != std::string::npos) {
      if (!replacement.empty()) text += replacement + "\n";
    } else {
      text += line + "\n";
    }
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_cli_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  const Result r = RunCli("analyze --config " + path);
  std::filesystem::remove(path);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(path + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    BadConfigs, CliConfigErrors,
    ::testing::Values(std::array<std::string, 3>{"J_M_kgm2:", "  J_M_kgm2: -0.6", ":7: plant.J_M_kgm2: must be > 0"},
                      std::array<std::string, 3>{"D_Ax_nms_per_rad:", "", "plant.D_Ax_nms_per_rad: missing key"},
                      std::array<std::string, 3>{"T_m_s:", "  T_m_s: 7.0e-4\n  T_n_s: 1",
                                                 ":28: sensor.T_n_s: unknown key"}));

TEST(CliAnalyze, UnknownOptionAndMissingFileFailCleanly) {
  EXPECT_NE(RunCli("analyze --frobnicate").status, 0);
  EXPECT_NE(RunCli("analyze --config /nonexistent.yaml").status, 0);
}

// Issue 16: a transport dead time on the measurement path (the drives over UDP) adds to T_m; the
// margins shrink with it and match a configuration whose T_m is that much longer.
TEST(CliAnalyze, ExtraDelayAddsToTheMeasurementDeadTime) {
  const Result r = RunCli("analyze --json --extra-delay 0,100e-6");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["extra_delay"].size(), 2u);
  const auto& none = j["extra_delay"][0];
  const auto& one_cycle = j["extra_delay"][1];
  EXPECT_EQ(none["T_m_s"].get<double>(), j["delays"]["T_m_s"].get<double>());
  EXPECT_NEAR(one_cycle["T_m_s"].get<double>() - none["T_m_s"].get<double>(), 100e-6, 1e-15);
  for (const char* c : {"PI", "LQ", "LQI"}) {
    // With no extra delay: exactly the configured loop's margins.
    EXPECT_EQ(none["controllers"][c]["phase_margin_deg"], j["controllers"][c]["phase_margin_deg"]) << c;
    EXPECT_LT(one_cycle["controllers"][c]["phase_margin_deg"].get<double>(),
              none["controllers"][c]["phase_margin_deg"].get<double>())
        << c;
    EXPECT_NEAR(
        none["controllers"][c]["Tm_margin_s"].get<double>() - one_cycle["controllers"][c]["Tm_margin_s"].get<double>(),
        100e-6, 1e-9)
        << c;
    EXPECT_TRUE(one_cycle["controllers"][c]["stable"].get<bool>()) << c;
  }
  // A dead time the loops cannot take: exit 3, as for an unstable configuration.
  EXPECT_EQ(RunCli("analyze --extra-delay 0.01").status, 3);
  EXPECT_EQ(RunCli("analyze --extra-delay -1").status, 2);
}

}  // namespace
