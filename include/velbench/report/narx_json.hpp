// SPDX-License-Identifier: Apache-2.0
#pragma once
// The --json summary of `velbench narx eval` and its pieces (docs/narx.md): fit (eq. 5.6),
// Pearson and RMSE of a model's free-run and one-step predictions on a data file.
//
// Usage:
//   const auto free_run = narx::SimulateFreeRun(m, d), one_step = narx::SimulateOneStep(m, d);
//   report::NarxEvalJson(model_file, d, narx::Metrics(d.me_nm, free_run), narx::Metrics(d.me_nm, one_step));

#include <nlohmann/json.hpp>
#include <string>

#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/narx/narx_training.hpp"

namespace velbench::report {

/// fit_pct, pearson, rmse_nm (null where not finite).
nlohmann::json NarxMetricsJson(const narx::NarxMetrics& m);
/// file, samples, duration_s of a data record.
nlohmann::json NarxDataJson(const narx::NarxData& d);
/// model_file, data, free_run, one_step (the command adds "predictions_file").
nlohmann::json NarxEvalJson(const std::string& model_file, const narx::NarxData& d, const narx::NarxMetrics& free_run,
                            const narx::NarxMetrics& one_step);

}  // namespace velbench::report
