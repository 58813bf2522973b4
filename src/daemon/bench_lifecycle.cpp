// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/bench_lifecycle.hpp"

#include <array>
#include <cctype>
#include <cstddef>

namespace velbench::daemon {
namespace {

constexpr std::array<const char*, 6> kCommandNames = {"STATUS", "START", "STOP", "ESTOP", "RESET", "SHUTDOWN"};

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

CommandVerdict Reject(const char* reason) { return {false, reason}; }

}  // namespace

const char* ToString(Lifecycle state) {
  switch (state) {
    case Lifecycle::kUnconfigured:
      return "UNCONFIGURED";
    case Lifecycle::kInactive:
      return "INACTIVE";
    case Lifecycle::kActive:
      return "ACTIVE";
    case Lifecycle::kFault:
      return "FAULT";
    case Lifecycle::kEstop:
      return "ESTOP";
  }
  return "?";
}

const char* ToString(OperatorCommand command) {
  const auto i = static_cast<std::size_t>(command);
  return i < kCommandNames.size() ? kCommandNames[i] : "?";
}

std::optional<OperatorCommand> OperatorCommandFromCode(int code) {
  if (code < 0 || code >= static_cast<int>(kCommandNames.size())) return std::nullopt;
  return static_cast<OperatorCommand>(code);
}

std::optional<OperatorCommand> OperatorCommandFromName(std::string_view name) {
  for (std::size_t i = 0; i < kCommandNames.size(); ++i) {
    if (EqualsIgnoringCase(name, kCommandNames[i])) return static_cast<OperatorCommand>(i);
  }
  return std::nullopt;
}

CommandVerdict Admit(Lifecycle state, OperatorCommand command) {
  const bool active = state == Lifecycle::kActive;
  switch (command) {
    case OperatorCommand::kStatus:
      return {true, "status"};
    case OperatorCommand::kEstop:
      return {true, "E-stop: machines ramp to zero, then FAULT"};
    case OperatorCommand::kStart:
      if (state == Lifecycle::kInactive) return {true, "maneuver started"};
      if (active) return Reject("START while ACTIVE: STOP the running maneuver first");
      if (state == Lifecycle::kFault) return Reject("START while in FAULT: RESET first");
      if (state == Lifecycle::kEstop) return Reject("START during E-stop: wait for FAULT, then RESET");
      return Reject("START while UNCONFIGURED");
    case OperatorCommand::kStop:
      if (active) return {true, "stopping: machines ramp to zero, then INACTIVE"};
      return Reject("STOP while not ACTIVE: no maneuver runs");
    case OperatorCommand::kReset:
      if (state == Lifecycle::kFault) return {true, "fault cleared: INACTIVE"};
      if (state == Lifecycle::kEstop) return Reject("RESET during E-stop: wait until the machines are at zero (FAULT)");
      return Reject("RESET while not in FAULT");
    case OperatorCommand::kShutdown:
      if (active) return Reject("SHUTDOWN while ACTIVE: STOP first");
      if (state == Lifecycle::kEstop) return Reject("SHUTDOWN during E-stop: wait for FAULT");
      return {true, "shutting down"};
  }
  return Reject("unknown command");
}

}  // namespace velbench::daemon
