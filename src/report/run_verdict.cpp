// SPDX-License-Identifier: Apache-2.0
#include "velbench/report/run_verdict.hpp"

#include <cmath>

#include "velbench/core/exit_codes.hpp"

namespace velbench::report {
namespace {

void CollectNonFinite(const nlohmann::json& j, const std::string& path, std::vector<std::string>& out) {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) out.push_back(path);
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) CollectNonFinite(value, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) CollectNonFinite(j[i], path + "[" + std::to_string(i) + "]", out);
  }
}

}  // namespace

int RunVerdict::exit_code() const {
  if (events.tripped) return core::kExitSafetyTrip;
  if (!valid()) return core::kExitInvalidResult;
  if (events.interrupted) return core::kExitInterrupted;
  return core::kExitOk;
}

std::vector<std::string> NonFiniteFields(const nlohmann::json& j) {
  std::vector<std::string> out;
  CollectNonFinite(j, "", out);
  return out;
}

RunVerdict JudgeRun(nlohmann::json& summary, vehicle::ResultCheck check, const RunEvents& events) {
  const std::vector<std::string> non_finite = NonFiniteFields(summary);
  if (!non_finite.empty()) {
    std::string list;
    for (std::size_t i = 0; i < non_finite.size() && i < 8; ++i) list += (i ? ", " : "") + non_finite[i];
    if (non_finite.size() > 8) list += ", ... (" + std::to_string(non_finite.size()) + " in all)";
    check.Add("summary fields not finite (NaN or inf): " + list);
  }
  RunVerdict v{std::move(check.problems), events};
  summary["valid"] = v.valid();
  summary["invalid_reasons"] = v.invalid_reasons;
  return v;
}

}  // namespace velbench::report
