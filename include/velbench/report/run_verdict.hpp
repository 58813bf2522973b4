// SPDX-License-Identifier: Apache-2.0
#pragma once
// The verdict on a finished run, shared by every command that prints figures: whether its
// results are valid (vehicle/result_checks.hpp, plus every number of the summary finite), whether
// the bench tripped or the run was interrupted, and so its exit code (core/exit_codes.hpp).
//
// Usage:
//   nlohmann::json summary = Json(result);
//   const RunVerdict verdict = JudgeRun(summary, vehicle::CheckStreetResult(s), RunEvents{s.interrupted, false, ""});
//   ... print the summary (text or JSON) ...
//   app::PrintVerdict(verdict);            // velbench: loud lines on stderr
//   return verdict.exit_code();

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "velbench/vehicle/result_checks.hpp"

namespace velbench::report {

struct RunEvents {
  bool interrupted = false;
  bool tripped = false;
  std::string trip_reason;
};

struct RunVerdict {
  std::vector<std::string> invalid_reasons;
  RunEvents events;
  bool valid() const { return invalid_reasons.empty(); }
  /// 4 safety trip, else 3 results invalid, else 130 interrupted, else 0.
  int exit_code() const;
};

/// The dotted paths of the numbers in `j` that are NaN or infinite (JSON would print them as null).
std::vector<std::string> NonFiniteFields(const nlohmann::json& j);

/// Judges the run and adds "valid" and "invalid_reasons" to `summary` (a non-finite summary field
/// is a reason too).
RunVerdict JudgeRun(nlohmann::json& summary, vehicle::ResultCheck check, const RunEvents& events);

}  // namespace velbench::report
