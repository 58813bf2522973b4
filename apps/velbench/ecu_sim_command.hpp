// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>

#include "velbench/core/stop_token.hpp"

namespace CLI {
class App;
}

namespace velbench::app {

struct EcuSimOptions {
  std::string cycle, log, bus, dbc, vehicle;
  std::string clock = "real";
  double speed = 0.0;  ///< 0: 1 (real clock) or 10 (sim clock)
  double duration_s = 0.0, silence_after_s = 0.0;
  bool quiet = false;
  const core::StopFlag* stop = nullptr;
};

/// `velbench ecu-sim`: the car's CAN frames for velbenchd (apps/velbench/ecu_sim_command.cpp).
int RunEcuSim(const EcuSimOptions& options);
CLI::App* AddEcuSimCommand(CLI::App& app, EcuSimOptions& options);

}  // namespace velbench::app
