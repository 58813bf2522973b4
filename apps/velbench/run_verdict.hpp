// SPDX-License-Identifier: Apache-2.0
#pragma once
// The verdict on a finished run (report/run_verdict.hpp: JudgeRun) as velbench prints it.
//
// Usage:
//   const RunVerdict verdict = JudgeRun(summary, vehicle::CheckStreetResult(s), RunEvents{s.interrupted, false, ""});
//   ... print the summary (text or JSON) ...
//   PrintVerdict(verdict);
//   return verdict.exit_code();

#include "velbench/report/run_verdict.hpp"

namespace velbench::app {

using report::JudgeRun;
using report::RunEvents;
using report::RunVerdict;

/// "velbench: RESULTS INVALID: ..." and "velbench: SAFETY TRIP: ..." on stderr; nothing when valid.
void PrintVerdict(const RunVerdict& verdict);

}  // namespace velbench::app
