// SPDX-License-Identifier: Apache-2.0
#pragma once
// The --json summaries of `velbench replay` (docs/street-model.md, docs/replay.md, docs/roller.md
// list the keys): the street model, the VEL bench at levels 1-3 and the roller dynamometer. Without
// the verdict: report::JudgeRun adds "valid" and "invalid_reasons", the command the output files.
//
// Usage:
//   const vehicle::StreetSummary s = model.Run(cycle, &series);
//   nlohmann::json j = report::StreetJson(s);
//   report::JudgeRun(j, vehicle::CheckStreetResult(s), {s.interrupted, false, ""});

#include <nlohmann/json.hpp>
#include <string>

#include "velbench/replay/bench_references.hpp"
#include "velbench/replay/vel_replay.hpp"
#include "velbench/roller/roller_dyno.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::report {

/// A drive cycle through the street model (ch. 2).
nlohmann::json StreetJson(const vehicle::StreetSummary& s);

/// A replay on the VEL bench with `controller` (its name) at `step_s`, against the dissertation's
/// targets where it has some; "energy" with the bench energy's balance residual.
nlohmann::json VelReplayJson(const replay::VelReplayResult& r, const std::string& controller, double step_s);

/// The "pedal_log" of a level-1 replay whose pedal came from the CAN log `path` (replay::LoadManeuverInputs).
nlohmann::json PedalLogJson(const std::string& path, const replay::ManeuverInputs& in);

/// A replay on the roller dynamometer run with `opt` (ch. 3).
nlohmann::json RollerSummaryJson(const roller::RollerSummary& s, const roller::RollerOptions& opt);

}  // namespace velbench::report
