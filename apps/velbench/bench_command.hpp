// SPDX-License-Identifier: Apache-2.0
#pragma once
// `velbench bench`: operator commands to a running velbenchd over LCM (issue 16; docs/daemon.md
// "Operator commands"; daemon::OperatorClient does the work).
//
//   velbench bench status [--json]
//   velbench bench start --maneuver NAME|FILE [--controller PI|LQ|LQI|LQI*] [--log FILE] [--duration S]
//   velbench bench stop | estop | reset | shutdown
//   common: --lcm-url URL, --channel-prefix P, --timeout S (default 2), --json
//
// Exit status (docs/exit-codes.md): 0 accepted; 5 rejected (the daemon's reason is printed);
// 6 no velbenchd answered within the timeout; 2 a bad flag, an unknown controller, a bad LCM URL.
#include <string>

namespace CLI {
class App;
}

namespace velbench::app {

struct BenchCommandOptions {
  std::string action;  ///< status | start | stop | estop | reset | shutdown (set by the subcommand)
  std::string lcm_url, channel_prefix;
  double timeout_s = 2.0;
  bool json = false;
  std::string maneuver, controller, log;  ///< start
  double duration_s = 0.0;                ///< start: > 0 ends the maneuver after this time
};

int RunBenchCommand(const BenchCommandOptions& options);
CLI::App* AddBenchCommand(CLI::App& app, BenchCommandOptions& options);

}  // namespace velbench::app
