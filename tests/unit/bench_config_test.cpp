// SPDX-License-Identifier: Apache-2.0
// Bad configuration gets a clear error naming file, line and key.
#include "velbench/loop/bench_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "test_support.hpp"
#include "velbench/io/config_reader.hpp"

using velbench::loop::BenchConfig;
using velbench::loop::LoadBenchConfig;

namespace velbench::io {
namespace {

class BenchConfigTest : public ::testing::Test {
 protected:
  // Writes the default config with one line replaced (or removed with an empty replacement).
  std::string WriteVariant(const std::string& match, const std::string& replacement) {
    std::ifstream in(testing::SourcePath("config/bench/default.yaml"));
    std::string line, text;
    bool found = false;
    while (std::getline(in, line)) {
      if (!found && line.find(match) != std::string::npos) {
        found = true;
        if (!replacement.empty()) text += replacement + "\n";
        continue;
      }
      text += line + "\n";
    }
    EXPECT_TRUE(found) << match;
    path_ = (std::filesystem::temp_directory_path() /
             ("velbench_cfg_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml"))
                .string();
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override {
    if (!path_.empty()) std::filesystem::remove(path_);
  }
  std::string path_;
};

TEST_F(BenchConfigTest, DefaultLoads) {
  const BenchConfig cfg = LoadBenchConfig(testing::SourcePath("config/bench/default.yaml"));
  EXPECT_DOUBLE_EQ(cfg.loop.plant.J_W_kgm2, 0.1243);
  EXPECT_DOUBLE_EQ(cfg.loop.step_s, 1e-4);
  EXPECT_DOUBLE_EQ(cfg.loop.T_m_s, 0.7e-3);
  EXPECT_EQ(cfg.control.source, control::GainSource::kDesign);
  EXPECT_DOUBLE_EQ(cfg.design_plant.J_W_kgm2, 0.1243);
}

TEST_F(BenchConfigTest, NegativeInertiaNamesFileLineAndKey) {
  const std::string path = WriteVariant("J_W_kgm2:", "  J_W_kgm2: -0.1243");
  try {
    LoadBenchConfig(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 9);
    EXPECT_EQ(e.key(), "plant.J_W_kgm2");
    EXPECT_NE(std::string(e.what()).find(path + ":9: plant.J_W_kgm2: must be > 0"), std::string::npos) << e.what();
  }
}

TEST_F(BenchConfigTest, MissingKeyNamesParentLineAndKey) {
  const std::string path = WriteVariant("K_S_nm_per_rad:", "");
  try {
    LoadBenchConfig(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "plant.K_S_nm_per_rad");
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("missing key 'K_S_nm_per_rad'"), std::string::npos) << e.what();
  }
}

TEST_F(BenchConfigTest, UnknownKeyIsRejectedWithItsLine) {
  const std::string path = WriteVariant("K_Ax_nm_per_rad:", "  K_Ax_nm_per_rad: 7700\n  K_Axx_nm_per_rad: 7700");
  try {
    LoadBenchConfig(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "plant.K_Axx_nm_per_rad");
    EXPECT_EQ(e.line(), 20);
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  }
}

TEST_F(BenchConfigTest, WrongTypeAndBadChoiceAreReported) {
  EXPECT_THROW(LoadBenchConfig(WriteVariant("alpha_t_rad_s:", "  alpha_t_rad_s: fast")), ConfigError);
  try {
    LoadBenchConfig(WriteVariant("gains: design", "  gains: magic"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "control.gains");
    EXPECT_NE(std::string(e.what()).find("not one of: design, fixed"), std::string::npos);
  }
}

TEST_F(BenchConfigTest, YamlSyntaxErrorHasLine) {
  const std::string path = WriteVariant("i_g:", "  i_g: [4");
  try {
    LoadBenchConfig(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
}

TEST_F(BenchConfigTest, MissingFileIsReported) {
  EXPECT_THROW(LoadBenchConfig("/nonexistent/bench.yaml"), ConfigError);
}

TEST_F(BenchConfigTest, DesignPlantOverridesOnlyGivenKeys) {
  const BenchConfig cfg = LoadBenchConfig(testing::SourcePath("config/bench/table_jw0464.yaml"));
  EXPECT_DOUBLE_EQ(cfg.loop.plant.J_W_kgm2, 0.464);
  EXPECT_DOUBLE_EQ(cfg.design_plant.J_W_kgm2, 0.1243);
  EXPECT_DOUBLE_EQ(cfg.design_plant.K_S_nm_per_rad, cfg.loop.plant.K_S_nm_per_rad);
  EXPECT_EQ(cfg.control.source, control::GainSource::kFixed);
}

}  // namespace
}  // namespace velbench::io
