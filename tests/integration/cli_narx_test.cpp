// SPDX-License-Identifier: Apache-2.0
// `velbench narx coverage|train|eval` as a separate process on freshly generated data: the JSON
// keys of docs/identification.md, JSON alone on stdout, warnings on stderr. Training runs with
// quick options (1 unit, 1 iteration, 0.3 s): the full training is narx_training_test's job.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"

namespace {

using velbench::testing::RunCli;
using velbench::testing::RunCliStdout;
namespace fs = std::filesystem;

class CliNarx : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("velbench_cli_narx_" + std::to_string(::getpid()));
    const auto r = RunCli("narx generate --out " + dir_.string());
    ASSERT_EQ(r.status, 0) << r.out;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Data() const { return " --train " + Path("train.csv") + " --validation " + Path("validation.csv"); }
  std::string Stderr() const {
    std::ifstream in(Path("stderr.txt"));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

int CountLines(const std::string& text, const std::string& prefix) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

TEST_F(CliNarx, CoverageJsonHasDocumentedKeysAndWarningsGoToStderr) {
  const auto r = RunCliStdout("narx coverage --json" + Data(), Path("stderr.txt"));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* record : {"train", "validation"}) {
    const auto& c = j[record];
    for (const char* key : {"name", "samples", "duration_s", "signals", "histograms", "grid"})
      EXPECT_TRUE(c.contains(key)) << record << " " << key;
    for (const char* signal : {"pedal_pct", "me_nm", "vx_m_s", "omega_rad_s"}) {
      for (const char* key : {"unit", "min", "max", "mean"})
        EXPECT_TRUE(c["signals"][signal].contains(key)) << signal << " " << key;
      for (const char* p : {"p1", "p5", "p25", "p50", "p75", "p95", "p99"})
        EXPECT_TRUE(c["signals"][signal]["percentiles"].contains(p)) << p;
    }
    long long total = 0;
    for (long long n : c["histograms"]["pedal_pct"]["counts"]) total += n;
    EXPECT_EQ(total, c["samples"].get<long long>());
    EXPECT_EQ(c["grid"]["counts"].size(), c["grid"]["pedal_pct"]["bins"].get<std::size_t>());
  }
  EXPECT_NEAR(j["train"]["signals"]["pedal_pct"]["max"].get<double>(), 100.0, 1e-6);  // full pedal range (spec §6.6)
  const auto& cmp = j["comparison"];
  for (const char* key : {"ranges", "unseen_cell_samples", "unseen_cell_fraction", "warnings"})
    EXPECT_TRUE(cmp.contains(key)) << key;
  EXPECT_EQ(CountLines(Stderr(), "warning: "), static_cast<int>(cmp["warnings"].size())) << Stderr();
}

TEST_F(CliNarx, CoverageTextReportShowsHistogramsAndGrid) {
  const auto r = RunCli("narx coverage" + Data());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* text :
       {"p50", "pedal SD histogram", "M_e histogram", "SD-vs-M_e occupancy", "validation vs training range"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  const auto alone = RunCli("narx coverage --train " + Path("train.csv"));
  ASSERT_EQ(alone.status, 0) << alone.out;
  EXPECT_EQ(alone.out.find("validation vs training"), std::string::npos);
}

TEST_F(CliNarx, TrainAndEvalJsonAreTheOnlyStdout) {
  const std::string model = Path("quick.narx");
  const auto r = RunCliStdout(
      "narx train --units 1 --one-step-iterations 1 --free-run-iterations 0 --json --out " + model + Data(),
      Path("stderr.txt"));
  ASSERT_EQ(r.status, 0) << r.out << Stderr();
  const auto j = nlohmann::json::parse(r.out);  // throws on any text around the JSON
  for (const char* key : {"model_file", "units", "parameters", "sample_period_s", "seed", "train", "validation",
                          "linear", "narx", "stages", "training_s", "coverage"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["units"].get<int>(), 1);
  EXPECT_EQ(j["parameters"].get<int>(), 41);
  for (const char* key : {"free_run_fit_pct", "one_step_fit_pct", "validation_fit_pct"})
    EXPECT_TRUE(j["linear"].contains(key)) << key;
  for (const char* set : {"train", "validation", "train_one_step", "validation_one_step"})
    for (const char* key : {"fit_pct", "pearson", "rmse_nm"})
      EXPECT_TRUE(j["narx"][set].contains(key)) << set << " " << key;
  for (const char* stage : {"one_step", "free_run"})
    for (const char* key : {"iterations", "initial_cost", "final_cost", "seconds", "termination"})
      EXPECT_TRUE(j["stages"][stage].contains(key)) << key;
  EXPECT_TRUE(j["coverage"]["warnings"].is_array());
  EXPECT_EQ(j["train"]["samples"].get<int>(), 120001);
  EXPECT_TRUE(fs::exists(model));

  const auto e =
      RunCliStdout("narx eval --json --model " + model + " --data " + Path("validation.csv"), Path("stderr.txt"));
  ASSERT_EQ(e.status, 0) << e.out;
  const auto ej = nlohmann::json::parse(e.out);
  EXPECT_NEAR(ej["free_run"]["fit_pct"].get<double>(), j["narx"]["validation"]["fit_pct"].get<double>(), 1e-9);
  EXPECT_EQ(ej["data"]["samples"].get<int>(), 106801);
}

TEST_F(CliNarx, TrainVerboseExcludesJson) {
  EXPECT_NE(RunCli("narx train --json --verbose --out " + Path("x.narx") + Data()).status, 0);
}

}  // namespace

TEST(CliNarxGenerate, TrainDurationSetsTheRouteLengthAndIsRangeChecked) {
  const fs::path dir = fs::temp_directory_path() / ("velbench_cli_narx_gen_" + std::to_string(::getpid()));
  const auto r = RunCli("narx generate --train-duration 120 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("train       12001 samples (120.0 s at 100 Hz)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("validation  106801 samples"), std::string::npos) << r.out;  // validation unchanged
  std::ifstream in(dir / "train.csv");
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 12001 + 1);  // header + samples
  fs::remove_all(dir);

  const auto bad = RunCli("narx generate --train-duration 10 --out " + dir.string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--train-duration"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(dir / "train.csv"));
}
