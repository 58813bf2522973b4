// SPDX-License-Identifier: Apache-2.0
// NARX identification on the synthetic control unit (spec ch5 §11 B2, B3, B5; issue 7 item 4):
// the whole workflow of Fig 5.22/5.23 on 20 min of route data and an Artemis-like validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/narx/narx_training.hpp"

namespace velbench::narx {
namespace {

TEST(NarxTraining, B2_B3_B5_SyntheticControlUnit) {
  const NarxData train = GenerateNarxData(NarxDataOptions::Training(1));
  const NarxData validation = GenerateNarxData(NarxDataOptions::Validation(1));
  NarxTrainingSummary s;
  const NarxModel m = TrainNarx(train, NarxTrainingOptions{}, &s);
  const NarxMetrics tr = EvaluateFreeRun(m, train), va = EvaluateFreeRun(m, validation);
  const double linear_fit = s.linear_free_run_fit_pct;
  std::printf("%s", s.Report().c_str());
  std::printf(
      "  free run: train fit %.2f %% (rho %.6f, RMSE %.3f N*m), validation fit %.2f %% (rho %.6f, RMSE %.3f N*m)\n",
      tr.fit_pct, tr.pearson, tr.rmse_nm, va.fit_pct, va.pearson, va.rmse_nm);
  RecordProperty("linear_fit_pct", std::to_string(linear_fit));
  RecordProperty("train_fit_pct", std::to_string(tr.fit_pct));
  RecordProperty("validation_fit_pct", std::to_string(va.fit_pct));

  // B2 (paper §6.9: linear 57 % vs NARX 98.25 %): the nonlinearity is needed.
  EXPECT_GE(tr.fit_pct - linear_fit, 20.0);
  // B3: free-run fit >= 95 % on both (paper 98.25 / 98.03 %).
  EXPECT_GE(tr.fit_pct, 95.0);
  EXPECT_GE(va.fit_pct, 95.0);
  EXPECT_DOUBLE_EQ(tr.fit_pct, s.free_run_fit_pct);

  // B5: the exported model re-simulates bit for bit.
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_narx_b5_" + std::to_string(::getpid()) + ".narx")).string();
  SaveNarxModel(m, path);
  const NarxModel back = LoadNarxModel(path);
  std::filesystem::remove(path);
  const auto a = SimulateFreeRun(m, validation), b = SimulateFreeRun(back, validation);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

}  // namespace
}  // namespace velbench::narx
