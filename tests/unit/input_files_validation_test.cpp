// SPDX-License-Identifier: Apache-2.0
// Issue 14: inputs that ran to wrong results with exit 0, or gave errors that said too little.
// Each test feeds the issue's input (or its minimal form) to the reader that must catch it:
//   item 6   a maneuver value x 1e100 (wheel speed, moment, slope, speed, time) names its line
//   item 7   NARX models with a valid checksum but degenerate numbers name their line; a model
//            that diverges in the closed loop stops the level-3 references, naming the file
//   item 8   a pedal log outside the maneuver's time range fails, a partial one warns; the log:
//            CAN bus refuses empty, garbage-only and time-reversed logs
//   item 13  a DBC with a flipped byte order is named with the signal's line
//   item 14  a NARX period mismatch names the model file, in shortest round-trip numbers
//   item 15  a 1 MB cell is echoed shortened by every line reader
//   item 16  CR-only line endings split into lines in every line reader
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "velbench/core/fnv1a.hpp"
#include "velbench/can/can_bus.hpp"
#include "velbench/fit/fit_log.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/io/maneuver_file.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/replay/bench_references.hpp"
#include "velbench/replay/narx_motor_model.hpp"

namespace velbench {
namespace {

std::string SourcePath(const std::string& rel) { return std::string(VELBENCH_SOURCE_DIR) + "/" + rel; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every line ending of `text` ("\n") replaced by `ending`.
std::string WithEndings(const std::string& text, const std::string& ending) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') {
      out += ending;
    } else {
      out += c;
    }
  }
  return out;
}

const std::string kMegabyteCell(1 << 20, '7');
const std::string kMegabyteWord = "1x" + std::string(1 << 20, 'x');

class InputFilesTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& f : files_) std::filesystem::remove(f);
  }

  // A temp file with the pid and the test name in its name (ctest runs tests in parallel).
  std::string Write(const std::string& text, const std::string& suffix) {
    std::string path =
        (std::filesystem::temp_directory_path() /
         ("velbench_input_" + std::to_string(::getpid()) + "_" +
          ::testing::UnitTest::GetInstance()->current_test_info()->name() + std::to_string(files_.size()) + suffix))
            .string();
    std::ofstream(path, std::ios::binary) << text;
    files_.push_back(path);
    return path;
  }

  std::vector<std::string> files_;
};

// --- item 7: NARX model numbers ------------------------------------------------------------------

// The shipped model's lines without the checksum line; `Sign` appends a valid checksum, as an
// edited file whose author recomputed it would have.
std::vector<std::string> ShippedNarxLines() {
  std::vector<std::string> lines;
  std::istringstream in(Slurp(SourcePath("config/narx/virtual_vcu.narx")));
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("checksum ", 0) != 0) lines.push_back(l);
  }
  return lines;
}

std::string Sign(const std::vector<std::string>& lines, const std::string& ending = "\n") {
  std::string body;
  for (const auto& l : lines) body += l + ending;
  return body + "checksum fnv1a64 " + core::Fnv1a64Hex(body) + ending;
}

// Replaces word `index` (0 = the key) of the line starting with `key`; returns its 1-based line.
int SetWord(std::vector<std::string>& lines, const std::string& key, std::size_t index, const std::string& value) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind(key + " ", 0) != 0) continue;
    std::vector<std::string> words;
    std::istringstream in(lines[i]);
    for (std::string w; in >> w;) words.push_back(w);
    words.at(index) = value;
    std::string joined;
    for (const auto& w : words) joined += (joined.empty() ? "" : " ") + w;
    lines[i] = joined;
    return static_cast<int>(i) + 1;
  }
  ADD_FAILURE() << "no line '" << key << "'";
  return 0;
}

TEST(NarxModelNumbers, ShippedModelLoadsAndRoundTripsUnchanged) {
  const std::string text = Slurp(SourcePath("config/narx/virtual_vcu.narx"));
  EXPECT_EQ(Sign(ShippedNarxLines()), text);  // the helper writes what the writer wrote
  const narx::NarxModel m = narx::ParseNarxModel(text, "virtual_vcu.narx");
  EXPECT_EQ(narx::FormatNarxModel(m), text);
}

TEST(NarxModelNumbers, DegenerateNumbersWithAValidChecksumNameTheirLine) {
  const struct {
    std::string key;
    std::size_t word;
    std::string value;
    std::string expect;
  } cases[] = {
      {"scale", 1, "4.9e-324", "scale of vx_m_s[t-0] = 5e-324 m/s is outside 1e-09..150 m/s"},
      {"scale", 16, "1e300", "scale of me_nm[t-1] = 1e+300 N*m is outside 1e-09..10000 N*m"},
      {"mean", 1, "1e308", "mean of vx_m_s[t-0] = 1e+308 m/s is outside -150..150 m/s"},
      {"mean", 6, "-1e308", "mean of pedal_pct[t-0] = -1e+308 % is outside -100..100 %"},
      {"y0", 1, "1e308", "y0 = 1e+308 N*m is outside -10000..10000 N*m"},
      {"y0", 1, "-1e308", "y0 = -1e+308 N*m is outside"},
      {"linear", 3, "3e8", "linear weight of vx_m_s[t-2] = 3e+08 N*m is outside -10000..10000 N*m"},
      {"unit", 2, "1e300", "unit 0 translation = 1e+300 is outside -1e+06..1e+06"},
      {"unit", 3, "-3e8", "unit 0 output weight = -3e+08 N*m is outside"},
      {"unit", 4, "-1e200", "unit 0 dilation of vx_m_s[t-0] = -1e+200 is outside -1e+06..1e+06"},
      {"units", 1, "10000", "units must be a whole number 0..1000"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> lines = ShippedNarxLines();
    const int line = SetWord(lines, c.key, c.word, c.value);
    try {
      (void)narx::ParseNarxModel(Sign(lines), "degenerate.narx");
      ADD_FAILURE() << c.key << " " << c.value << " loaded";
    } catch (const narx::NarxFileError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.file(), "degenerate.narx");
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

TEST(NarxModelNumbers, SigmoidUnitsThatOutreachTheMomentRangeAreRejected) {
  // Ten units of 2001 N*m each: every one within its limit, together 20010 N*m > 2 x 10000.
  std::vector<std::string> lines = ShippedNarxLines();
  int units_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("units ", 0) == 0) units_line = static_cast<int>(i) + 1;
  }
  for (int u = 0; u < 10; ++u) {
    for (auto& l : lines) {
      if (l.rfind("unit " + std::to_string(u) + " ", 0) != 0) continue;
      std::vector<std::string> w;
      std::istringstream in(l);
      for (std::string x; in >> x;) w.push_back(x);
      w[3] = "2001";
      l.clear();
      for (const auto& x : w) l += (l.empty() ? "" : " ") + x;
    }
  }
  try {
    (void)narx::ParseNarxModel(Sign(lines), "reach.narx");
    FAIL() << "loaded";
  } catch (const narx::NarxFileError& e) {
    EXPECT_EQ(e.line(), units_line) << e.what();
    EXPECT_NE(std::string(e.what()).find("add up to 20010 N*m"), std::string::npos) << e.what();
  }
}

TEST(NarxModelNumbers, UnstableOutputFeedbackIsRejectedAtTheLinearLine) {
  // me_nm[t-1] weight = 1.5 x its scale, the other moment lags 0: M_e(t) = 1.5 M_e(t-1) + ...
  std::vector<std::string> lines = ShippedNarxLines();
  const narx::NarxModel shipped = narx::LoadNarxModel(SourcePath("config/narx/virtual_vcu.narx"));
  const int line = SetWord(lines, "linear", 16, io::FormatShortest(1.5 * shipped.scale[narx::MomentIndex(1)]));
  for (std::size_t w = 17; w <= 19; ++w) SetWord(lines, "linear", w, "0");
  try {
    (void)narx::ParseNarxModel(Sign(lines), "unstable.narx");
    FAIL() << "loaded";
  } catch (const narx::NarxFileError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find("pole of magnitude 1.5"), std::string::npos) << e.what();
  }
}

TEST_F(InputFilesTest, ModelWithoutItsUnitsStopsTheLevel3ReferencesNamingTheFile) {
  // units 0 and no unit lines: a valid linear ARX file, but the shipped NARX's linear part alone
  // diverges in the closed loop with the street vehicle (it gave 1e76 N*m references and a trip).
  std::vector<std::string> lines;
  for (const auto& l : ShippedNarxLines()) {
    if (l.rfind("unit ", 0) != 0) lines.push_back(l.rfind("units ", 0) == 0 ? "units 0" : l);
  }
  const std::string path = Write(Sign(lines), ".narx");
  replay::NarxMotorModel model = replay::LoadNarxMotorModel(path, vehicle::StreetOptions{}.load_step_s);
  const io::DriveCycle cycle = io::LoadDriveCycle("nedc").Truncated(200.0, "nedc_200s");
  try {
    (void)replay::StreetReferences(vehicle::LoadVehicle(vehicle::DefaultVehiclePath()), cycle, 1e-3, nullptr, nullptr,
                                   nullptr, &model);
    FAIL() << "the references were made";
  } catch (const narx::NarxFileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("diverges in the closed loop"), std::string::npos) << e.what();
  }
}

// --- item 14: NARX period mismatch ---------------------------------------------------------------

TEST_F(InputFilesTest, NarxPeriodMismatchNamesTheFileInShortestNumbers) {
  std::vector<std::string> lines = ShippedNarxLines();
  SetWord(lines, "sample_period_s", 1, "1e-9");
  const std::string path = Write(Sign(lines), ".narx");
  try {
    (void)replay::LoadNarxMotorModel(path, vehicle::StreetOptions{}.load_step_s);
    FAIL() << "loaded";
  } catch (const narx::NarxFileError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("sample_period_s 1e-09 s differs from the street model's load step 0.01 s"), std::string::npos)
        << what;
    EXPECT_EQ(what.find("0.000000"), std::string::npos) << what;
  }
  // The shipped model runs at the load step.
  EXPECT_NO_THROW((void)replay::LoadNarxMotorModel(SourcePath("config/narx/virtual_vcu.narx"), 0.01));
}

// --- item 6: maneuver values beyond any car ------------------------------------------------------

TEST_F(InputFilesTest, ManeuverValuesBeyondAnyCarNameTheirLine) {
  const std::string header =
      "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm,brake_moment_nm,slope_pct,speed_m_s\n";
  const std::string first = "0,0,0,0,0,0,0\n";
  const struct {
    std::string row;
    std::string expect;
  } cases[] = {
      {"0.01,3e101,3e101,10,0,0,1\n", "omega_ref_fl_rad_s: 3e101 is outside -1000..1000 rad/s"},
      {"0.01,3,-1001,10,0,0,1\n", "omega_ref_fr_rad_s: -1001 is outside -1000..1000 rad/s"},
      {"0.01,3,3,1e308,0,0,1\n", "drive_moment_ref_nm: 1e308 is outside -50000..50000 N*m"},
      {"0.01,3,3,10,60000,0,1\n", "brake_moment_nm: 60000 is outside 0..50000 N*m"},
      {"0.01,3,3,10,0,850,1\n", "slope_pct: 850 is outside -45..45 %"},
      {"0.01,3,3,10,0,-45.5,1\n", "slope_pct: -45.5 is outside -45..45 %"},
      {"0.01,3,3,10,0,0,1e100\n", "speed_m_s: 1e100 is outside -150..150 m/s"},
  };
  for (const auto& c : cases) {
    const std::string path = Write(header + first + c.row, ".csv");
    try {
      (void)io::LoadManeuverCsv(path);
      ADD_FAILURE() << c.row << " loaded";
    } catch (const io::ManeuverFileError& e) {
      EXPECT_EQ(e.line(), 3) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  // Time far beyond any log: 1e300 s.
  const std::string path = Write(header + "1e300,0,0,0,0,0,0\n1e300,0,0,0,0,0,0\n", ".csv");
  try {
    (void)io::LoadManeuverCsv(path);
    FAIL() << "loaded";
  } catch (const io::ManeuverFileError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("t_s: 1e300 is outside -1e+09..1e+09 s"), std::string::npos) << e.what();
  }
  // The shipped maneuver is within every limit.
  EXPECT_EQ(io::LoadManeuverCsv(SourcePath("config/maneuvers/example_launch.csv")).t_s.size(), 1001u);
}

// --- item 8: pedal-log coverage, log: bus ---------------------------------------------------------

class PedalCoverageTest : public InputFilesTest {
 protected:
  void SetUp() override { dbc_ = io::LoadDbc(SourcePath("config/can/velbench.dbc")); }

  // Pedal frames every 0.1 s from `from_s` to `to_s` (log time), raw 10 = 1 %.
  std::string PedalLog(double from_s, double to_s) {
    std::string text;
    for (double t = from_s; t <= to_s + 1e-9; t += 0.1) {
      char line[64];
      std::snprintf(line, sizeof line, "(%.6f) can0 100#0A00000000000000\n", 1700000000.0 + t);
      text += line;
    }
    return Write(text, ".log");
  }

  // Five samples 0.1 s apart from `t0_s`, without a pedal column.
  io::Maneuver FiveSamples(double t0_s) {
    std::string text = "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm\n";
    for (int i = 0; i < 5; ++i) text += io::FormatShortest(t0_s + 0.1 * i) + ",0,0,0\n";
    return io::LoadManeuverCsv(Write(text, ".csv"));
  }

  io::DbcDatabase dbc_;
};

TEST_F(PedalCoverageTest, ALogEntirelyBeforeOrAfterTheManeuverFails) {
  // Before: pedal frames at 0..0.3 s after the log's first frame, the maneuver at 10..10.4 s.
  // After: a frame of another id first, the pedal frames 10..10.3 s later, the maneuver at 0..0.4 s.
  const struct {
    std::string log;
    double maneuver_t0_s;
  } cases[] = {
      {PedalLog(0.0, 0.3), 10.0},
      {Write("(1700000000.000000) can0 200#0000000000000000\n" + Slurp(PedalLog(10.0, 10.3)), ".log"), 0.0},
  };
  for (const auto& c : cases) {
    io::Maneuver m = FiveSamples(c.maneuver_t0_s);
    const io::CandumpReadResult log = io::ReadCandumpLog(c.log);
    try {
      (void)io::ApplyCandumpPedal(m, log, dbc_, "VCU_Pedal", "AccelPedal");
      ADD_FAILURE() << "applied with the maneuver from " << c.maneuver_t0_s << " s";
    } catch (const io::ManeuverFileError& e) {
      EXPECT_EQ(e.file(), log.source);
      EXPECT_NE(std::string(e.what()).find("the log covers none of the maneuver's"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(m.has_pedal);  // unchanged
  }
}

TEST_F(PedalCoverageTest, ALogCoveringPartOfTheManeuverWarnsWithTheCoveredRange) {
  io::Maneuver m = io::LoadManeuverCsv(SourcePath("config/maneuvers/example_launch.csv"));
  const io::CandumpReadResult log = io::ReadCandumpLog(SourcePath("config/maneuvers/example_pedal.log"));
  const io::CandumpPedalStats s = io::ApplyCandumpPedal(m, log, dbc_, "VCU_Pedal", "AccelPedal");
  EXPECT_EQ(s.covered_from_s, 0.0);
  EXPECT_NEAR(s.covered_to_s, 4.99, 1e-6);
  EXPECT_NE(s.coverage_warning.find("pedal log covers only 0.000..4.990 s of the maneuver's 0.000..10.000 s (49.9 %)"),
            std::string::npos)
      << s.coverage_warning;
  EXPECT_NE(s.coverage_warning.find("501 samples after it hold its last frame's pedal"), std::string::npos)
      << s.coverage_warning;

  // A log covering the whole maneuver gives no warning.
  io::Maneuver whole = FiveSamples(0.0);
  const io::CandumpPedalStats full =
      io::ApplyCandumpPedal(whole, io::ReadCandumpLog(PedalLog(0.0, 0.4)), dbc_, "VCU_Pedal", "AccelPedal");
  EXPECT_EQ(full.coverage_warning, "");
  EXPECT_EQ(full.samples_before_log + full.samples_after_log, 0);
}

class LogBusOpenTest : public InputFilesTest {
 protected:
  // The CanBusError message of opening `log:` on `text`, or "" if it opened.
  std::string OpenError(const std::string& text, const std::string& options = "") {
    path_ = Write(text, ".log");
    try {
      (void)can::OpenCanBus("log:" + path_ + options);
    } catch (const can::CanBusError& e) {
      return e.what();
    }
    return "";
  }
  std::string path_;
};

TEST_F(LogBusOpenTest, EmptyGarbageAndReversedLogsAreErrorsAtOpen) {
  EXPECT_NE(OpenError("").find(path_ + ": empty log: no frame to replay"), std::string::npos) << OpenError("");
  const std::string garbage = OpenError("hello\nworld\n");
  EXPECT_NE(garbage.find("no frame to replay; 2 malformed lines, the first " + path_ + ":1: expected '(<time>)'"),
            std::string::npos)
      << garbage;
  const std::string reversed = OpenError(
      "(1700000000.000000) can0 100#01\n"
      "(1700000000.010000) can0 100#02\n"
      "(1699999999.000000) can0 100#03\n");
  EXPECT_NE(reversed.find(path_ + ":3: time 1699999999.000000 s goes back from 1700000000.010000 s (line 2)"),
            std::string::npos)
      << reversed;
  const std::string other_iface = OpenError("(1.0) can0 100#01\n", "?iface=can1");
  EXPECT_NE(other_iface.find("no frame of interface 'can1' (the log has: can0)"), std::string::npos) << other_iface;
  EXPECT_EQ(OpenError("(1.0) can0 100#01\n(1.0) can0 100#02\n"), "");  // equal times are in order
}

// --- item 13: a flipped byte order is blamed on the DBC too ----------------------------------------

TEST_F(InputFilesTest, FlippedByteOrderNamesTheDbcSignalLine) {
  std::string dbc_text = Slurp(SourcePath("config/can/velbench.dbc"));
  const std::string intel = "SG_ AccelPedal : 0|16@1+";
  ASSERT_NE(dbc_text.find(intel), std::string::npos);
  dbc_text.replace(dbc_text.find(intel), intel.size(), "SG_ AccelPedal : 7|16@0+");
  const std::string dbc_path = Write(dbc_text, ".dbc");
  io::Maneuver m = io::LoadManeuverCsv(SourcePath("config/maneuvers/example_launch.csv"));
  const io::CandumpReadResult log = io::ReadCandumpLog(SourcePath("config/maneuvers/example_pedal.log"));
  try {
    (void)io::ApplyCandumpPedal(m, log, io::LoadDbc(dbc_path), "VCU_Pedal", "AccelPedal");
    FAIL() << "applied";
  } catch (const io::ManeuverFileError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(log.source + ": VCU_Pedal.AccelPedal = ", 0), 0u) << what;
    EXPECT_NE(what.find("outside 0..100 %"), std::string::npos) << what;
    EXPECT_NE(what.find(dbc_path + ":19: SG_ AccelPedal : 7|16@0+ (0.1,0) [0|100] \"%\""), std::string::npos) << what;
    EXPECT_NE(what.find("byte order"), std::string::npos) << what;
  }
}

// --- item 15: a 1 MB cell is echoed shortened ------------------------------------------------------

void ExpectShortEcho(const std::string& what, const std::string& reader) {
  EXPECT_LT(what.size(), 600u) << reader << ": " << what.substr(0, 600);
  EXPECT_NE(what.find("...'"), std::string::npos) << reader << ": " << what.substr(0, 600);
}

TEST_F(InputFilesTest, AMegabyteCellIsEchoedShortenedByEveryReader) {
  try {
    (void)io::LoadDriveCycleCsv(Write("time_s,speed_kmh\n0,0\n1," + kMegabyteWord + "\n", ".csv"));
    ADD_FAILURE() << "drive cycle loaded";
  } catch (const io::DriveCycleError& e) {
    ExpectShortEcho(e.what(), "drive cycle");
  }
  try {
    (void)io::LoadDriveCycleCsv(Write("time_s," + kMegabyteWord + "\n0,0\n", ".csv"));
    ADD_FAILURE() << "drive cycle loaded";
  } catch (const io::DriveCycleError& e) {
    ExpectShortEcho(e.what(), "drive cycle header");
  }
  try {
    (void)io::LoadManeuverCsv(
        Write("t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm\n0,0,0," + kMegabyteWord + "\n", ".csv"));
    ADD_FAILURE() << "maneuver loaded";
  } catch (const io::ManeuverFileError& e) {
    ExpectShortEcho(e.what(), "maneuver");
  }
  try {
    (void)io::LoadManeuverCsv(
        Write("t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm\n0,0,0,-" + kMegabyteCell + "\n", ".csv"));
    ADD_FAILURE() << "maneuver loaded";
  } catch (const io::ManeuverFileError& e) {
    EXPECT_LT(std::string(e.what()).size(), 600u) << "maneuver, a number out of range";
  }
  try {
    (void)fit::ReadCsvLog(Write("time_s,speed_m_s\n0," + kMegabyteWord + "\n", ".csv"), {"speed_m_s"}, {});
    ADD_FAILURE() << "fit log loaded";
  } catch (const fit::FitLogError& e) {
    ExpectShortEcho(e.what(), "fit log");
  }
  std::vector<std::string> lines = ShippedNarxLines();
  SetWord(lines, "y0", 1, kMegabyteWord);
  try {
    (void)narx::ParseNarxModel(Sign(lines), "big.narx");
    ADD_FAILURE() << "NARX model loaded";
  } catch (const narx::NarxFileError& e) {
    ExpectShortEcho(e.what(), "NARX model");
  }
  const io::CandumpReadResult log = io::ReadCandumpLog(Write("(1.0) can0 100#" + kMegabyteWord + "\n", ".log"));
  ASSERT_EQ(log.malformed.size(), 1u);
  ExpectShortEcho(log.malformed.front().reason, "candump");
  try {
    (void)io::ParseDbc("BO_ 256 " + kMegabyteWord + " : 8 VCU\n", "big.dbc");
    ADD_FAILURE() << "DBC loaded";
  } catch (const io::DbcError& e) {
    EXPECT_LT(std::string(e.what()).size(), 600u) << std::string(e.what()).substr(0, 600);
  }
}

TEST(Shorten, CutsAtAWholeUtf8Character) {
  EXPECT_EQ(io::Quote("abc"), "'abc'");
  EXPECT_EQ(io::Quote(std::string(40, 'a')), "'" + std::string(40, 'a') + "'");
  EXPECT_EQ(io::Quote(std::string(41, 'a')), "'" + std::string(40, 'a') + "...'");
  // 39 ASCII characters and a 2-byte "ä": the cut at 40 would split it, so it goes whole.
  EXPECT_EQ(io::Shorten(std::string(39, 'a') + "\xC3\xA4" + "b"), std::string(39, 'a') + "...");
}

// --- item 16: CR-only line endings -----------------------------------------------------------------

TEST(LineEndings, LineReaderAndNextLineSplitOnLfCrLfAndLoneCr) {
  const std::string text = "a\nb\r\nc\rd\r\re\n\n\r\rf\r\r\ng";
  const std::vector<std::string> want = {"a", "b", "c", "d", "", "e", "", "", "", "f", "", "g"};
  std::istringstream in(text);
  io::LineReader reader(in);
  std::vector<std::string> got;
  for (std::string_view l; reader.Next(l);) got.emplace_back(l);
  EXPECT_EQ(got, want);
  std::vector<std::string> from_memory;
  std::string_view line;
  bool ended = true;
  for (std::size_t pos = 0; io::NextLine(text, pos, line, &ended);) from_memory.emplace_back(line);
  EXPECT_EQ(from_memory, want);
  EXPECT_FALSE(ended);  // "e" has no ending
}

TEST_F(InputFilesTest, CrOnlyFilesReadAsTheirLfVersionsInEveryReader) {
  for (const std::string ending : {"\r", "\r\n"}) {
    // Drive cycle (SignificantLines).
    const std::string cycle = "# comment\ntime_s,speed_kmh\n0,0\n10,32\n20,32\n";
    EXPECT_EQ(io::LoadDriveCycleCsv(Write(WithEndings(cycle, ending), ".csv")).speed_mps,
              io::LoadDriveCycleCsv(Write(cycle, ".csv")).speed_mps);
    // Maneuver (SignificantLines).
    const std::string maneuver = Slurp(SourcePath("config/maneuvers/example_launch.csv"));
    EXPECT_EQ(io::LoadManeuverCsv(Write(WithEndings(maneuver, ending), ".csv")).pedal,
              io::LoadManeuverCsv(SourcePath("config/maneuvers/example_launch.csv")).pedal);
    // candump.
    const std::string dump = Slurp(SourcePath("config/maneuvers/example_pedal.log"));
    const io::CandumpReadResult a = io::ReadCandumpLog(Write(WithEndings(dump, ending), ".log"));
    const io::CandumpReadResult b = io::ReadCandumpLog(SourcePath("config/maneuvers/example_pedal.log"));
    EXPECT_EQ(a.frames.size(), b.frames.size());
    EXPECT_EQ(a.malformed_lines, 0);
    // DBC.
    const std::string dbc = Slurp(SourcePath("config/can/velbench.dbc"));
    const io::DbcDatabase d = io::ParseDbc(WithEndings(dbc, ending), "cr.dbc");
    ASSERT_NE(d.FindMessage("VCU_Pedal"), nullptr);
    EXPECT_EQ(d.FindMessage("VCU_Pedal")->FindSignal("AccelPedal")->line, 19);
    EXPECT_EQ(d.messages.size(), io::LoadDbc(SourcePath("config/can/velbench.dbc")).messages.size());
    // Fit log.
    const std::string fit_log = "# mass_kg: 1500\ntime_s,speed_m_s\n0,10\n1,9.9\n2,9.8\n3,9.7\n";
    const fit::CsvLog f = fit::ReadCsvLog(Write(WithEndings(fit_log, ending), ".csv"), {"speed_m_s"}, {});
    EXPECT_EQ(f.Column("speed_m_s"), (std::vector<double>{10, 9.9, 9.8, 9.7}));
    EXPECT_EQ(f.metadata.at("mass_kg"), 1500.0);
    // NARX model: the checksum covers the bytes as written, so a CR file carries its own.
    const narx::NarxModel m = narx::ParseNarxModel(Sign(ShippedNarxLines(), ending), "cr.narx");
    EXPECT_EQ(narx::FormatNarxModel(m), Slurp(SourcePath("config/narx/virtual_vcu.narx")));
  }
}

}  // namespace
}  // namespace velbench
