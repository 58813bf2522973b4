// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench daemon's lifecycle (in the manner of ros2 managed nodes; docs/daemon.md "Lifecycle")
// and the rule which operator command each state accepts. Pure logic: daemon/bench_server.hpp
// applies it every period; tests and the docs table come from here.
//
//   UNCONFIGURED --configured, hardware connected--> INACTIVE (machines torque-free)
//   INACTIVE --START--> ACTIVE (a maneuver's closed loop) --its end, STOP--> INACTIVE
//   ACTIVE --trip, CAN watchdog, hardware fault--> FAULT (latched) --RESET--> INACTIVE
//   any state --ESTOP--> ESTOP (the safe-state ramp at once) --machines at zero--> FAULT
//
// Usage:
//   const CommandVerdict v = Admit(Lifecycle::kActive, OperatorCommand::kStart);
//   v.accepted == false, v.reason == "START while ACTIVE: STOP the running maneuver first"

#include <cstdint>
#include <optional>
#include <string_view>

namespace velbench::daemon {

/// The values are bench_status_t's lifecycle constants.
enum class Lifecycle : std::int8_t { kUnconfigured = 0, kInactive = 1, kActive = 2, kFault = 3, kEstop = 4 };
/// "UNCONFIGURED", "INACTIVE", "ACTIVE", "FAULT", "ESTOP".
const char* ToString(Lifecycle state);

/// The values are bench_command_t's command constants.
enum class OperatorCommand : std::int8_t { kStatus = 0, kStart = 1, kStop = 2, kEstop = 3, kReset = 4, kShutdown = 5 };
/// "STATUS", "START", ... "SHUTDOWN".
const char* ToString(OperatorCommand command);
/// The command of a bench_command_t code; nullopt for an unknown code (a malformed command).
std::optional<OperatorCommand> OperatorCommandFromCode(int code);
/// The command of its name, case-insensitive ("start", "ESTOP"); nullopt if none.
std::optional<OperatorCommand> OperatorCommandFromName(std::string_view name);

struct CommandVerdict {
  bool accepted = false;
  const char* reason = "";  ///< a static text: why rejected, or what is done
};

/// Whether `state` accepts `command`. STATUS and ESTOP always; START only in INACTIVE; STOP only in
/// ACTIVE; RESET only in FAULT; SHUTDOWN in any state but ACTIVE and ESTOP.
CommandVerdict Admit(Lifecycle state, OperatorCommand command);

}  // namespace velbench::daemon
