// SPDX-License-Identifier: Apache-2.0
#pragma once
// `velbench sweep`: parameter sweeps on Dask distributed (docs/sweeps.md). A thin entry: it
// replaces itself with `python3 -m velbench.sweep` and the remaining arguments (the runner is
// the Python package; $VELBENCH_PYTHON names another interpreter).
//
//   velbench sweep config/sweeps/delay_boundary.yaml [--scheduler tcp://HOST:PORT] [--out DIR]
//                  [--workers N] [--metric M]
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace velbench::app {

struct SweepCommandOptions {
  std::vector<std::string> args;  ///< everything after `sweep`, passed on as given
};

CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& options);
/// Does not return when the package is found; otherwise prints why and returns kExitError.
int RunSweepCommand(const SweepCommandOptions& options);

}  // namespace velbench::app
