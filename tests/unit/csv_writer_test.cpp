// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/csv_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace velbench::io {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CsvWriter, WritesShortestRoundTripNumbersAndRenamesOnCommit) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_csv_" + std::to_string(::getpid()) + ".csv")).string();
  {
    CsvWriter csv(path, {"a", "b"});
    csv.Row({0.1, -2.5e-7});
    csv.Flush();
    EXPECT_FALSE(std::filesystem::exists(path));  // only the .partial exists until Commit
    EXPECT_EQ(Slurp(path + ".partial"), "a,b\n0.1,-2.5e-07\n");
    csv.Commit();
  }
  EXPECT_EQ(Slurp(path), "a,b\n0.1,-2.5e-07\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  std::filesystem::remove(path);
}

TEST(CsvWriter, AbandonedWriterLeavesOnlyCompleteLines) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_csv2_" + std::to_string(::getpid()) + ".csv")).string();
  {
    CsvWriter csv(path, {"x"});
    for (int i = 0; i < 100000; ++i) csv.Row({static_cast<double>(i)});
  }  // no Commit: e.g. a run that failed
  EXPECT_FALSE(std::filesystem::exists(path));
  const std::string text = Slurp(path + ".partial");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::filesystem::remove(path + ".partial");
}

TEST(CsvWriter, RejectsWrongRowWidthAndUnwritablePath) {
  EXPECT_THROW(CsvWriter("/nonexistent-dir/x.csv", {"a"}), std::runtime_error);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_csv3_" + std::to_string(::getpid()) + ".csv")).string();
  CsvWriter csv(path, {"a", "b"});
  EXPECT_THROW(csv.Row({1.0}), std::invalid_argument);
  csv.Commit();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace velbench::io
