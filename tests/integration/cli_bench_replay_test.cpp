// SPDX-License-Identifier: Apache-2.0
// `velbench replay --bench vel` as a separate process: interrupted runs, bit-identical reruns,
// level 1 with a maneuver file and a candump pedal log, bad maneuver files, the report.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/energy_state_t.hpp"

namespace {

using velbench::testing::RunCli;

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}
std::string Source(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }
std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct LogContents {
  long long states = 0, energies = 0, statuses = 0;
  std::string last_channel;
  velbench::bench_status_t last_status{};
  double last_state_t_s = -1.0;
};

// Reads every event of an LCM log and decodes it by channel (a decode failure fails the test).
LogContents ReadLog(const std::string& path) {
  LogContents c;
  lcm::LogFile log(path, "r");
  EXPECT_TRUE(log.good()) << path;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    c.last_channel = ev->channel;
    if (ev->channel == "VELBENCH_STATE") {
      velbench::bench_state_t s;
      EXPECT_GE(s.decode(ev->data, 0, ev->datalen), 0);
      c.last_state_t_s = static_cast<double>(s.utime) * 1e-6;
      ++c.states;
    } else if (ev->channel == "VELBENCH_ENERGY") {
      velbench::energy_state_t e;
      EXPECT_GE(e.decode(ev->data, 0, ev->datalen), 0);
      ++c.energies;
    } else if (ev->channel == "VELBENCH_STATUS") {
      EXPECT_GE(c.last_status.decode(ev->data, 0, ev->datalen), 0);
      ++c.statuses;
    }
  }
  return c;
}

// SIGINT mid-run: the LCM log decodes to its last record (a STOPPED status), the CSV has no torn
// line, a partial summary is printed and the exit status is 130.
TEST(CliBenchReplay, SigintKeepsLcmLogAndCsvComplete) {
  const std::string csv = Temp("sigint.csv"), lcm_log = Temp("sigint.lcmlog"), out = Temp("sigint.out");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(VELBENCH_CLI, VELBENCH_CLI, "replay", "--bench", "vel", "--cycle", "wltc_class3b", "--csv", csv.c_str(),
          "--lcm-log", lcm_log.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once the bench is running: the LCM log grows from the first bench step on (a whole
  // run writes ~60 MB in 1.5 s), so 1 MB is a few per cent in, whatever this machine's speed.
  for (int waited_ms = 0; waited_ms < 30000; waited_ms += 5) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(lcm_log, ec);
    if (!ec && bytes >= (1u << 20)) break;
    usleep(5 * 1000);
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string text = Slurp(out);
  EXPECT_NE(text.find("INTERRUPTED"), std::string::npos) << text;
  EXPECT_NE(text.find("wheel speed FL"), std::string::npos) << text;

  const std::string body = Slurp(csv);
  ASSERT_GT(body.size(), 1000u);
  EXPECT_EQ(body.back(), '\n');
  EXPECT_FALSE(std::filesystem::exists(csv + ".partial"));
  std::istringstream lines(body);
  std::string line;
  long long rows = 0;
  while (std::getline(lines, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), 16) << "torn line " << rows << ": " << line;
    ++rows;
  }
  const LogContents log = ReadLog(lcm_log);
  EXPECT_EQ(log.last_channel, "VELBENCH_STATUS");
  EXPECT_EQ(log.last_status.state, velbench::bench_status_t::STOPPED);
  EXPECT_EQ(log.states, rows - 1);  // the same samples as the CSV rows
  EXPECT_EQ(log.energies, log.states);
  EXPECT_GT(log.last_state_t_s, 1.0);
  EXPECT_LT(log.last_state_t_s, 1790.0);
  for (const auto& p : {csv, lcm_log, out}) std::filesystem::remove(p);
}

// Reruns are bit-identical: the CSV and the LCM log of two runs compare equal byte for byte.
TEST(CliBenchReplay, RerunsAreBitIdentical) {
  std::string csv[2], lcm_log[2];
  for (int i = 0; i < 2; ++i) {
    csv[i] = Temp("rerun" + std::to_string(i) + ".csv");
    lcm_log[i] = Temp("rerun" + std::to_string(i) + ".lcmlog");
    const auto r =
        RunCli("replay --bench vel --cycle wltc_class1 --quiet --csv " + csv[i] + " --lcm-log " + lcm_log[i]);
    ASSERT_EQ(r.status, 0) << r.out;
  }
  const std::string a = Slurp(csv[0]), b = Slurp(csv[1]);
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "CSV differs between reruns";
  EXPECT_TRUE(Slurp(lcm_log[0]) == Slurp(lcm_log[1])) << "LCM log differs between reruns";
  const LogContents log = ReadLog(lcm_log[0]);
  EXPECT_EQ(log.last_status.state, velbench::bench_status_t::FINISHED);
  for (int i = 0; i < 2; ++i) {
    std::filesystem::remove(csv[i]);
    std::filesystem::remove(lcm_log[i]);
  }
}

// Level 1 from the shipped maneuver, with the pedal from the shipped candump log (decoded with
// the shipped DBC): the summary names the log and its frame count.
TEST(CliBenchReplay, Level1ManeuverWithCandumpPedal) {
  const std::string err = Temp("level1_pedal.err");
  const auto r = velbench::testing::RunCliStdout("replay --bench vel --level 1 --maneuver " +
                                                     Source("config/maneuvers/example_launch.csv") + " --pedal-log " +
                                                     Source("config/maneuvers/example_pedal.log") + " --json --quiet",
                                                 err);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["level"], 1);
  EXPECT_GT(j["pedal_log"]["frames"].get<int>(), 100);
  EXPECT_EQ(j["pedal_log"]["malformed_lines"].get<int>(), 0);
  // The example log covers the first 4.99 s of the 10 s maneuver: said in the JSON and on stderr.
  EXPECT_NEAR(j["pedal_log"]["covered_to_s"].get<double>(), 4.99, 1e-6);  // the log's microsecond time stamps
  EXPECT_NE(j["pedal_log"]["coverage_warning"].get<std::string>().find("covers only"), std::string::npos);
  std::ifstream in(err);
  const std::string warning((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(warning.find("WARNING: pedal log covers only"), std::string::npos) << warning;
  EXPECT_GT(j["metrics"]["wheel_speed_fl"]["pearson"].get<double>(), 0.999);
  const auto text =
      RunCli("replay --bench vel --level 1 --cycle " + Source("config/maneuvers/example_launch.csv") + " --quiet");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("bench vs maneuver"), std::string::npos) << text.out;
}

// A maneuver file with a gap, NaN or unsorted time: exit 2 and file:line in the message.
TEST(CliBenchReplay, BadManeuverFilesNameTheLine) {
  const std::string header = "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm\n";
  const struct {
    const char* name;
    std::string body;
    const char* expect;
  } cases[] = {
      {"gap", header + "0,0,0,0\n0.01,1,1,10\n0.02,,1,10\n", ":4:"},
      {"nan", header + "0,0,0,0\n0.01,1,1,nan\n", ":3:"},
      {"unsorted", header + "0,0,0,0\n0.02,1,1,10\n0.01,1,1,10\n", ":4:"},
  };
  for (const auto& c : cases) {
    const std::string path = Temp(std::string(c.name) + ".csv");
    std::ofstream(path) << c.body;
    const auto r = RunCli("replay --bench vel --level 1 --maneuver " + path + " --quiet");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(path + c.expect), std::string::npos) << c.name << ": " << r.out;
    std::filesystem::remove(path);
  }
  // Level 3 needs its NARX model, and the model only goes with level 3.
  // Wrong flag combinations are bad input (exit 2, docs/exit-codes.md).
  EXPECT_EQ(RunCli("replay --bench vel --level 3 --cycle nedc --quiet").status, 2);
  EXPECT_EQ(RunCli("replay --bench vel --level 4 --cycle nedc --quiet").status, 2);
  EXPECT_EQ(
      RunCli("replay --bench vel --level 2 --narx " + Source("config/narx/virtual_vcu.narx") + " --cycle nedc --quiet")
          .status,
      2);
}

// --report: a self-contained HTML page with the plots (python3 + matplotlib, set up by
// scripts/setup.sh).
TEST(CliBenchReplay, ReportIsWritten) {
  const std::string html = Temp("report.html");
  const auto r = RunCli("replay --bench vel --level 1 --maneuver " + Source("config/maneuvers/example_launch.csv") +
                        " --quiet --report " + html);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string page = Slurp(html);
  std::size_t images = 0;
  for (std::size_t p = page.find("data:image/png;base64,"); p != std::string::npos;
       p = page.find("data:image/png;base64,", p + 1))
    ++images;
  EXPECT_GE(images, 5u);
  EXPECT_FALSE(std::filesystem::exists(html + ".csv"));
  std::filesystem::remove(html);
}

// --report with --json: the report script's messages go to stderr, stdout stays one JSON object.
TEST(CliBenchReplay, ReportWithJsonKeepsStdoutJson) {
  const std::string html = Temp("report_json.html"), err = Temp("report_json.err");
  const auto r = velbench::testing::RunCliStdout("replay --bench vel --level 1 --maneuver " +
                                                     Source("config/maneuvers/example_launch.csv") +
                                                     " --quiet --json --report " + html,
                                                 err);
  ASSERT_EQ(r.status, 0) << r.out << Slurp(err);
  const auto j = nlohmann::json::parse(r.out);  // throws (fails the test) on anything but JSON
  EXPECT_TRUE(j.contains("metrics"));
  EXPECT_NE(Slurp(err).find("replay_report:"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(html));
  for (const auto& p : {html, err}) std::filesystem::remove(p);
}

}  // namespace
