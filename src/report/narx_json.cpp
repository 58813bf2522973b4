// SPDX-License-Identifier: Apache-2.0
#include "velbench/report/narx_json.hpp"

#include "velbench/report/json_format.hpp"

namespace velbench::report {

nlohmann::json NarxMetricsJson(const narx::NarxMetrics& m) {
  return {
      {"fit_pct", FiniteOrNull(m.fit_pct)}, {"pearson", FiniteOrNull(m.pearson)}, {"rmse_nm", FiniteOrNull(m.rmse_nm)}};
}

nlohmann::json NarxDataJson(const narx::NarxData& d) {
  return {{"file", d.name}, {"samples", d.size()}, {"duration_s", static_cast<double>(d.size()) * d.sample_period_s}};
}

nlohmann::json NarxEvalJson(const std::string& model_file, const narx::NarxData& d, const narx::NarxMetrics& free_run,
                            const narx::NarxMetrics& one_step) {
  return {{"model_file", model_file},
          {"data", NarxDataJson(d)},
          {"free_run", NarxMetricsJson(free_run)},
          {"one_step", NarxMetricsJson(one_step)}};
}

}  // namespace velbench::report
