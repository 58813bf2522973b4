// SPDX-License-Identifier: Apache-2.0
#pragma once
// `velbench narx`: the NARX pedal-to-torque model of ch. 5.3 (docs in the header of
// include/velbench/narx/narx_training.hpp).
//
//   velbench narx generate --out DIR [--seed N] [--train-duration S]
//                                                          train.csv (route, default 20 min, 0-100 % pedal)
//                                                          and validation.csv (motorway, pedal <= 77 %)
//   velbench narx coverage --train FILE [--validation FILE] [--json]
//                                                          ranges, histograms, SD-vs-M_e grid (Fig. 5.21);
//                                                          warnings (also on stderr) where the
//                                                          validation leaves the training range
//   velbench narx train --train FILE --validation FILE --out MODEL [--units 10] [--seed N] [--json]
//   velbench narx eval --model MODEL --data FILE [--out PRED.csv] [--json]
// --json: one JSON object on stdout and nothing else there (keys: docs/identification.md).
// Exit codes: 0 ok, 2 bad input file (message "file:line: problem"), 1 other errors.
#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace velbench::app {

struct NarxCommandOptions {
  std::string action;      ///< "generate", "train", "eval" or "coverage" (set by the parser)
  std::string out;         ///< generate: directory; train: model file; eval: predictions CSV
  std::uint64_t seed = 1;  ///< generate: data seed; train: initial-weight seed
  std::string train, validation, model, data;
  int units = 10;
  int one_step_iterations = 20, free_run_iterations = 100;
  double window_s = 5.0;
  double train_duration_s = 1200.0;  ///< generate: length of the training route
  bool verbose = false;
  bool json = false;
};

CLI::App* AddNarxCommand(CLI::App& app, NarxCommandOptions& options);
/// Runs the narx subcommand chosen on the command line (options.action).
int RunNarxCommand(const NarxCommandOptions& options);

}  // namespace velbench::app
