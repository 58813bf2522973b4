// SPDX-License-Identifier: Apache-2.0
// The output logs under a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored: write(2) fails with EFBIG,
// as on a full disk with ENOSPC): LcmLogWriter and CsvWriter end their file at its last complete
// record and say which; LcmPublisher keeps publishing and reports the log in Stats().failed_logs.
// The process-level tests are tests/integration/fault_logs_test.py.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <sys/resource.h>
#include <unistd.h>
#include <velbench/bench_state_t.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "velbench/io/csv_writer.hpp"
#include "velbench/io/lcm_log_writer.hpp"
#include "velbench/rt/lcm_publisher.hpp"

namespace velbench {
namespace {

// Lowers this process's soft file-size limit for the scope (and ignores SIGXFSZ, whose default
// would kill the test); restores both after.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    EXPECT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
    saved_handler_ = std::signal(SIGXFSZ, SIG_IGN);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, saved_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*saved_handler_)(int) = SIG_DFL;
};

std::string TempPath(const std::string& tag) {
  return (std::filesystem::temp_directory_path() / ("velbench_log_faults_" + tag + "_" + std::to_string(::getpid())))
      .string();
}

bench_state_t State(int i) {
  bench_state_t s{};
  s.utime = std::int64_t{100} * i;
  s.seq = i;
  s.step = i;
  return s;
}

// Every event lcm::LogFile reads: their count and the last one's timestamp.
std::pair<int, std::int64_t> ReadBack(const std::string& path) {
  lcm::LogFile in(path, "r");
  int n = 0;
  std::int64_t last = -1;
  while (const lcm::LogEvent* ev = in.readNextEvent()) {
    EXPECT_EQ(ev->eventnum, n);
    last = ev->timestamp;
    ++n;
  }
  return {n, last};
}

TEST(LogFaults, LcmLogWriterEndsAtItsLastCompleteRecordAtAFileSizeLimit) {
  const std::string path = TempPath("lcm") + ".lcmlog";
  constexpr rlim_t kLimit = 100000;  // not a multiple of the record size: the limit cuts a record
  io::LcmLogWriter log(path);
  std::string error;
  int written = 0;
  {
    const FileSizeLimit limit(kLimit);
    try {
      for (; written < 100000; ++written) log.Write(io::kStateChannel, State(written).utime, State(written));
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  ASSERT_FALSE(error.empty()) << "the limit was never hit";
  EXPECT_TRUE(log.failed());
  EXPECT_FALSE(log.is_open());
  EXPECT_EQ(log.error(), error);
  EXPECT_NE(error.find("EFBIG"), std::string::npos) << error;
  EXPECT_NE(error.find("the log ends after event " + std::to_string(log.events() - 1)), std::string::npos) << error;
  const auto [events, last_utime] = ReadBack(path);
  EXPECT_EQ(events, log.events());
  EXPECT_EQ(last_utime, log.last_utime_us());
  EXPECT_EQ(last_utime, State(events - 1).utime);
  const auto record = static_cast<std::uintmax_t>(28 + std::string(io::kStateChannel).size() +
                                                  static_cast<std::size_t>(State(0).getEncodedSize()));
  EXPECT_EQ(std::filesystem::file_size(path), record * static_cast<std::uintmax_t>(events)) << "a torn record";
  EXPECT_GT(std::filesystem::file_size(path), kLimit - record);
  EXPECT_THROW(log.Write(io::kStateChannel, 0, State(0)), std::logic_error);
  EXPECT_NO_THROW(log.Flush());
  EXPECT_NO_THROW(log.Close());
  std::filesystem::remove(path);
}

TEST(LogFaults, CsvWriterKeepsOnlyCompleteLinesAtAFileSizeLimit) {
  const std::string path = TempPath("csv") + ".csv";
  constexpr rlim_t kLimit = 150001;
  long long rows = -1;
  {
    io::CsvWriter csv(path, {"t_s", "value"});
    const FileSizeLimit limit(kLimit);
    try {
      for (int i = 0; i < 100000; ++i) csv.Row({1e-3 * i, 1.0 / 3.0 + i});
      csv.Commit();
    } catch (const io::CsvWriteError& e) {
      rows = e.rows();
      EXPECT_EQ(e.partial(), path + ".partial");
      EXPECT_NE(std::string(e.what()).find("EFBIG"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(csv.failed());
    EXPECT_NO_THROW(csv.Row({0.0, 0.0}));  // ignored
    EXPECT_THROW(csv.Commit(), std::runtime_error);
  }
  ASSERT_GT(rows, 0) << "the limit was never hit";
  EXPECT_FALSE(std::filesystem::exists(path));
  std::ifstream in(path + ".partial");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back(), '\n') << "a torn last line";
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), rows + 1);  // the header and the rows
  EXPECT_GT(s.size() + 64, kLimit);
  std::filesystem::remove(path + ".partial");
}

TEST(LogFaults, LcmPublisherPublishesOnAfterItsLogFailedAndReportsWhereItEnds) {
  const std::string path = TempPath("publisher") + ".lcmlog";
  constexpr int kMessages = 20000;
  rt::LcmPublisherOptions o;
  o.url = "memq://";
  o.log_path = path;
  rt::LcmPublisher pub(o);
  {
    const FileSizeLimit limit(200000);
    for (int i = 0; i < kMessages; ++i) {
      telemetry::BenchState s;
      s.utime = 100 * i;
      s.step = i;
      while (!pub.Post(s)) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    pub.Stop();
  }
  const rt::LcmPublisherStats st = pub.Stats();
  EXPECT_EQ(st.published, kMessages);
  EXPECT_EQ(st.errors, 0) << st.last_error;
  ASSERT_EQ(st.failed_logs.size(), 1u) << st.log_error;
  const rt::LogFailure& f = st.failed_logs[0];
  EXPECT_EQ(f.path, path);
  EXPECT_NE(f.error.find("EFBIG"), std::string::npos) << f.error;
  const auto [events, last_utime] = ReadBack(path);
  EXPECT_EQ(events, f.events);
  EXPECT_EQ(last_utime, f.last_utime_us);
  EXPECT_EQ(last_utime, 100 * (events - 1));
  EXPECT_LT(events, kMessages);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace velbench
