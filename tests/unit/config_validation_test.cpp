// SPDX-License-Identifier: Apache-2.0
// Issue 14, items 9-12 and 16: what every YAML the project reads (bench, vehicle, daemon) must
// reject at load, with file, line and key; and what it must read as written.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"
#include "velbench/daemon/daemon_config.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

using velbench::loop::BenchConfig;
using velbench::loop::LoadBenchConfig;
using velbench::vehicle::LoadVehicle;
using velbench::vehicle::LoadVehicleConfig;

namespace velbench::io {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with the first occurrence of `match` replaced; the test fails if there is none.
std::string Replace(std::string text, const std::string& match, const std::string& replacement) {
  const std::size_t at = text.find(match);
  EXPECT_NE(at, std::string::npos) << match;
  if (at != std::string::npos) text.replace(at, match.size(), replacement);
  return text;
}

// 1-based line of the first line containing `needle`.
int LineOf(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find(needle) != std::string::npos) return n;
  }
  ADD_FAILURE() << "no line with " << needle;
  return 0;
}

class ConfigValidationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("velbench_cfgval_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::string path = (dir_ / name).string();
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  static std::string Bench() { return Slurp(testing::SourcePath("config/bench/default.yaml")); }
  static std::string Vehicle() { return Slurp(testing::SourcePath("config/vehicles/a_class_research_ev.yaml")); }
  fs::path dir_;
};

// Runs `load` and checks the ConfigError: file, line, key and a part of the message.
template <class Load>
void ExpectError(Load load, const std::string& file, int line, const std::string& key, const std::string& text) {
  try {
    load();
    ADD_FAILURE() << "expected a ConfigError at " << file << ":" << line << ": " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    const std::string prefix = file + ":" + std::to_string(line) + ": " + (key.empty() ? "" : key + ": ");
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

// --- Item 9: a duplicate key is an error naming both lines, in every YAML.

TEST_F(ConfigValidationTest, DuplicateVehicleKeyNamesBothLines) {
  const std::string text = Replace(Vehicle(), "  mass_kg: 1528\n", "  mass_kg: 3000\n  mass_kg: 1528\n");
  const std::string path = Write("dup.yaml", text);
  const int first = LineOf(text, "mass_kg: 3000");
  ExpectError([&] { LoadVehicleConfig(path); }, path, first + 1, "body.mass_kg",
              "duplicate key (first given on line " + std::to_string(first) + ")");
}

TEST_F(ConfigValidationTest, DuplicateBenchKeyNamesBothLines) {
  const std::string text = Replace(Bench(), "  J_W_kgm2: 0.1243", "  J_W_kgm2: 0.464\n  J_W_kgm2: 0.1243");
  const std::string path = Write("dup.yaml", text);
  const int first = LineOf(text, "J_W_kgm2: 0.464");
  ExpectError([&] { LoadBenchConfig(path); }, path, first + 1, "plant.J_W_kgm2",
              "first given on line " + std::to_string(first));
}

TEST_F(ConfigValidationTest, DuplicateDaemonKeyNamesBothLines) {
  const std::string path = Write("d.yaml", "controller: LQ\nvehicle_step_s: 1.0e-3\ncontroller: PI\n");
  ExpectError([&] { daemon::LoadDaemonConfig(path); }, path, 3, "controller", "first given on line 1");
}

TEST_F(ConfigValidationTest, DuplicateKeyInANestedFlowMapping) {
  const std::string text = Replace(Bench(), "pi:  {kp: 260, ki: 2050}", "pi:  {kp: 260, ki: 2050, kp: 1}");
  const std::string path = Write("dup.yaml", text);
  ExpectError([&] { LoadBenchConfig(path); }, path, LineOf(text, "kp: 1}"), "control.pi.kp", "duplicate key");
}

// Like a duplicate key, a second document would be ignored silently; an alias inside itself
// would never end, nested aliases would take exponential time.
TEST_F(ConfigValidationTest, SecondDocumentAndSelfAliasAreErrors) {
  const std::string two = Write("two.yaml", "controller: LQ\n---\ncontroller: PI\n");
  ExpectError([&] { daemon::LoadDaemonConfig(two); }, two, 3, "", "a second YAML document");
  const std::string self = Write("self.yaml", "lcm: &x [1, *x]\n");
  ExpectError([&] { daemon::LoadDaemonConfig(self); }, self, 1, "lcm", "an alias inside itself");
  std::ostringstream laughs;  // 10^9 values through aliases
  laughs << "l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 9; ++i) {
    laughs << "l" << i << ": &l" << i << " [*l" << i - 1;
    for (int j = 1; j < 10; ++j) laughs << ", *l" << i - 1;
    laughs << "]\n";
  }
  const std::string bomb = Write("laughs.yaml", laughs.str());
  EXPECT_THROW(daemon::LoadDaemonConfig(bomb), ConfigError);
}

// --- Item 10: integers are range-checked at parse time, never wrapped by a cast.

TEST_F(ConfigValidationTest, CellsSeriesBeyondIntIsRejectedNotWrapped) {
  const std::string text = Replace(Vehicle(), "cells_series: 114 ", "cells_series: 4294967410 ");
  const std::string path = Write("cells.yaml", text);
  ExpectError([&] { LoadVehicleConfig(path); }, path, LineOf(text, "cells_series"), "battery.cells_series",
              "must be in [1, 10000] (got 4294967410)");
}

TEST_F(ConfigValidationTest, DaemonPriorityAndCatchUpBeyondTheirRanges) {
  const std::string prio = Write("prio.yaml", "realtime:\n  priority: 4294967295\n");
  ExpectError([&] { daemon::LoadDaemonConfig(prio); }, prio, 2, "realtime.priority",
              "must be in [0, 99] (got 4294967295)");
  const std::string catch_up = Write("catch.yaml", "realtime:\n  overrun: catch_up\n  max_catch_up: 2147483648\n");
  ExpectError([&] { daemon::LoadDaemonConfig(catch_up); }, catch_up, 3, "realtime.max_catch_up", "(got 2147483648)");
}

TEST_F(ConfigValidationTest, IntegerTooLargeForSixtyFourBitsIsAnError) {
  const std::string text =
      Replace(Bench(), "encoder_counts_per_rev: 2097152", "encoder_counts_per_rev: 99999999999999999999");
  const std::string path = Write("enc.yaml", text);
  ExpectError([&] { LoadBenchConfig(path); }, path, LineOf(text, "encoder_counts_per_rev"),
              "sensor.encoder_counts_per_rev", "expected an integer");
}

// --- Item 11: relative paths resolve against the folder of the file that names them.

TEST_F(ConfigValidationTest, DaemonPathsResolveAgainstTheDaemonFilesFolder) {
  const std::string bench = Write("site/bench/mine.yaml", Bench());
  Write("site/can/mine.dbc", Slurp(testing::SourcePath("config/can/vehicle.dbc")));
  const std::string vehicle = Write("site/car.yaml", Vehicle());
  const std::string path =
      Write("site/daemon.yaml", "bench: bench/mine.yaml\nvehicle: car.yaml\ncan: {dbc: can/mine.dbc}\n");
  const daemon::DaemonConfig c = daemon::LoadDaemonConfig(path);
  EXPECT_TRUE(fs::equivalent(c.bench_config, bench)) << c.bench_config;
  EXPECT_TRUE(fs::equivalent(c.vehicle, vehicle)) << c.vehicle;
  EXPECT_TRUE(fs::equivalent(c.dbc, dir_ / "site/can/mine.dbc")) << c.dbc;
  EXPECT_DOUBLE_EQ(LoadBenchConfig(c.bench_config).loop.plant.J_W_kgm2, 0.1243);
  EXPECT_DOUBLE_EQ(LoadVehicle(c.vehicle).body.mass_kg, 1528.0);
}

TEST_F(ConfigValidationTest, MissingBenchFileNamesTheDaemonFileLineAndKey) {
  const std::string path = Write("daemon.yaml", "controller: LQI*\nbench: bench/does_not_exist.yaml\n");
  ExpectError([&] { daemon::LoadDaemonConfig(path); }, path, 2, "bench",
              "no such file '" + (dir_ / "bench/does_not_exist.yaml").string() + "'");
}

TEST_F(ConfigValidationTest, MissingDbcAndVehicleNameTheirKeys) {
  const std::string dbc = Write("dbc.yaml", "can:\n  dbc: nowhere.dbc\n");
  ExpectError([&] { daemon::LoadDaemonConfig(dbc); }, dbc, 2, "can.dbc", "nowhere.dbc");
  const std::string vehicle = Write("vehicle.yaml", "vehicle: no_such_car\n");
  ExpectError([&] { daemon::LoadDaemonConfig(vehicle); }, vehicle, 1, "vehicle", "no_such_car");
}

// Fuzzing (issue 17): a name longer than a file name may be (ENAMETOOLONG) escaped as an
// unlocated std::filesystem::filesystem_error; it is a ConfigError at its key.
TEST_F(ConfigValidationTest, FileNameTooLongIsAConfigErrorAtItsKey) {
  const std::string name(300, 'a');
  const std::string bench = Write("bench.yaml", "controller: PI\nbench: " + name + "\n");
  ExpectError([&] { daemon::LoadDaemonConfig(bench); }, bench, 2, "bench", "(File name too long)");
  const std::string vehicle = Write("vehicle.yaml", "vehicle: " + name + "\n");
  ExpectError([&] { daemon::LoadDaemonConfig(vehicle); }, vehicle, 1, "vehicle", "(File name too long)");
  ExpectError([&] { LoadVehicle(name); }, name, 0, "", "cannot open file");
}

// Fuzzing (issue 17): a lone ',' outside any mapping made yaml-cpp 0.7's LoadAll loop forever,
// allocating (yaml-cpp #1040); it is a syntax error at its line, in any document.
TEST_F(ConfigValidationTest, LoneCommaIsASyntaxErrorNotAHang) {
  const std::string comma = Write("comma.yaml", ",");
  ExpectError([&] { LoadVehicleConfig(comma); }, comma, 1, "", "YAML syntax error: unexpected ','");
  const std::string second = Write("second.yaml", "name: x\n---\n,\n");
  ExpectError([&] { LoadBenchConfig(second); }, second, 3, "", "YAML syntax error: unexpected ','");
  const std::string empty_second = Write("empty_second.yaml", "controller: PI\n---\n");
  EXPECT_NO_THROW(daemon::LoadDaemonConfig(empty_second));
}

TEST_F(ConfigValidationTest, ShippedDaemonConfigNamesTheShippedFiles) {
  const daemon::DaemonConfig c = daemon::LoadDaemonConfig(testing::SourcePath("config/daemon/default.yaml"));
  EXPECT_TRUE(fs::equivalent(c.bench_config, testing::SourcePath("config/bench/default.yaml"))) << c.bench_config;
  EXPECT_TRUE(fs::equivalent(c.dbc, testing::SourcePath("config/can/vehicle.dbc"))) << c.dbc;
  EXPECT_EQ(c.vehicle, "a_class_research_ev");
}

// --- Item 12: every number has a physical range; a value outside it names file, line and key.

struct OutOfRange {
  const char* file;  // "bench" or "vehicle"
  const char* match;
  const char* replacement;
  const char* key;
  const char* message;
};

void PrintTo(const OutOfRange& c, std::ostream* os) { *os << c.file << ": " << c.replacement; }

class ConfigRangeTest : public ConfigValidationTest, public ::testing::WithParamInterface<OutOfRange> {};

TEST_P(ConfigRangeTest, AbsurdValueNamesFileLineKeyAndRange) {
  const OutOfRange& c = GetParam();
  const bool bench = std::string(c.file) == "bench";
  const std::string text = Replace(bench ? Bench() : Vehicle(), c.match, c.replacement);
  const std::string path = Write("range.yaml", text);
  const int line = LineOf(text, c.replacement);
  if (bench) {
    ExpectError([&] { LoadBenchConfig(path); }, path, line, c.key, c.message);
  } else {
    ExpectError([&] { LoadVehicleConfig(path); }, path, line, c.key, c.message);
  }
}

INSTANTIATE_TEST_SUITE_P(Issue14, ConfigRangeTest,
                         ::testing::Values(OutOfRange{"bench", "J_W_kgm2: 0.1243 ", "J_W_kgm2: 1e308 ",
                                                      "plant.J_W_kgm2", "must be in [0.001, 100] (got 1e+308)"},
                                           OutOfRange{"bench", "J_W_kgm2: 0.1243 ", "J_W_kgm2: 1e-300 ",
                                                      "plant.J_W_kgm2", "must be in [0.001, 100] (got 1e-300)"},
                                           OutOfRange{"bench", "T_m_s: 7.0e-4 ", "T_m_s: 1e6 ", "sensor.T_m_s",
                                                      "must be in [0, 0.1] (got 1e+06)"},
                                           OutOfRange{"bench", "T_d_s: 2.0e-4 ", "T_d_s: -1e-3 ", "drive.T_d_s",
                                                      "must be >= 0, in [0, 0.1] (got -0.001)"},
                                           OutOfRange{"bench", "step_s: 1.0e-4 ", "step_s: 1e-300 ", "step_s",
                                                      "must be in [1e-06, 0.01]"},
                                           OutOfRange{"bench", "ramp_nm_per_s: 25000", "ramp_nm_per_s: 1e308",
                                                      "safety.ramp_nm_per_s", "must be in [1, 1e+08]"},
                                           OutOfRange{"bench", "R: 1500}             # eq. 4.18", "R: 1e300}",
                                                      "control.lq.R", "must be in [1e-09, 1e+15]"},
                                           OutOfRange{"bench", "K_LQ: [250.75,", "K_LQ: [1e300,", "control.fixed.K_LQ",
                                                      "list entry 1 must be in [-1e+09, 1e+09]"},
                                           OutOfRange{"vehicle", "mass_kg: 1528", "mass_kg: 1e308", "body.mass_kg",
                                                      "must be in [100, 100000] (got 1e+308)"},
                                           OutOfRange{"vehicle", "wheel_radius_m: 0.31", "wheel_radius_m: 1e-300",
                                                      "driveline.wheel_radius_m", "must be in [0.05, 2] (got 1e-300)"},
                                           OutOfRange{"vehicle", "cg_to_front_m: 1.47", "cg_to_front_m: 1e6",
                                                      "body.cg_to_front_m", "must be in [0.01, 2.59] (got 1e+06)"},
                                           OutOfRange{"vehicle", "initial_soc: 0.9", "initial_soc: 1e-300",
                                                      "battery.initial_soc", "must be in [0.001, 1]"},
                                           OutOfRange{"vehicle", "gear_efficiency: 0.97", "gear_efficiency: 1.5",
                                                      "powertrain.gear_efficiency", "must be in [0.1, 1] (got 1.5)"}),
                         [](const ::testing::TestParamInfo<OutOfRange>& param) {
                           std::string name = std::to_string(param.index) + "_" + param.param.key;
                           for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return name;
                         });

TEST_F(ConfigValidationTest, DaemonNumbersHaveRanges) {
  const std::string period = Write("period.yaml", "realtime:\n  period_s: 1e6\n");
  ExpectError([&] { daemon::LoadDaemonConfig(period); }, period, 2, "realtime.period_s", "must be in [1e-06, 0.01]");
  const std::string timeout = Write("timeout.yaml", "can:\n  input_timeout_s: 1e-300\n");
  ExpectError([&] { daemon::LoadDaemonConfig(timeout); }, timeout, 2, "can.input_timeout_s", "must be in [0.0001, 10]");
}

// Fuzz finding (daemon_config): a slow loop with the lcm and can sections left out kept their
// default rates (state 1 kHz) faster than the loop; the period's line names the rate to set.
TEST_F(ConfigValidationTest, DefaultRatesMustFitASlowerLoop) {
  const std::string slow = Write("slow.yaml", "realtime: {period_s: 2.1e-3}\n");
  ExpectError([&] { daemon::LoadDaemonConfig(slow); }, slow, 1, "realtime.period_s",
              "slower than the default lcm.state_rate_hz");
  const std::string set =
      Write("set.yaml", "realtime: {period_s: 2.1e-3}\nlcm: {state_rate_hz: 100, stats_rate_hz: 10}\n");
  EXPECT_NO_THROW(daemon::LoadDaemonConfig(set));
}

// The ranges hold every value shipped: each shipped file loads.
TEST_F(ConfigValidationTest, EveryShippedConfigurationLoads) {
  for (const char* bench : {"config/bench/default.yaml", "config/bench/table_jw0464.yaml"}) {
    EXPECT_NO_THROW(LoadBenchConfig(testing::SourcePath(bench)).Controllers()) << bench;
  }
  for (const char* vehicle : {"config/vehicles/a_class_research_ev.yaml", "config/vehicles/nissan_leaf_40kwh.yaml"}) {
    EXPECT_NO_THROW(LoadVehicleConfig(testing::SourcePath(vehicle))) << vehicle;
  }
  EXPECT_NO_THROW(daemon::LoadDaemonConfig(testing::SourcePath("config/daemon/default.yaml")));
}

// A design step that fails names the step, the solver's reason, the design plant and the weights.
TEST_F(ConfigValidationTest, FailedDesignNamesStepAndParameters) {
  const std::string text = Replace(Bench(), "lq:  {Q_diag: [1.0e8, 1, 5.0e6, 1, 1.0e7], R: 1500}",
                                   "lq:  {Q_diag: [1.0e15, 1.0e15, 1.0e15, 1.0e15, 1.0e15], R: 1.0e-9}");
  const std::string path = Write("design.yaml", text);
  const BenchConfig cfg = LoadBenchConfig(path);
  ExpectError([&] { (void)cfg.Controllers(); }, path, LineOf(text, "gains: design"), "control.gains",
              "LQ design: SolveCare: Hamiltonian");
  try {
    (void)cfg.Controllers();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("J_W_kgm2 0.1243"), std::string::npos) << what;
    EXPECT_NE(what.find("control.lq: Q_diag [1e+15, 1e+15, 1e+15, 1e+15, 1e+15], R 1e-09"), std::string::npos) << what;
  }
}

// --- Item 16: a complex key is a ConfigError with its line; CR-only line endings are lines.

TEST_F(ConfigValidationTest, ComplexKeyIsAConfigErrorWithItsLine) {
  const std::string text = Bench() + "? [a, b]\n: 1\n";
  const std::string path = Write("complex.yaml", text);
  ExpectError([&] { LoadBenchConfig(path); }, path, LineOf(text, "? [a, b]"), "(top level)",
              "a key must be a plain name");
  const std::string nested = Write("nested.yaml", "realtime:\n  ? {a: 1}\n  : 2\n");
  ExpectError([&] { daemon::LoadDaemonConfig(nested); }, nested, 2, "realtime", "a key must be a plain name");
}

TEST_F(ConfigValidationTest, CrOnlyAndCrLfLineEndingsReadAsLines) {
  std::string cr = Vehicle(), crlf;
  for (char& ch : cr) ch = ch == '\n' ? '\r' : ch;
  for (const char ch : Vehicle()) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  const vehicle::VehicleParams lf = LoadVehicleConfig(testing::SourcePath("config/vehicles/a_class_research_ev.yaml"));
  for (const std::string& text : {cr, crlf}) {
    const vehicle::VehicleParams v = LoadVehicleConfig(Write("endings.yaml", text));
    EXPECT_EQ(v.name, lf.name);
    EXPECT_EQ(v.body.mass_kg, lf.body.mass_kg);
    EXPECT_EQ(v.battery.cells_series, lf.battery.cells_series);
    EXPECT_EQ(v.initial_soc, lf.initial_soc);
  }
  // Lines count as lines for errors too: a bad value on line 3 of a CR-only file is line 3.
  const std::string bad = Write("bad_cr.yaml", "controller: LQ\rvehicle_step_s: 1.0e-3\rrealtime: {priority: 100}\r");
  ExpectError([&] { daemon::LoadDaemonConfig(bad); }, bad, 3, "realtime.priority", "must be in [0, 99] (got 100)");
}

}  // namespace
}  // namespace velbench::io
