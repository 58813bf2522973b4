// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>

#include "velbench/core/stop_token.hpp"

namespace CLI {
class App;
}

namespace velbench::app {

struct DriveSimOptions {
  std::string listen = "127.0.0.1:6002";  ///< where the drives receive the command frames
  std::string peer = "127.0.0.1:6001";    ///< the controller (velbenchd's drive backend)
  std::string bench;                      ///< bench configuration; empty: the default bench
  double watchdog_s = 0.02;
  double duration_s = 0.0;  ///< 0: until SIGINT/SIGTERM
  bool json = false;
  const core::StopFlag* stop = nullptr;
};

/// `velbench drive-sim`: the simulated loading-machine drives behind the UDP process image
/// (apps/velbench/drive_sim_command.cpp, docs/drive-protocol.md).
int RunDriveSim(const DriveSimOptions& options);
CLI::App* AddDriveSimCommand(CLI::App& app, DriveSimOptions& options);

}  // namespace velbench::app
