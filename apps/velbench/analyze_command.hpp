// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace velbench::app {

struct AnalyzeOptions {
  std::string config;  ///< empty: the default bench
  bool json = false;
};

/// `velbench analyze`: design and frequency analysis of the configured bench. Returns the exit
/// status: 0 when every controller is stable with the configured delays, 3 when one is not.
int RunAnalyze(const AnalyzeOptions& options);
void AddAnalyzeCommand(CLI::App& app, AnalyzeOptions& options);

}  // namespace velbench::app
