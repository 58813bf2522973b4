// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace velbench::app {

struct AnalyzeOptions {
  std::string config;  ///< empty: the default bench
  bool json = false;
  /// Transport dead times added to the measurement path (T_m + S each), e.g. the drives over UDP
  /// (docs/drive-protocol.md): the margins are reported for each.
  std::vector<double> extra_delay_s;
};

/// `velbench analyze`: design and frequency analysis of the configured bench. Returns the exit
/// status: 0 when every controller is stable with the configured delays (and with each extra
/// delay), 3 when one is not.
int RunAnalyze(const AnalyzeOptions& options);
void AddAnalyzeCommand(CLI::App& app, AnalyzeOptions& options);

}  // namespace velbench::app
