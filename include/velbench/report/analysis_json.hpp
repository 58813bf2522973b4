// SPDX-License-Identifier: Apache-2.0
#pragma once
// The --json summary of `velbench analyze` (docs/analyze.md lists the keys): the plant, delays,
// weights, per controller the gains, closed-loop poles, margins (with and without the delays) and
// the largest stable T_m; with extra transport dead times the same per dead time. The CLI prints
// it, the Python package returns it as a dict.
//
// Usage:
//   const report::BenchAnalysisRun run = report::AnalyzeBenchConfig(cfg, {0.0, 100e-6});
//   nlohmann::json j = report::AnalysisJson(cfg, run);   // run.all_stable: exit status

#include <nlohmann/json.hpp>
#include <vector>

#include "velbench/control/bench_analysis.hpp"
#include "velbench/loop/bench_config.hpp"

namespace velbench::report {

/// The whole analysis of `cfg`'s controllers `ctl` (`velbench analyze --json` without "extra_delay").
nlohmann::json AnalysisJson(const loop::BenchConfig& cfg, const control::BenchControllers& ctl,
                            const control::BenchAnalysis& a);

// The loop with a transport dead time S on the measurement path: T_m + S (the drives' process
// image over a fieldbus or UDP, docs/drive-protocol.md). The gains stay the configured ones.
struct ExtraDelayAnalysis {
  double extra_s = 0.0;
  control::BenchAnalysis analysis;
};

/// The "extra_delay" list: per dead time T_m, per controller the margins, stability and T_m margin.
nlohmann::json ExtraDelayJson(const std::vector<ExtraDelayAnalysis>& extra);

/// `velbench analyze`: the controllers of `cfg` designed (a failed design: ConfigError) and their
/// loops analysed with the configured delays and with each extra dead time on T_m.
struct BenchAnalysisRun {
  control::BenchControllers controllers;
  control::BenchAnalysis analysis;
  std::vector<ExtraDelayAnalysis> extra;
  bool all_stable = false;  ///< every controller, with every delay
};
/// Throws std::invalid_argument for an extra delay that is not a finite dead time >= 0 s.
BenchAnalysisRun AnalyzeBenchConfig(const loop::BenchConfig& cfg, const std::vector<double>& extra_delay_s = {});
/// The whole summary of `velbench analyze --json` ("extra_delay" when there are extra delays).
nlohmann::json AnalysisJson(const loop::BenchConfig& cfg, const BenchAnalysisRun& run);

}  // namespace velbench::report
