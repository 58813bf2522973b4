// SPDX-License-Identifier: Apache-2.0
// Maneuver files: the shipped example loads and is physically consistent, columns are read by
// name in their units, every malformed file is rejected with its line, and a pedal from a CAN
// log replaces the file's pedal with a zero-order hold.
#include "velbench/io/maneuver_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace velbench::io {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

const std::string kHeader = "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm\n";

class ManeuverFileTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& p : files_) {
      std::filesystem::remove(p);
    }
  }

  // A temp file with the pid and the test name in its name (ctest may run tests in parallel).
  std::string Write(const std::string& text, const std::string& suffix = ".csv") {
    std::string path =
        (std::filesystem::temp_directory_path() /
         ("velbench_maneuver_" + std::to_string(::getpid()) + "_" +
          ::testing::UnitTest::GetInstance()->current_test_info()->name() + std::to_string(files_.size()) + suffix))
            .string();
    std::ofstream(path, std::ios::binary) << text;
    files_.push_back(path);
    return path;
  }

  // Loads `text` and expects a ManeuverFileError on `line` whose message contains every part.
  void ExpectError(const std::string& text, int line, const std::vector<std::string>& parts,
                   const ManeuverReadOptions& options = {}) {
    const std::string path = Write(text);
    try {
      (void)LoadManeuverCsv(path, options);
      ADD_FAILURE() << "expected ManeuverFileError for:\n" << text;
    } catch (const ManeuverFileError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << e.what();
      const std::string prefix = line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
      for (const auto& p : parts) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " in " << e.what();
      }
    }
  }

  std::vector<std::string> files_;
};

TEST_F(ManeuverFileTest, ShippedExampleIsAGentleLaunchAndStop) {
  const Maneuver m = LoadManeuverCsv(SourcePath("config/maneuvers/example_launch.csv"));
  EXPECT_EQ(m.name, "example_launch");
  ASSERT_EQ(m.t_s.size(), 1001u);
  EXPECT_DOUBLE_EQ(m.duration_s(), 10.0);
  EXPECT_TRUE(m.has_drive_moment);
  EXPECT_TRUE(m.has_pedal);
  EXPECT_FALSE(m.has_speed);
  EXPECT_TRUE(m.speed_m_s.empty());
  ASSERT_EQ(m.pedal.size(), 1001u);
  ASSERT_EQ(m.slope_rad.size(), 1001u);
  EXPECT_EQ(m.omega_ref_fl_rad_s, m.omega_ref_fr_rad_s);
  const double top = *std::max_element(m.omega_ref_fl_rad_s.begin(), m.omega_ref_fl_rad_s.end());
  EXPECT_NEAR(top, 30.0, 1e-9);
  EXPECT_EQ(m.omega_ref_fl_rad_s.front(), 0.0);
  EXPECT_EQ(m.omega_ref_fl_rad_s.back(), 0.0);
  for (std::size_t i = 0; i < m.t_s.size(); ++i) {
    ASSERT_GE(m.pedal[i], 0.0);
    ASSERT_LE(m.pedal[i], 1.0);
    ASSERT_GE(m.brake_moment_nm[i], 0.0);
    ASSERT_EQ(m.slope_rad[i], 0.0);
  }
  // Brakes only at the end, drives only before.
  double brake_start = 1e9;
  for (std::size_t i = 0; i < m.t_s.size(); ++i) {
    if (m.brake_moment_nm[i] > 0.0) {
      brake_start = std::min(brake_start, m.t_s[i]);
    }
  }
  EXPECT_GT(brake_start, 6.0);
  // Drive moment ~ m r^2 domega/dt + r f_r m g for an 1800 kg car on 0.3 m wheels (f_r = 0.01),
  // the wheel acceleration by central differences, in mid-launch.
  for (const std::size_t i : {200u, 300u, 400u, 500u}) {
    const double alpha = (m.omega_ref_fl_rad_s[i + 1] - m.omega_ref_fl_rad_s[i - 1]) / (m.t_s[i + 1] - m.t_s[i - 1]);
    const double want = 1800.0 * 0.3 * 0.3 * alpha + 0.3 * 0.01 * 1800.0 * 9.81;
    EXPECT_NEAR(m.drive_moment_ref_nm[i], want, 0.02 * want) << "t = " << m.t_s[i];
  }
}

TEST_F(ManeuverFileTest, ColumnsByNameInAnyOrderWithUnits) {
  const Maneuver m = LoadManeuverCsv(
      Write("# logged on the proving ground\r\n"
            "\r\n"
            " Pedal_Pct , slope_pct, t_s, omega_ref_fr_rad_s, speed_m_s, omega_ref_fl_rad_s, brake_moment_nm\r\n"
            "0, 0, 0.0, 0, 0, 0, 0\r\n"
            "# a comment between rows\r\n"
            "50, 10, 0.5, 2, 0.6, 2.5, 0\r\n"
            "100, -5, 1.0, 4, 1.2, 4.5, 300\r\n"));
  EXPECT_EQ(m.t_s, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(m.pedal, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(m.omega_ref_fl_rad_s, (std::vector<double>{0, 2.5, 4.5}));
  EXPECT_EQ(m.omega_ref_fr_rad_s, (std::vector<double>{0, 2, 4}));
  EXPECT_EQ(m.speed_m_s, (std::vector<double>{0, 0.6, 1.2}));
  EXPECT_EQ(m.brake_moment_nm, (std::vector<double>{0, 0, 300}));
  ASSERT_EQ(m.slope_rad.size(), 3u);
  EXPECT_DOUBLE_EQ(m.slope_rad[1], std::atan(0.10));
  EXPECT_DOUBLE_EQ(m.slope_rad[2], std::atan(-0.05));
  EXPECT_TRUE(m.has_pedal);
  EXPECT_TRUE(m.has_speed);
  EXPECT_FALSE(m.has_drive_moment);
  EXPECT_TRUE(m.drive_moment_ref_nm.empty());
  EXPECT_DOUBLE_EQ(m.duration_s(), 1.0);
}

// Not a regular file: refused before it is opened (fuzz finding, lcm_command: /dev/zero was read
// until memory ran out).
TEST_F(ManeuverFileTest, DeviceIsRefusedAtOnce) {
  try {
    (void)LoadManeuverCsv("/dev/zero");
    ADD_FAILURE() << "expected ManeuverFileError";
  } catch (const ManeuverFileError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST_F(ManeuverFileTest, OptionalColumnsDefault) {
  const Maneuver m = LoadManeuverCsv(Write(kHeader + "0,0,0,10\n0.01,1,1,20\n"));
  EXPECT_EQ(m.brake_moment_nm, (std::vector<double>{0, 0}));
  EXPECT_EQ(m.slope_rad, (std::vector<double>{0, 0}));
  EXPECT_FALSE(m.has_pedal);
  EXPECT_TRUE(m.pedal.empty());
  EXPECT_EQ(m.drive_moment_ref_nm, (std::vector<double>{10, 20}));
}

TEST_F(ManeuverFileTest, EmptyCellIsAGap) {
  ExpectError(kHeader + "0,0,0,10\n0.01,,1,20\n", 3, {"omega_ref_fl_rad_s", "empty cell", "gap"});
  ExpectError(kHeader + "0,0,0,10\n0.01,1,1,\n", 3, {"drive_moment_ref_nm", "empty cell"});
}

TEST_F(ManeuverFileTest, NonNumericAndNonFiniteCells) {
  ExpectError(kHeader + "0,0,0,10\n0.01,1,abc,20\n", 3, {"omega_ref_fr_rad_s", "'abc' is not a number"});
  ExpectError(kHeader + "0,0,0,10\n0.01,1,1,nan\n", 3, {"drive_moment_ref_nm", "'nan' is not finite"});
  ExpectError(kHeader + "0,0,0,10\n0.01,1,1,10\n0.02,inf,1,10\n", 4, {"'inf' is not finite"});
  ExpectError(kHeader + "0,0,0,10\n0.01,1,1,10 20\n", 3, {"is not a number"});
}

TEST_F(ManeuverFileTest, UnsortedAndDuplicateTime) {
  ExpectError(kHeader + "0,0,0,10\n0.02,1,1,20\n0.01,1,1,20\n", 4, {"unsorted time", "0.01", "0.02", "line 3"});
  ExpectError(kHeader + "# header comment\n0,0,0,10\n0.01,1,1,20\n0.01,1,1,20\n", 5, {"duplicate time 0.01", "line 4"});
}

TEST_F(ManeuverFileTest, GapInTime) {
  ExpectError(kHeader + "0,0,0,10\n0.5,1,1,20\n2,1,1,20\n", 4, {"gap in time of 1.5 s after t=0.5", "max_gap_s is 1"});
  // The limit is an option: the same file reads with a larger one, and fails with a smaller one.
  const std::string path = Write(kHeader + "0,0,0,10\n0.5,1,1,20\n2,1,1,20\n");
  EXPECT_EQ(LoadManeuverCsv(path, {.max_gap_s = 2.0}).t_s.size(), 3u);
  ExpectError(kHeader + "0,0,0,10\n0.5,1,1,20\n", 3, {"gap in time of 0.5 s after t=0"}, {.max_gap_s = 0.1});
  ExpectError(kHeader + "0,0,0,10\n0.5,1,1,20\n", 0, {"max_gap_s must be > 0"}, {.max_gap_s = 0.0});
}

TEST_F(ManeuverFileTest, UnknownAndMissingColumns) {
  ExpectError("# c\nt_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm,slope_pc\n0,0,0,0,0\n", 2,
              {"unknown column 'slope_pc'", "accepted:", "slope_pct"});
  ExpectError("t_s,omega_ref_fl_rad_s,drive_moment_ref_nm\n0,0,0\n", 1,
              {"missing required column 'omega_ref_fr_rad_s'"});
  ExpectError("omega_ref_fl_rad_s,omega_ref_fr_rad_s,pedal_pct\n0,0,0\n", 1, {"missing required column 't_s'"});
  ExpectError("t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,brake_moment_nm\n0,0,0,0\n", 1,
              {"drive_moment_ref_nm or pedal_pct"});
  ExpectError("t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,pedal_pct,PEDAL_PCT\n0,0,0,0,0\n", 1,
              {"'pedal_pct' appears twice"});
  ExpectError("0,0,0,0\n1,1,1,1\n", 1, {"no header row"});
}

TEST_F(ManeuverFileTest, RowShapeAndRanges) {
  ExpectError(kHeader + "0,0,0,10\n0.01,1,1\n", 3, {"row has 3 cells, the header has 4"});
  ExpectError(kHeader + "0,0,0,10,5\n", 2, {"row has 5 cells"});
  const std::string pedal_header = "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,pedal_pct,brake_moment_nm\n";
  ExpectError(pedal_header + "0,0,0,0,0\n0.01,0,0,100.5,0\n", 3, {"pedal_pct", "100.5", "0..100"});
  ExpectError(pedal_header + "0,0,0,-1,0\n", 2, {"pedal_pct", "0..100"});
  ExpectError(pedal_header + "0,0,0,0,0\n0.01,0,0,0,-20\n", 3, {"brake_moment_nm", "negative"});
}

TEST_F(ManeuverFileTest, TooFewRowsAndMissingFiles) {
  ExpectError(kHeader + "0,0,0,10\n", 0, {"at least two rows, found 1"});
  ExpectError("# only a comment\n", 0, {"empty file"});
  EXPECT_THROW((void)LoadManeuverCsv("/nonexistent/maneuver.csv"), ManeuverFileError);
}

// --- Pedal from a CAN log ------------------------------------------------------------------------

class CandumpPedalTest : public ManeuverFileTest {
 protected:
  void SetUp() override { dbc_ = LoadDbc(SourcePath("config/can/velbench.dbc")); }

  // A VCU_Pedal line: AccelPedal in 0.1 %, 8 bytes.
  static std::string PedalLine(double t_s, int raw_tenths, int dlc = 8) {
    char data[17] = {};
    const unsigned char bytes[8] = {static_cast<unsigned char>(raw_tenths & 0xFF),
                                    static_cast<unsigned char>((raw_tenths >> 8) & 0xFF),
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0};
    for (int i = 0; i < dlc; ++i) {
      std::snprintf(data + 2 * i, 3, "%02X", bytes[i]);
    }
    char line[64];
    std::snprintf(line, sizeof line, "(%.6f) can0 100#%s\n", 1700000000.0 + t_s, data);
    return line;
  }

  Maneuver FiveSamples() {
    return LoadManeuverCsv(Write(kHeader + "0,0,0,0\n0.1,0,0,0\n0.2,0,0,0\n0.3,0,0,0\n0.4,0,0,0\n"));
  }

  DbcDatabase dbc_;
};

TEST_F(CandumpPedalTest, ShippedLogGivesTheExamplesPedal) {
  Maneuver m = LoadManeuverCsv(SourcePath("config/maneuvers/example_launch.csv"));
  const std::vector<double> file_pedal = m.pedal;
  const CandumpReadResult log = ReadCandumpLog(SourcePath("config/maneuvers/example_pedal.log"));
  const CandumpPedalStats stats = ApplyCandumpPedal(m, log, dbc_, "VCU_Pedal", "AccelPedal");
  EXPECT_EQ(stats.frames_used, 500);
  EXPECT_EQ(stats.short_frames, 0);
  EXPECT_EQ(stats.samples_before_log, 0);
  EXPECT_EQ(stats.samples_after_log, 501);  // the log covers 0..4.99 s, the maneuver 0..10 s
  EXPECT_NEAR(stats.last_frame_s, 4.99, 1e-6);
  ASSERT_EQ(m.pedal.size(), file_pedal.size());
  EXPECT_TRUE(m.has_pedal);
  // Both carry the pedal on the DBC's 0.1 % grid, so they agree sample for sample while the log
  // runs, and the log's last value holds after it.
  for (std::size_t i = 0; i < 500; ++i) {
    ASSERT_NEAR(m.pedal[i], file_pedal[i], 1e-12) << "t = " << m.t_s[i];
  }
  for (std::size_t i = 500; i < m.pedal.size(); ++i) {
    ASSERT_EQ(m.pedal[i], m.pedal[499]);
  }
  EXPECT_GT(m.pedal[300], 0.2);
}

TEST_F(CandumpPedalTest, ZeroOrderHoldFromTheLogsFirstFrame) {
  Maneuver m = FiveSamples();
  // The log starts with another message at 0; the pedal frames follow at 0.15, 0.2 and 0.35 s.
  const std::string text = "(1700000000.000000) can0 200#0000000000000000\n" + PedalLine(0.15, 100) +
                           PedalLine(0.2, 200) + PedalLine(0.35, 350);
  const CandumpReadResult log = ReadCandumpLog(Write(text, ".log"));
  ASSERT_EQ(log.malformed_lines, 0);
  const CandumpPedalStats stats = ApplyCandumpPedal(m, log, dbc_, "VCU_Pedal", "AccelPedal");
  EXPECT_EQ(stats.frames_used, 3);
  EXPECT_EQ(stats.samples_before_log, 2);  // t = 0 and 0.1 take the first frame's value
  EXPECT_EQ(stats.samples_after_log, 1);   // t = 0.4
  EXPECT_NEAR(stats.first_frame_s, 0.15, 1e-6);
  ASSERT_EQ(m.pedal.size(), 5u);
  EXPECT_DOUBLE_EQ(m.pedal[0], 0.10);
  EXPECT_DOUBLE_EQ(m.pedal[1], 0.10);
  EXPECT_DOUBLE_EQ(m.pedal[2], 0.20);  // a frame at the sample's own time counts
  EXPECT_DOUBLE_EQ(m.pedal[3], 0.20);
  EXPECT_DOUBLE_EQ(m.pedal[4], 0.35);
}

TEST_F(CandumpPedalTest, ShortFramesAreCountedNotDecoded) {
  Maneuver m = FiveSamples();
  const std::string text = PedalLine(0.0, 100) + PedalLine(0.1, 900, 1) + PedalLine(0.2, 300);
  const CandumpPedalStats stats =
      ApplyCandumpPedal(m, ReadCandumpLog(Write(text, ".log")), dbc_, "VCU_Pedal", "AccelPedal");
  EXPECT_EQ(stats.short_frames, 1);
  EXPECT_EQ(stats.frames_used, 2);
  EXPECT_DOUBLE_EQ(m.pedal[1], 0.10);  // the 1-byte frame at 0.1 s is skipped

  Maneuver only_short = FiveSamples();
  const CandumpReadResult log = ReadCandumpLog(Write(PedalLine(0.0, 100, 1) + PedalLine(0.1, 100, 1), ".log"));
  try {
    (void)ApplyCandumpPedal(only_short, log, dbc_, "VCU_Pedal", "AccelPedal");
    FAIL() << "expected ManeuverFileError";
  } catch (const ManeuverFileError& e) {
    EXPECT_EQ(e.file(), log.source);
    EXPECT_NE(std::string(e.what()).find("2 of its frames are shorter"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(only_short.has_pedal);  // unchanged on error
}

TEST_F(CandumpPedalTest, ClearErrors) {
  Maneuver m = FiveSamples();
  const CandumpReadResult log = ReadCandumpLog(Write(PedalLine(0.0, 100), ".log"));
  auto expect_error = [&](const std::string& message, const std::string& signal, const std::string& part) {
    try {
      (void)ApplyCandumpPedal(m, log, dbc_, message, signal);
      ADD_FAILURE() << "expected ManeuverFileError for " << message << "." << signal;
    } catch (const ManeuverFileError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << part << " in " << e.what();
    }
  };
  expect_error("VCU_Pedals", "AccelPedal", "'VCU_Pedals' is not in the DBC; it has: VCU_Pedal, VCU_Torque");
  expect_error("VCU_Pedal", "Accel", "'Accel' is not in message 'VCU_Pedal'; it has: AccelPedal, BrakePedal");
  expect_error("VCU_Torque", "MotorTorqueReq", "unit 'Nm'");
  expect_error("BENCH_Status", "BenchState", "unit ''");
  // A log without a single frame of the pedal message.
  const CandumpReadResult other = ReadCandumpLog(Write("(1.0) can0 200#0000000000000000\n", ".log"));
  try {
    (void)ApplyCandumpPedal(m, other, dbc_, "VCU_Pedal", "AccelPedal");
    FAIL() << "expected ManeuverFileError";
  } catch (const ManeuverFileError& e) {
    EXPECT_NE(std::string(e.what()).find("no frame of pedal message 'VCU_Pedal' (id 0x100)"), std::string::npos)
        << e.what();
  }
  // A pedal beyond 100 % is not clipped silently.
  const CandumpReadResult wild = ReadCandumpLog(Write(PedalLine(0.0, 1500), ".log"));
  try {
    (void)ApplyCandumpPedal(m, wild, dbc_, "VCU_Pedal", "AccelPedal");
    FAIL() << "expected ManeuverFileError";
  } catch (const ManeuverFileError& e) {
    EXPECT_NE(std::string(e.what()).find("150"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside 0..100"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace velbench::io
