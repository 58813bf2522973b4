// SPDX-License-Identifier: Apache-2.0
#pragma once
// The --json summaries of `velbench scenario` (docs/scenarios.md lists the keys): one run, the
// delay sweep of 4.3.5 and the parameter uncertainty of 4.3.6. The CLI prints them (with
// "version"), the Python package returns them as dicts: one builder for both.
//
// Usage:
//   const RunSummary r = scenario::RunScenario(setup, spec, run, &series);
//   std::cout << app::SummaryJsonText(report::ScenarioRunJson(r));
//   const auto draws = scenario::RunDelaySweep(setup, spec, run, 200);
//   report::DelaySweepJson(run, draws, scenario::SummarizeDelaySweep(draws, 200));

#include <nlohmann/json.hpp>
#include <vector>

#include "velbench/scenario/monte_carlo_summary.hpp"
#include "velbench/scenario/scenario_library.hpp"
#include "velbench/scenario/scenario_runner.hpp"

namespace velbench::report {

/// One run of a scenario (`velbench scenario NAME --json` of a single-run scenario, without "csv").
nlohmann::json ScenarioRunJson(const scenario::RunSummary& r);

/// The delay sweep: its summary and per draw T_m, stable and the peak error after the event.
nlohmann::json DelaySweepJson(const scenario::RunOptions& run, const std::vector<scenario::DelayDraw>& draws,
                              const scenario::DelaySweepSummary& s);

/// The parameter-uncertainty study: per group the worst cases (`draws_per_group` as asked for).
nlohmann::json UncertaintyJson(const scenario::RunOptions& run, int draws_per_group,
                               const scenario::UncertaintySummary& s);

}  // namespace velbench::report
