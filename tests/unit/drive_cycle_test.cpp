// SPDX-License-Identifier: Apache-2.0
// Drive cycles: the shipped ones match their published checksums, user CSV files are read in
// their stated units, and every malformed file is rejected with its file and line.
#include "velbench/io/drive_cycle.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace velbench::io {
namespace {

// Pins $VELBENCH_CONFIG_DIR to the source tree so that a value in the caller's environment
// cannot change which files the shipped names resolve to; restores it afterwards.
class DriveCycleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // NOLINTNEXTLINE(concurrency-mt-unsafe): the test's own thread is the only one
    if (const char* old = std::getenv("VELBENCH_CONFIG_DIR")) saved_env_ = old;
    // NOLINTNEXTLINE(concurrency-mt-unsafe): the test's own thread is the only one
    ::setenv("VELBENCH_CONFIG_DIR", testing::SourcePath("config").c_str(), 1);
  }
  void TearDown() override {
    if (saved_env_) {
      // NOLINTNEXTLINE(concurrency-mt-unsafe): the test's own thread is the only one
      ::setenv("VELBENCH_CONFIG_DIR", saved_env_->c_str(), 1);
    } else {
      // NOLINTNEXTLINE(concurrency-mt-unsafe): the test's own thread is the only one
      ::unsetenv("VELBENCH_CONFIG_DIR");
    }
    for (const auto& p : files_) std::filesystem::remove(p);
  }

  // A temp file with the pid and the test name in its name (ctest may run tests in parallel).
  std::string Write(const std::string& text, const std::string& suffix = "") {
    std::string path = (std::filesystem::temp_directory_path() /
                        ("velbench_cycle_" + std::to_string(::getpid()) + "_" +
                         ::testing::UnitTest::GetInstance()->current_test_info()->name() + suffix + ".csv"))
                           .string();
    std::ofstream(path, std::ios::binary) << text;
    files_.push_back(path);
    return path;
  }

  // Loads `text` and expects a DriveCycleError on `line` whose message contains every `parts`.
  void ExpectError(const std::string& text, int line, const std::vector<std::string>& parts) {
    const std::string path = Write(text);
    try {
      (void)LoadDriveCycleCsv(path);
      ADD_FAILURE() << "expected DriveCycleError for:\n" << text;
    } catch (const DriveCycleError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << e.what();
      const std::string prefix = line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
      for (const auto& p : parts) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " in " << e.what();
      }
    }
  }

  std::optional<std::string> saved_env_;
  std::vector<std::string> files_;
};

double SumKmh(const DriveCycle& c) { return std::accumulate(c.speed_mps.begin(), c.speed_mps.end(), 0.0) * 3.6; }

struct ShippedFigures {
  const char* name;
  std::size_t samples;
  double sum_kmh;     ///< checksum of config/cycles/README.md (= the JRC wltp package's)
  double table_km;    ///< the README table's distance, two decimals
  double distance_m;  ///< the exact trapezoidal distance of the data
  double v_max_kmh;
};

// wltc_class1: the shared README printed 8.09 km; the data integrate to 8097.56 m = 8.10 km
// (see config/cycles/README.md), so the table here carries 8.10.
constexpr ShippedFigures kShipped[] = {
    {"wltc_class1", 1023, 29151.2, 8.10, 8097.556, 64.4},
    {"wltc_class2", 1801, 81536.9, 22.65, 22649.139, 123.1},
    {"wltc_class2_3phase", 1478, 52667.1, 14.63, 14629.750, 85.2},
    {"wltc_class3a", 1801, 83496.9, 23.19, 23193.583, 131.3},
    {"wltc_class3b", 1801, 83758.6, 23.27, 23266.278, 131.3},
    {"nedc", 1180, 39647.5, 11.01, 11013.194, 120.0},
};

TEST_F(DriveCycleTest, ShippedNamesAreTheDocumentedOnes) {
  std::vector<std::string> want;
  for (const auto& s : kShipped) want.emplace_back(s.name);
  auto got = ShippedDriveCycles();
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want);
}

TEST_F(DriveCycleTest, ShippedCyclesMatchTheirChecksums) {
  for (const auto& s : kShipped) {
    SCOPED_TRACE(s.name);
    const DriveCycle c = LoadDriveCycle(s.name);
    EXPECT_EQ(c.name, s.name);
    ASSERT_EQ(c.time_s.size(), s.samples);
    ASSERT_EQ(c.speed_mps.size(), s.samples);
    EXPECT_TRUE(c.slope_rad.empty());
    // 1 Hz from 0 s.
    EXPECT_DOUBLE_EQ(c.time_s.front(), 0.0);
    EXPECT_DOUBLE_EQ(c.duration_s(), static_cast<double>(s.samples - 1));
    EXPECT_NEAR(SumKmh(c), s.sum_kmh, 1e-6);
    const double d = c.DistanceM();
    EXPECT_LE(std::abs(d - s.table_km * 1000.0), 5.0) << "distance " << d << " m";
    EXPECT_NEAR(d, s.distance_m, 1.0);
    EXPECT_NEAR(*std::max_element(c.speed_mps.begin(), c.speed_mps.end()) * 3.6, s.v_max_kmh, 1e-9);
    // Every WLTC and the NEDC start and end at standstill.
    EXPECT_EQ(c.speed_mps.front(), 0.0);
    EXPECT_EQ(c.speed_mps.back(), 0.0);
  }
}

TEST_F(DriveCycleTest, Class2ThreePhaseIsTheFirst1477SecondsOfClass2) {
  const DriveCycle full = LoadDriveCycle("wltc_class2");
  const DriveCycle three = LoadDriveCycle("wltc_class2_3phase");
  ASSERT_EQ(three.time_s.size(), 1478u);
  EXPECT_DOUBLE_EQ(three.time_s.back(), 1477.0);
  EXPECT_EQ(three.source, full.source);
  for (std::size_t i = 0; i < three.time_s.size(); ++i) {
    ASSERT_EQ(three.time_s[i], full.time_s[i]);
    ASSERT_EQ(three.speed_mps[i], full.speed_mps[i]);
  }
  EXPECT_EQ(three.speed_mps.back(), 0.0);  // the high phase ends at standstill
}

TEST_F(DriveCycleTest, ShippedSpeedsAreTheFileValuesInMetresPerSecond) {
  const DriveCycle c = LoadDriveCycle("wltc_class3b");
  // WLTC class 3b reaches its 131.3 km/h maximum in the extra-high phase.
  const auto top = std::max_element(c.speed_mps.begin(), c.speed_mps.end());
  EXPECT_GT(c.time_s[static_cast<std::size_t>(top - c.speed_mps.begin())], 1477.0);
  EXPECT_DOUBLE_EQ(c.SpeedAt(c.time_s[100]), c.speed_mps[100]);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(100.5), c.speed_mps[101] - c.speed_mps[100]);
}

TEST_F(DriveCycleTest, AShippedNameWinsButAPathAlsoLoads) {
  const std::string path = Write("time_s,speed_kmh\n0,0\n1,36\n");
  const DriveCycle c = LoadDriveCycle(path);
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.name, std::filesystem::path(path).stem().string());
  EXPECT_DOUBLE_EQ(c.speed_mps[1], 10.0);
}

TEST_F(DriveCycleTest, UnknownNameListsTheShippedOnes) {
  try {
    (void)LoadDriveCycle("wltc_class4");
    FAIL() << "expected DriveCycleError";
  } catch (const DriveCycleError& e) {
    EXPECT_EQ(e.file(), "wltc_class4");
    EXPECT_EQ(e.line(), 0);
    for (const auto& n : ShippedDriveCycles()) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << n;
    }
  }
}

TEST_F(DriveCycleTest, ShippedNameHonoursTheConfigDirectory) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("velbench_nocfg_" + std::to_string(::getpid()))).string();
  // NOLINTNEXTLINE(concurrency-mt-unsafe): the test's own thread is the only one
  ::setenv("VELBENCH_CONFIG_DIR", dir.c_str(), 1);
  try {
    (void)LoadDriveCycle("nedc");
    FAIL() << "expected DriveCycleError";
  } catch (const DriveCycleError& e) {
    EXPECT_EQ(e.file(), dir + "/cycles/nedc.csv");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

// Hand-made: 0 -> 10 m/s in 2 s, then 10 -> 4 m/s in 3 s.
TEST_F(DriveCycleTest, InterpolatesLinearlyAndAccelerationIsTheIntervalSlope) {
  const DriveCycle c = LoadDriveCycleCsv(Write("time_s,speed_mps\n0,0\n2,10\n5,4\n"));
  EXPECT_DOUBLE_EQ(c.SpeedAt(1.0), 5.0);
  EXPECT_DOUBLE_EQ(c.SpeedAt(2.0), 10.0);
  EXPECT_DOUBLE_EQ(c.SpeedAt(3.5), 7.0);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(0.0), 5.0);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(1.0), 5.0);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(2.0), -2.0);  // a sample starts the next interval
  EXPECT_DOUBLE_EQ(c.AccelerationAt(4.9), -2.0);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(5.0), -2.0);  // the last interval is closed
  // Outside: the end values hold, so no acceleration.
  EXPECT_DOUBLE_EQ(c.SpeedAt(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(c.SpeedAt(9.0), 4.0);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(-0.1), 0.0);
  EXPECT_DOUBLE_EQ(c.AccelerationAt(5.1), 0.0);
  EXPECT_DOUBLE_EQ(c.SlopeAt(1.0), 0.0);
  EXPECT_DOUBLE_EQ(c.duration_s(), 5.0);
  EXPECT_DOUBLE_EQ(c.DistanceM(), 0.5 * 10 * 2 + 0.5 * (10 + 4) * 3);
}

TEST_F(DriveCycleTest, TruncatedKeepsSamplesUpToTheEndInclusive) {
  const DriveCycle c = LoadDriveCycleCsv(Write("time_s,speed_mps,slope_rad\n0,0,0\n2,10,0.1\n5,4,0.2\n"));
  const DriveCycle a = c.Truncated(2.0, "first");
  EXPECT_EQ(a.name, "first");
  EXPECT_EQ(a.source, c.source);
  EXPECT_EQ(a.time_s, (std::vector<double>{0, 2}));
  EXPECT_EQ(a.slope_rad, (std::vector<double>{0, 0.1}));
  EXPECT_EQ(c.Truncated(4.99, "b").time_s.size(), 2u);  // no interpolated end sample
  EXPECT_EQ(c.Truncated(99.0, "c").time_s.size(), 3u);
  EXPECT_THROW((void)c.Truncated(1.0, "d"), DriveCycleError);
}

TEST_F(DriveCycleTest, UserFileInMinutesMetresPerSecondAndPercent) {
  // Comments, blank lines, CRLF, spaces, another column order and header case are all fine.
  const DriveCycle c = LoadDriveCycleCsv(
      Write("# a hill climb\r\n\r\n Speed_MPS , time_min, slope_pct\r\n0, 0, 0\r\n# at speed\r\n10,0.5,5\r\n"
            "10,1,10\r\n"));
  EXPECT_EQ(c.time_s, (std::vector<double>{0, 30, 60}));
  EXPECT_EQ(c.speed_mps, (std::vector<double>{0, 10, 10}));
  ASSERT_EQ(c.slope_rad.size(), 3u);
  EXPECT_DOUBLE_EQ(c.slope_rad[1], std::atan(0.05));
  EXPECT_DOUBLE_EQ(c.SlopeAt(45.0), 0.5 * (std::atan(0.05) + std::atan(0.10)));
  EXPECT_DOUBLE_EQ(c.SlopeAt(100.0), std::atan(0.10));
  EXPECT_DOUBLE_EQ(c.AccelerationAt(15.0), 10.0 / 30.0);
  EXPECT_DOUBLE_EQ(c.DistanceM(), 150.0 + 300.0);
}

TEST_F(DriveCycleTest, MilesPerHourAreConvertedExactly) {
  const DriveCycle c = LoadDriveCycleCsv(Write("time_s,speed_mph\n0,0\n1,10\n"));
  EXPECT_DOUBLE_EQ(c.speed_mps[1], 4.4704);
}

TEST_F(DriveCycleTest, ElevationBecomesTheSlopeOfEachInterval) {
  // Intervals travel 5, 10, 5 and 0 m; the last one "climbs" 0.5 m standing still.
  const DriveCycle c =
      LoadDriveCycleCsv(Write("time_s,speed_mps,elevation_m\n0,0,100\n1,10,100.5\n2,10,101.5\n3,0,101.5\n4,0,102\n"));
  ASSERT_EQ(c.slope_rad.size(), 5u);
  EXPECT_DOUBLE_EQ(c.slope_rad[0], std::atan(0.5 / 5.0));
  EXPECT_DOUBLE_EQ(c.slope_rad[1], std::atan(1.0 / 10.0));
  EXPECT_DOUBLE_EQ(c.slope_rad[2], 0.0);
  EXPECT_DOUBLE_EQ(c.slope_rad[3], 0.0);  // zero distance: no gradient defined, 0
  EXPECT_DOUBLE_EQ(c.slope_rad[4], 0.0);  // the last sample repeats the last interval
  EXPECT_DOUBLE_EQ(c.SlopeAt(0.0), std::atan(0.1));
}

// The example of docs/drive-cycles.md.
TEST_F(DriveCycleTest, DocumentedExampleLoads) {
  const DriveCycle c = LoadDriveCycleCsv(
      Write("# hill climb for the rear axle\ntime_min,speed_kmh,elevation_m\n0,0,120.0\n0.5,30,121.5\n"
            "1.0,50,125.0\n1.5,50,130.0\n2.0,0,131.0\n"));
  EXPECT_EQ(c.time_s, (std::vector<double>{0, 30, 60, 90, 120}));
  EXPECT_DOUBLE_EQ(c.speed_mps[2], 50.0 / 3.6);
  // First interval: 0 -> 30 km/h in 30 s covers 125 m and climbs 1.5 m.
  EXPECT_DOUBLE_EQ(c.slope_rad[0], std::atan(1.5 / 125.0));
  EXPECT_DOUBLE_EQ(c.DistanceM(), 125.0 + 1200.0 / 3.6 + 1500.0 / 3.6 + 750.0 / 3.6);
}

TEST_F(DriveCycleTest, MissingFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_missing_" + std::to_string(::getpid()) + ".csv")).string();
  try {
    (void)LoadDriveCycleCsv(path);
    FAIL() << "expected DriveCycleError";
  } catch (const DriveCycleError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()), path + ": no such file");
  }
}

TEST_F(DriveCycleTest, DirectoryIsNotACycle) {
  const std::string dir = testing::SourcePath("config/cycles");
  EXPECT_THROW((void)LoadDriveCycleCsv(dir), DriveCycleError);
}

// A device or a FIFO is refused before it is opened (fuzz finding, lcm_command: a START naming
// /dev/zero read until memory ran out, a FIFO blocked the open for ever).
TEST_F(DriveCycleTest, DeviceAndFifoAreRefusedAtOnce) {
  for (const std::string path : {"/dev/zero", "/dev/null"}) {
    try {
      (void)LoadDriveCycle(path);
      ADD_FAILURE() << "expected DriveCycleError for " << path;
    } catch (const DriveCycleError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": not a regular file (a device, FIFO or socket), not a CSV file");
    }
  }
  const std::string fifo =
      (std::filesystem::temp_directory_path() / ("velbench_fifo_" + std::to_string(::getpid()) + ".csv")).string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW((void)LoadDriveCycleCsv(fifo), DriveCycleError);  // no writer: would block in open
  std::filesystem::remove(fifo);
}

TEST_F(DriveCycleTest, EmptyFiles) {
  ExpectError("", 0, {"empty file"});
  ExpectError("# only a comment\n\n   \n", 0, {"empty file"});
}

TEST_F(DriveCycleTest, NoHeader) { ExpectError("# data only\n0,0\n1,10\n", 2, {"no header", "time_s,speed_kmh"}); }

TEST_F(DriveCycleTest, MissingTimeColumnSaysWhatWasFoundAndWhatIsAccepted) {
  ExpectError("t,speed_kmh\n0,0\n1,1\n", 1, {"no time column", "'t', 'speed_kmh'", "time_s, time_min"});
}

TEST_F(DriveCycleTest, MissingSpeedColumnSaysWhatWasFoundAndWhatIsAccepted) {
  ExpectError("\ntime_s,v_kmh\n0,0\n1,1\n", 2,
              {"no speed column", "'time_s', 'v_kmh'", "speed_kmh, speed_mps, speed_mph"});
}

TEST_F(DriveCycleTest, UnknownAndDuplicateColumns) {
  ExpectError("time_s,speed_kmh,slope_deg\n0,0,1\n1,1,1\n", 1, {"unknown column 'slope_deg'", "slope_pct"});
  ExpectError("time_s,speed_kmh,speed_mps\n0,0,0\n1,1,1\n", 1, {"'speed_kmh' and 'speed_mps'"});
  ExpectError("time_s,speed_kmh,slope_pct,elevation_m\n0,0,0,0\n1,1,1,1\n", 1, {"'slope_pct' and 'elevation_m'"});
}

TEST_F(DriveCycleTest, RowWithTheWrongNumberOfCells) {
  ExpectError("time_s,speed_kmh\n0,0\n1,1,1\n2,2\n", 3, {"3 cells", "header has 2"});
  ExpectError("time_s,speed_kmh\n0,0\n1\n", 3, {"1 cells"});
}

TEST_F(DriveCycleTest, NonNumericCell) {
  ExpectError("time_s,speed_kmh\n0,0\n1,fast\n", 3, {"speed_kmh: 'fast' is not a number"});
  ExpectError("time_s,speed_kmh\n0,0\n1,\n", 3, {"speed_kmh: '' is not a number"});
  ExpectError("time_s,speed_kmh\n0,0\n1s,3\n", 3, {"time_s: '1s' is not a number"});
}

TEST_F(DriveCycleTest, NotFinite) {
  ExpectError("time_s,speed_kmh\n0,0\n1,nan\n", 3, {"'nan' is not finite"});
  ExpectError("time_s,speed_kmh\n0,0\ninf,1\n", 3, {"'inf' is not finite"});
  ExpectError("time_s,speed_kmh,slope_pct\n0,0,0\n1,1,-inf\n", 3, {"slope_pct: '-inf' is not finite"});
}

TEST_F(DriveCycleTest, NegativeSpeed) {
  ExpectError("time_s,speed_kmh\n0,0\n1,-0.5\n", 3, {"speed_kmh: -0.5 is negative"});
}

TEST_F(DriveCycleTest, NonIncreasingTimeNamesBothTimes) {
  ExpectError("time_s,speed_kmh\n0,0\n2,1\n1.5,1\n", 4, {"time 1.5", "previous row's 2 (line 3)"});
  ExpectError("time_s,speed_kmh\n0,0\n# pause\n0,1\n", 4, {"time 0", "previous row's 0 (line 2)"});
}

TEST_F(DriveCycleTest, SlopeAngleOutOfRange) {
  ExpectError("time_s,speed_kmh,slope_rad\n0,0,0\n1,1,2\n", 3, {"slope_rad"});
}

TEST_F(DriveCycleTest, FewerThanTwoRows) {
  ExpectError("time_s,speed_kmh\n", 0, {"at least two samples, found 0"});
  ExpectError("time_s,speed_kmh\n0,0\n", 0, {"at least two samples, found 1"});
}

}  // namespace
}  // namespace velbench::io
