// SPDX-License-Identifier: Apache-2.0
// candump logs: every form candump -l writes is read, a malformed line is counted with its line
// number and reason while the rest of the file is read, and FormatCandumpLine writes what
// ReadCandumpLog reads back.
#include "velbench/io/candump_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace velbench::io {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

class CandumpLogTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& p : files_) {
      std::filesystem::remove(p);
    }
  }

  // A temp file with the pid and the test name in its name (ctest may run tests in parallel).
  std::string Write(const std::string& text) {
    std::string path = (std::filesystem::temp_directory_path() /
                        ("velbench_candump_" + std::to_string(::getpid()) + "_" +
                         ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log"))
                           .string();
    std::ofstream(path, std::ios::binary) << text;
    files_.push_back(path);
    return path;
  }

  std::vector<std::string> files_;
};

TEST_F(CandumpLogTest, ReadsEveryFrameForm) {
  const CandumpReadResult r =
      ReadCandumpLog(Write("(1700000000.123456) can0 123#DEADBEEF\n"
                           "(1700000000.223456) can0 18FF1234#0102\r\n"  // CRLF
                           "\n"
                           "(1700000000.323456) can0 7FF#\n"
                           "(1700000000.423456) can0 123#R\n"
                           "(1700000000.523456) can0 00000123#R4\n"
                           "(1700000000.623456) can1 0a1#11.22.33\n"            // lower-case hex, '.' separators
                           "(1700000000.723456) can0 100#1122334455667788 T\n"  // candump -x direction marker
                           "  (1700000000.823456)\tcan0\t000#00  \n"));
  EXPECT_EQ(r.malformed_lines, 0) << (r.malformed.empty() ? "" : r.malformed[0].reason);
  EXPECT_EQ(r.fd_frames, 0);
  ASSERT_EQ(r.frames.size(), 8u);
  EXPECT_EQ(r.interfaces, (std::vector<std::string>{"can0", "can1"}));

  const CanFrame& a = r.frames[0];
  EXPECT_EQ(a.id, 0x123u);
  EXPECT_FALSE(a.extended);
  EXPECT_FALSE(a.remote);
  EXPECT_EQ(a.len, 4);
  EXPECT_EQ(a.data[0], 0xDE);
  EXPECT_EQ(a.data[3], 0xEF);
  EXPECT_EQ(a.data[4], 0x00);
  EXPECT_NEAR(a.time_s, 1700000000.123456, 1e-6);

  EXPECT_EQ(r.frames[1].id, 0x18FF1234u);
  EXPECT_TRUE(r.frames[1].extended);
  EXPECT_EQ(r.frames[1].len, 2);
  EXPECT_EQ(r.frames[2].id, 0x7FFu);
  EXPECT_EQ(r.frames[2].len, 0);
  EXPECT_TRUE(r.frames[3].remote);
  EXPECT_EQ(r.frames[3].len, 0);
  EXPECT_TRUE(r.frames[4].remote);
  EXPECT_TRUE(r.frames[4].extended);  // 8 digits: extended even for a small id
  EXPECT_EQ(r.frames[4].id, 0x123u);
  EXPECT_EQ(r.frames[4].len, 4);
  EXPECT_EQ(r.frames[5].id, 0x0A1u);
  EXPECT_EQ(r.frames[5].len, 3);
  EXPECT_EQ(r.frames[5].data[2], 0x33);
  EXPECT_EQ(r.frames[6].len, 8);
  EXPECT_EQ(r.frames[6].data[7], 0x88);
  EXPECT_EQ(r.frames[7].id, 0u);
}

TEST_F(CandumpLogTest, MalformedLinesAreCountedWithTheirLineAndTheRestIsRead) {
  const CandumpReadResult r =
      ReadCandumpLog(Write("(1.000000) can0 100#01\n"                      // 1 good
                           "garbage\n"                                     // 2
                           "(abc) can0 100#01\n"                           // 3
                           "(2.000000) can0 1000#01\n"                     // 4 four-digit id
                           "(3.000000) can0 100#012\n"                     // 5 odd digits
                           "(4.000000) can0 100#0G\n"                      // 6 not hex
                           "(5.000000) can0 800#01\n"                      // 7 beyond 11 bits
                           "(6.000000) can0 100#010203040506070809\n"      // 8 nine bytes
                           "(7.000000) can0 100#01\n"                      // 9 good
                           "(8.000000) can0\n"                             // 10 no frame
                           "(9.000000)can0 100#01\n"                       // 11 no blank
                           "(10.000000) can0 20000004#0000000000000000\n"  // 12 error frame
                           "(11.000000) can0 100#R9\n"                     // 13 remote DLC > 8
                           "(12.000000) can0 100#01 extra\n"               // 14 trailing text
                           "(13.000000 can0 100#01\n"                      // 15 no ')'
                           "(14.000000) can0 100#01\n"));                  // 16 good
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.frames[0].time_s, 1.0);
  EXPECT_EQ(r.frames[1].time_s, 7.0);
  EXPECT_EQ(r.frames[2].time_s, 14.0);
  EXPECT_EQ(r.malformed_lines, 13);
  ASSERT_EQ(r.malformed.size(), kCandumpReportedMalformed);
  const std::vector<std::pair<int, std::string>> want = {{2, "expected '(<time>)'"},
                                                         {3, "time 'abc' is not a number"},
                                                         {4, "3 hex digits (11-bit) or 8"},
                                                         {5, "odd number of hex digits"},
                                                         {6, "'G' in the data"},
                                                         {7, "above 7FF"},
                                                         {8, "more than 8 data bytes"},
                                                         {10, "no frame after the interface"},
                                                         {11, "expected a blank"},
                                                         {12, "error frame"}};
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(r.malformed[i].line, want[i].first) << r.malformed[i].reason;
    EXPECT_NE(r.malformed[i].reason.find(want[i].second), std::string::npos)
        << "line " << r.malformed[i].line << ": " << r.malformed[i].reason;
  }
}

// Fuzz finding (candump_log): a negative time was read as a frame that FormatCandumpLine (the
// log's writer) then refused with an exception; a time beyond the microsecond count of a long
// long overflowed llround. Both are malformed lines now, and the writer refuses the large one.
TEST_F(CandumpLogTest, TimesOutsideTheFormatAreMalformed) {
  const CandumpReadResult r =
      ReadCandumpLog(Write("(-700000000.040000) can0 100#00\n"
                           "(1e300) can0 100#00\n"
                           "(9000000000000.000000) can0 100#00\n"
                           "(8000000000000.000000) can0 100#01\n"));
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(FormatCandumpLine(r.frames[0], "can0"), "(8000000000000.000000) can0 100#01");
  ASSERT_EQ(r.malformed.size(), 3u);
  EXPECT_EQ(r.malformed[0].line, 1);
  EXPECT_EQ(r.malformed[0].reason, "time '-700000000.040000' is not 0 <= t < 9e12 s (seconds since the epoch)");
  EXPECT_EQ(r.malformed[1].line, 2);
  EXPECT_EQ(r.malformed[2].line, 3);
  CanFrame late;
  late.time_s = 1e300;
  EXPECT_THROW((void)FormatCandumpLine(late, "can0"), std::invalid_argument);
}

TEST_F(CandumpLogTest, AllMalformedLinesAreCountedButOnlyTheFirstKept) {
  std::string text;
  for (int i = 0; i < 25; ++i) {
    text += "(1.0) can0 12#00\n";
  }
  text += "(2.0) can0 012#00\n";
  const CandumpReadResult r = ReadCandumpLog(Write(text));
  EXPECT_EQ(r.malformed_lines, 25);
  ASSERT_EQ(r.malformed.size(), kCandumpReportedMalformed);
  EXPECT_EQ(r.malformed.back().line, static_cast<int>(kCandumpReportedMalformed));
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].id, 0x12u);
}

TEST_F(CandumpLogTest, FdFramesAreCountedNotRead) {
  const CandumpReadResult r =
      ReadCandumpLog(Write("(1.0) can0 123##1DEADBEEF\n"
                           "(1.1) can0 123##0" +
                           std::string(128, 'A') +
                           "\n"                  // 64 bytes
                           "(1.2) can0 123##\n"  // no flags: malformed
                           "(1.3) can0 123#DEADBEEF\n"));
  EXPECT_EQ(r.fd_frames, 2);
  EXPECT_EQ(r.malformed_lines, 1);
  ASSERT_EQ(r.malformed.size(), 1u);
  EXPECT_EQ(r.malformed[0].line, 3);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].len, 4);
}

TEST_F(CandumpLogTest, InterfaceFilter) {
  const std::string path = Write("(1.0) can0 100#01\n(1.1) can1 100#02\n(1.2) can0 100#03\n");
  const CandumpReadResult r = ReadCandumpLog(path, "can1");
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].data[0], 0x02);
  EXPECT_EQ(r.other_interface_frames, 2);
  EXPECT_EQ(r.interfaces, (std::vector<std::string>{"can0", "can1"}));
  EXPECT_EQ(ReadCandumpLog(path).frames.size(), 3u);
}

TEST_F(CandumpLogTest, UnreadableFileThrowsWithThePath) {
  const std::string missing = "/nonexistent/velbench.log";
  try {
    (void)ReadCandumpLog(missing);
    FAIL() << "expected CandumpError";
  } catch (const CandumpError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(std::string(e.what()).rfind(missing + ": ", 0), 0u) << e.what();
  }
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_THROW((void)ReadCandumpLog(dir), CandumpError);
  // An empty file is a log without frames, not an error.
  const CandumpReadResult empty = ReadCandumpLog(Write(""));
  EXPECT_TRUE(empty.frames.empty());
  EXPECT_EQ(empty.malformed_lines, 0);
}

TEST_F(CandumpLogTest, FormatWritesTheCandumpForm) {
  CanFrame f;
  f.id = 0x123;
  f.len = 4;
  f.data = {0xDE, 0xAD, 0xBE, 0xEF};
  f.time_s = 1700000000.123456;
  EXPECT_EQ(FormatCandumpLine(f, "can0"), "(1700000000.123456) can0 123#DEADBEEF");
  f.extended = true;
  f.id = 0x18FF1234;
  f.len = 0;
  f.time_s = 0.9999996;  // rounds up to the next whole second
  EXPECT_EQ(FormatCandumpLine(f, "vcan1"), "(0000000001.000000) vcan1 18FF1234#");
  f.remote = true;
  f.extended = false;
  f.id = 0x7;
  EXPECT_EQ(FormatCandumpLine(f, "can0"), "(0000000001.000000) can0 007#R");
  f.len = 3;
  EXPECT_EQ(FormatCandumpLine(f, "can0"), "(0000000001.000000) can0 007#R3");

  CanFrame bad;
  bad.len = 9;
  EXPECT_THROW((void)FormatCandumpLine(bad, "can0"), std::invalid_argument);
  bad.len = 0;
  bad.id = 0x800;
  EXPECT_THROW((void)FormatCandumpLine(bad, "can0"), std::invalid_argument);
  bad.id = 0;
  EXPECT_THROW((void)FormatCandumpLine(bad, "can 0"), std::invalid_argument);
  bad.time_s = -1.0;
  EXPECT_THROW((void)FormatCandumpLine(bad, "can0"), std::invalid_argument);
}

TEST_F(CandumpLogTest, FormatAndReadRoundTrip) {
  std::mt19937 rng(99);
  std::vector<CanFrame> frames;
  std::string text;
  for (int i = 0; i < 500; ++i) {
    CanFrame f;
    f.extended = (rng() % 3) == 0;
    f.id = static_cast<uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
    f.remote = (rng() % 10) == 0;
    f.len = static_cast<uint8_t>(rng() % 9);
    if (!f.remote) {
      for (std::size_t b = 0; b < f.len; ++b) {
        f.data[b] = static_cast<uint8_t>(rng());
      }
    }
    f.time_s = 1700000000.0 + i * 0.001 + static_cast<double>(rng() % 1000) * 1e-6;
    frames.push_back(f);
    text += FormatCandumpLine(f, i % 2 == 0 ? "can0" : "can1") + "\n";
  }
  const CandumpReadResult r = ReadCandumpLog(Write(text));
  EXPECT_EQ(r.malformed_lines, 0);
  ASSERT_EQ(r.frames.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(r.frames[i].id, frames[i].id);
    EXPECT_EQ(r.frames[i].extended, frames[i].extended);
    EXPECT_EQ(r.frames[i].remote, frames[i].remote);
    EXPECT_EQ(r.frames[i].len, frames[i].len);
    EXPECT_EQ(r.frames[i].data, frames[i].data);
    EXPECT_NEAR(r.frames[i].time_s, frames[i].time_s, 0.5e-6);
  }
}

TEST_F(CandumpLogTest, ShippedExampleLogIsClean) {
  const CandumpReadResult r = ReadCandumpLog(SourcePath("config/maneuvers/example_pedal.log"));
  EXPECT_EQ(r.malformed_lines, 0);
  EXPECT_EQ(r.fd_frames, 0);
  EXPECT_EQ(r.interfaces, (std::vector<std::string>{"can0"}));
  ASSERT_EQ(r.frames.size(), 600u);  // 5 s: VCU_Pedal at 100 Hz, VCU_Torque and BENCH_Speed at 10 Hz
  EXPECT_EQ(r.frames.front().id, 0x100u);
  EXPECT_EQ(r.frames.front().time_s, 1700000000.0);
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    ASSERT_GT(r.frames[i].time_s, r.frames[i - 1].time_s) << i;
  }
}

}  // namespace
}  // namespace velbench::io
