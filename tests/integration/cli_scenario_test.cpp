// SPDX-License-Identifier: Apache-2.0
// `velbench scenario` as a separate process: listing, summary, JSON, CSV determinism, errors.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

using velbench::testing::RunCli;
using Result = velbench::testing::CliResult;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(CliScenario, ListsScenarios) {
  const Result r = RunCli("scenario --list");
  ASSERT_EQ(r.status, 0);
  for (const char* name : {"torque-inversion", "noise", "delay-sweep", "param-uncertainty", "two-wheel", "mismatch"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST(CliScenario, JsonSummaryHasDocumentedKeys) {
  const Result r = RunCli("scenario torque-inversion --controller LQI --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"peak_error_rad_s", "recovery_time_s", "offset_end_rad_s", "max_machine_moment_nm",
                          "rms_machine_moment_nm", "stable", "tripped", "steps", "wall_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["controller"], "LQI");
  EXPECT_TRUE(j["stable"].get<bool>());
}

TEST(CliScenario, SameSeedGivesBitIdenticalCsv) {
  const std::string a = Temp("a.csv"), b = Temp("b.csv");
  ASSERT_EQ(RunCli("scenario noise --seed 11 --csv " + a).status, 0);
  ASSERT_EQ(RunCli("scenario noise --seed 11 --csv " + b).status, 0);
  const std::string ta = Slurp(a), tb = Slurp(b);
  EXPECT_GT(ta.size(), 100000u);
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(ta.substr(0, 4), "t_s,");
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(CliScenario, MismatchReportsTheSafetyTrip) {
  const Result r = RunCli("scenario mismatch --controller LQI");
  EXPECT_EQ(r.status, 4) << r.out;  // the safety monitor trips on the divergence: exit 4
  EXPECT_NE(r.out.find("UNSTABLE, safety trip (divergence)"), std::string::npos) << r.out;
}

TEST(CliScenario, BadInputFailsClearly) {
  const Result unknown = RunCli("scenario no-such-scenario");
  EXPECT_NE(unknown.status, 0);
  EXPECT_NE(unknown.out.find("unknown scenario 'no-such-scenario'"), std::string::npos) << unknown.out;
  const Result controller = RunCli("scenario torque-inversion --controller MPC");
  EXPECT_NE(controller.status, 0);
  EXPECT_NE(controller.out.find("unknown controller 'MPC'"), std::string::npos) << controller.out;
}

}  // namespace
