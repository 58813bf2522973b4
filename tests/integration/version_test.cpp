// SPDX-License-Identifier: Apache-2.0
// The version comes from one place, `project(velbench VERSION ...)` in the top CMakeLists.txt
// (passed in here as VELBENCH_PROJECT_VERSION, not written again): `velbench --version`,
// `velbenchd --version`, the --json summaries of both and the LCM run summary the daemon publishes
// all print it (issue 21).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"
#include "velbench/run_summary_t.hpp"

namespace {

using velbench::testing::RunShell;

const std::string kProjectVersion = VELBENCH_PROJECT_VERSION;

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_version_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(Version, BothProgramsPrintTheCmakeProjectVersion) {
  const velbench::testing::CliResult cli = RunShell(std::string(VELBENCH_CLI) + " --version 2>&1");
  EXPECT_EQ(cli.status, 0);
  EXPECT_EQ(cli.out, "velbench " + kProjectVersion + "\n");
  const velbench::testing::CliResult daemon = RunShell(std::string(VELBENCHD) + " --version 2>&1");
  EXPECT_EQ(daemon.status, 0);
  EXPECT_EQ(daemon.out, "velbenchd " + kProjectVersion + "\n");
}

TEST(Version, JsonSummariesCarryIt) {
  for (const std::string args : {"analyze --json", "replay --model street --cycle wltc_class1 --json"}) {
    const velbench::testing::CliResult r = RunShell(std::string(VELBENCH_CLI) + " " + args + " 2>/dev/null");
    ASSERT_EQ(r.status, 0) << args;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("version"), kProjectVersion) << args;
  }
}

// velbenchd on a 1 s candump log (sim clock, LCM in memory, every message also in a log file):
// its --json summary and the run_summary_t it publishes carry the version.
TEST(Version, DaemonSummaryAndLcmRunSummaryCarryIt) {
  const std::string can_log = Temp("pedal.log"), config = Temp("daemon.yaml"), lcm_log = Temp("run.lcmlog");
  {
    std::ofstream log(can_log);
    char line[64];
    for (int i = 0; i <= 100; ++i) {  // 10 ms apart
      std::snprintf(line, sizeof line, "(%d.%06d) vcan0 100#0000000000000000\n", 1700000000 + i / 100,
                    (i % 100) * 10000);
      log << line;
    }
  }
  std::ofstream(config) << "bench: " << VELBENCH_SOURCE_DIR << "/config/bench/default.yaml\n"
                        << "vehicle: a_class_research_ev\n"
                        << "realtime: {priority: 0, cpu: -1, lock_memory: false}\n"
                        << "can: {url: 'log:" << can_log << "?fast', dbc: '" << VELBENCH_SOURCE_DIR
                        << "/config/can/vehicle.dbc', input_timeout_s: 0.05}\n"
                        << "lcm: {url: 'memq://', state_rate_hz: 100, stats_rate_hz: 10}\n";
  const velbench::testing::CliResult r =
      RunShell(std::string(VELBENCHD) + " --config " + config + " --clock sim --auto-start --json --lcm-log " +
               lcm_log + " 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("version"), kProjectVersion);

  lcm::LogFile log(lcm_log, "r");
  ASSERT_TRUE(log.good());
  int summaries = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != "VELBENCH_SUMMARY") continue;
    velbench::run_summary_t m;
    ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
    EXPECT_EQ(m.version, kProjectVersion);
    ++summaries;
  }
  EXPECT_EQ(summaries, 1);
  std::filesystem::remove(can_log);
  std::filesystem::remove(config);
  std::filesystem::remove(lcm_log);
}

}  // namespace
