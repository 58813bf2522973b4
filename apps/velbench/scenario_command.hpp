// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdint>
#include <string>

#include "velbench/core/exit_codes.hpp"
#include "velbench/core/stop_token.hpp"

namespace CLI {
class App;
}

namespace velbench::app {

struct ScenarioCommandOptions {
  std::string name;
  std::string controller = "LQI*";
  std::uint64_t seed = 1;
  std::string csv;
  std::string config;
  bool json = false;
  bool list = false;
  double rate_hz = 1000.0;
  int draws = 0;                         ///< Monte Carlo draws (0: the scenario's default)
  bool quiet = false;                    ///< no progress bar
  const core::StopFlag* stop = nullptr;  ///< SIGINT/SIGTERM
};

/// Exit status of a run stopped by SIGINT/SIGTERM (its output and summary are complete).
inline constexpr int kExitInterrupted = core::kExitInterrupted;

/// `velbench scenario`: runs a named scenario of ch. 4.3.4-4.3.7 and prints its summary.
int RunScenarioCommand(const ScenarioCommandOptions& options);
CLI::App* AddScenarioCommand(CLI::App& app, ScenarioCommandOptions& options);

}  // namespace velbench::app
