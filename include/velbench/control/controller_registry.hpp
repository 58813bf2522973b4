// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench controllers in one table: one row per controller with its key, its CLI/config name,
// a one-line description, its code in the LCM status message, the factory that builds its loops
// for AxleController, and its analysis entry (the speed loop `velbench analyze` analyses).
// Names, parsing, AxleController, the loop analysis and `velbench analyze` all read this table;
// no other code branches on the controller. docs/design-notes.md, "How to add a controller".
//
// Usage:
//   for (const ControllerEntry& e : ControllerRegistry()) std::printf("%s: %s\n", e.name, e.description);
//   const ControllerEntry& lqi_star = FindController(AxleControllerKind::kLqiStar);
//   AxleLoops loops = lqi_star.make(gains, limits, moment, 1e-4);  // what AxleController runs
//   LoopController speed_loop = lqi_star.speed_loop(gains);          // what the analysis takes
//   std::int8_t code = lqi_star.lcm_code;                            // controller_status_t::LQI_STAR

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "velbench/control/bench_controllers.hpp"
#include "velbench/control/controller_kind.hpp"
#include "velbench/control/loop_analysis.hpp"
#include "velbench/control/moment_controller.hpp"
#include "velbench/control/speed_controllers.hpp"

namespace velbench::control {

struct AxleLimits {
  double machine_moment_nm = 2500.0;  ///< loading machines, Table 4.1 nominal
  double drive_moment_nm = 2100.0;    ///< powertrain at the differential output: 210 N·m x ig iD
};

/// What a controller runs on the axle: one speed controller per wheel (0 left, 1 right) and,
/// optionally, the driving-moment loop on the powertrain's moment request (else the powertrain
/// gets the reference drive moment, limited).
struct AxleLoops {
  std::array<std::unique_ptr<SpeedController>, 2> speed;
  std::optional<MomentController> moment;
};

struct ControllerEntry {
  AxleControllerKind kind;
  const char* name;         ///< CLI and configuration name, matched case-insensitively
  const char* alias;        ///< a second accepted name (nullptr: none), e.g. "LQISTAR" for "LQI*"
  const char* description;  ///< one line
  std::int8_t lcm_code;     ///< controller_status_t.controller (lcmtypes/velbench/controller_status_t.lcm)
  /// The loops at loop step `step_s`, from the resolved gains, the actuator limits and the
  /// moment-loop settings.
  AxleLoops (*make)(const BenchControllers& gains, const AxleLimits& limits, const MomentControllerParams& moment,
                    double step_s);
  /// The continuous speed loop of one wheel, for the loop analysis (loop_analysis.hpp).
  LoopController (*speed_loop)(const BenchControllers& gains);
  /// Listed by `velbench analyze`; false when the speed loop is another entry's (LQI*: LQI's).
  bool in_analyze_report;
};

/// Every controller, in the order `velbench analyze` lists them.
std::span<const ControllerEntry> ControllerRegistry();
/// The row of `kind`; throws std::logic_error for a kind without one.
const ControllerEntry& FindController(AxleControllerKind kind);
/// The row whose name or alias is `name` (case-insensitive); nullptr if none.
const ControllerEntry* FindControllerByName(const std::string& name);
/// The names in registry order: {"PI", "LQ", "LQI", "LQI*"} (e.g. a configuration key's choices).
std::vector<std::string> ControllerNames();
/// The names for a message: "PI, LQ, LQI or LQI*".
std::string ControllerNameList();

}  // namespace velbench::control
