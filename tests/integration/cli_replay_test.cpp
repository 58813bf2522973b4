// SPDX-License-Identifier: Apache-2.0
// `velbench replay --model street` as a separate process: summary, JSON keys, bad input.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace {

using velbench::testing::RunCli;

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_replay_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(CliReplay, StreetJsonHasDocumentedKeys) {
  const auto r = RunCli("replay --model street --cycle nedc --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"distance_m", "battery_energy_j", "consumption_wh_per_km", "regen_energy_j", "final_soc",
                          "wheel_energy_j", "energy_balance_residual"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"motor", "inverter", "gear", "battery", "brake", "aux"})
    EXPECT_TRUE(j["losses_j"].contains(key)) << key;
  EXPECT_NEAR(j["distance_m"].get<double>(), 11013.2, 1.0);
}

TEST(CliReplay, TextSummaryAndCsv) {
  const std::string csv = Temp("ok.csv");
  const auto r = RunCli("replay --cycle wltc_class1 --vehicle nissan_leaf_40kwh --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* text : {"consumption", "battery energy", "regenerated", "losses", "SOC"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  }
  EXPECT_TRUE(std::filesystem::exists(csv));
  std::filesystem::remove(csv);
}

// Bad input: a clear error with file and line, and nothing written.
TEST(CliReplay, BadCycleFileFailsWithLineAndWritesNothing) {
  const std::string bad = Temp("bad.csv"), out = Temp("out.csv");
  std::ofstream(bad) << "time_s,speed_kmh\n0,0\n1,5\n2,-3\n";
  const auto r = RunCli("replay --cycle " + bad + " --csv " + out);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(bad + ":4"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove(bad);
}

TEST(CliReplay, UnknownCycleAndVehicleFail) {
  EXPECT_NE(RunCli("replay --cycle no_such_cycle").status, 0);
  EXPECT_NE(RunCli("replay --cycle nedc --vehicle no_such_vehicle").status, 0);
  EXPECT_NE(RunCli("replay --cycle nedc --mode sideways").status, 0);
}

}  // namespace

#include <csignal>
#include <sstream>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

namespace {

// SIGINT mid-run: the CSV is complete (no torn line, committed), a partial summary is printed
// and the exit status says the run was interrupted (130).
TEST(CliReplay, SigintWritesCompleteCsvAndPartialSummary) {
  const std::string csv = Temp("sigint.csv"), log = Temp("sigint.log");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(VELBENCH_CLI, VELBENCH_CLI, "replay", "--cycle", "wltc_class3b", "--step", "1e-5", "--csv", csv.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // At 10 us the whole run takes ~7 s here (180 M steps), so the signal lands mid-run on any
  // machine up to ~20x faster; the run writes its CSV only at the end, so there is no file to
  // wait for instead.
  usleep(400 * 1000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream out(log);
  std::stringstream text;
  text << out.rdbuf();
  EXPECT_NE(text.str().find("INTERRUPTED"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("energy balance"), std::string::npos);
  std::ifstream in(csv, std::ios::binary);
  std::stringstream body;
  body << in.rdbuf();
  const std::string s = body.str();
  ASSERT_GT(s.size(), 100u);
  EXPECT_EQ(s.back(), '\n');
  EXPECT_FALSE(std::filesystem::exists(csv + ".partial"));
  std::filesystem::remove(csv);
  std::filesystem::remove(log);
}

}  // namespace

namespace {

TEST(CliReplay, VelBenchJsonHasMetricKeys) {
  const auto r = velbench::testing::RunCli("replay --bench vel --level 2 --cycle wltc_class1 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* m : {"wheel_speed_fl", "wheel_speed_fr", "drive_moment", "mech_power"}) {
    EXPECT_TRUE(j["metrics"][m].contains("pearson")) << m;
    EXPECT_TRUE(j["metrics"][m].contains("rmse")) << m;
  }
  for (const char* k : {"street_j", "bench_j", "diff_pct"}) EXPECT_TRUE(j["energy"].contains(k)) << k;
  EXPECT_GT(j["steps"].get<long long>(), 10000000);
  EXPECT_NE(velbench::testing::RunCli("replay --bench vel --level 3 --cycle nedc").status, 0);
}

}  // namespace

namespace {

// `velbench replay --bench roller` (ch. 3, docs/roller.md): the documented keys, both frictions.
TEST(CliReplay, RollerJsonHasDocumentedKeys) {
  for (const char* friction : {"lugre", "none"}) {
    const auto r =
        velbench::testing::RunCli(std::string("replay --bench roller --cycle nedc --json --friction ") + friction);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["friction"], friction);
    for (const char* k : {"battery_energy_j", "mean_battery_power_w", "roller", "road_load", "slip", "street"}) {
      EXPECT_TRUE(j.contains(k)) << k;
    }
    EXPECT_NEAR(j["roller"]["rr_factor"].get<double>(), 1.15, 0.01);  // ch. 3 §3.1: ~15 % on a 0.5 m roller
    EXPECT_TRUE(j["street"]["compared"].get<bool>());
    // The library defaults (docs/roller.md, CLI section).
    EXPECT_EQ(j["roller"]["radius_m"].get<double>(), 0.5);
    EXPECT_EQ(j["roller"]["restraint_height_m"].get<double>(), 0.3);
    EXPECT_EQ(j["road_load"]["source"], "street-fit");
  }
  EXPECT_NE(velbench::testing::RunCli("replay --bench roller --cycle nedc --friction coulomb").status, 0);
}

}  // namespace

#include <cmath>

namespace {

// The roller flags (docs/roller.md, CLI section) reach RollerOptions and the summary. --no-street
// keeps these runs at ~0.1 s each.
TEST(CliReplay, RollerFlagsReachTheRunAndTheSummary) {
  const auto r = velbench::testing::RunCli(
      "replay --bench roller --cycle nedc --json --no-street --roller-radius 0.25 --restraint-height 0.2 --road-load "
      "100,2,0.4");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["roller"]["radius_m"].get<double>(), 0.25);
  EXPECT_EQ(j["roller"]["restraint_height_m"].get<double>(), 0.2);
  // Spec ch3 §3.1, eq. 3.2: F_RR/F_R = sqrt(1 + e_FR r / R_r), e_FR = 0.52, r = 0.3114 m.
  const auto eq_3_2 = [](double roller_radius_m) { return std::sqrt(1.0 + 0.52 * 0.3114 / roller_radius_m); };
  EXPECT_NEAR(j["roller"]["rr_factor"].get<double>(), eq_3_2(0.25), 1e-9);  // 1.2836
  EXPECT_GT(j["roller"]["rr_factor"].get<double>(), eq_3_2(0.5) + 0.1);     // 1.1506 on the default roller
  EXPECT_EQ(j["road_load"]["source"], "given");
  EXPECT_EQ(j["road_load"]["f0_n"].get<double>(), 100.0);
  EXPECT_EQ(j["road_load"]["f1_n_per_m_s"].get<double>(), 2.0);
  EXPECT_EQ(j["road_load"]["f2_n_per_m2_s2"].get<double>(), 0.4);
  EXPECT_FALSE(j["street"]["compared"].get<bool>());

  const auto dyno =
      velbench::testing::RunCli("replay --bench roller --cycle nedc --json --no-street --road-load dyno-set");
  ASSERT_EQ(dyno.status, 0) << dyno.out;
  const auto d = nlohmann::json::parse(dyno.out);
  EXPECT_EQ(d["road_load"]["source"], "dyno-set");
  EXPECT_NEAR(d["road_load"]["f0_n"].get<double>(), 127.6, 0.05);  // f_RR m g S_f / l_w (docs/roller.md)

  const auto text = velbench::testing::RunCli(
      "replay --bench roller --cycle nedc --no-street --road-load dyno-set --restraint-height 0.2");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("road-load simulation    dyno-set"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("restraint               height 0.2 m"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("vs street model"), std::string::npos) << text.out;
}

// Bad roller values are usage errors from CLI11's validators: bad input, exit 2
// (core/exit_codes.hpp), as for `--maneuver` with a missing file; the message names the flag.
// Roller flags on another bench fail like `--narx` without level 3 (exit 2 too).
TEST(CliReplay, RollerFlagsRejectBadValuesAndOtherBenches) {
  constexpr int kCliValidationError = 2;
  struct Case {
    const char* args;
    const char* flag;
  };
  for (const Case c :
       {Case{"--roller-radius -1", "--roller-radius"}, Case{"--roller-radius 0", "--roller-radius"},
        Case{"--roller-radius inf", "--roller-radius"}, Case{"--restraint-height -0.1", "--restraint-height"},
        Case{"--road-load 1,2", "--road-load"}, Case{"--road-load foo", "--road-load"},
        Case{"--road-load 1,2,nan", "--road-load"}, Case{"--friction coulomb", "--friction"}}) {
    const auto r = velbench::testing::RunCli(std::string("replay --bench roller --cycle nedc ") + c.args);
    EXPECT_EQ(r.status, kCliValidationError) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.flag), std::string::npos) << c.args << ": " << r.out;
  }
  for (const char* bench : {"--bench vel", "--model street"}) {
    for (const char* flag :
         {"--roller-radius 0.25", "--restraint-height 0.2", "--road-load dyno-set", "--no-street", "--friction none"}) {
      const auto r = velbench::testing::RunCli(std::string("replay --cycle nedc --quiet ") + bench + " " + flag);
      EXPECT_EQ(r.status, 2) << bench << " " << flag << ": " << r.out;
      const std::string name = std::string(flag).substr(0, std::string(flag).find(' '));
      EXPECT_NE(r.out.find(name + " is for --bench roller"), std::string::npos) << r.out;
    }
  }
}

}  // namespace
