// SPDX-License-Identifier: Apache-2.0
#pragma once
// The named scenarios of ch. 4.3.4-4.3.7 (spec ch4b §5-§7). Values the dissertation does not give
// (acceleration shape, S2 timings, left/right speeds, Monte Carlo spreads) are chosen here and
// listed in docs/scenarios.md.
//
// Usage:
//   PreparedScenario p = PrepareScenario("torque-inversion", loop::LoadBenchConfig(path));
//   RunOptions run; run.record_every = RecordEvery(1000.0, p.setup.step_s);
//   switch (p.entry->kind) { case ScenarioKind::kSingleRun: RunScenario(p.setup, p.spec, run); ... }

#include <functional>
#include <string>
#include <vector>

#include "velbench/loop/bench_config.hpp"
#include "velbench/scenario/scenario_runner.hpp"

namespace velbench::scenario {

enum class ScenarioKind { kSingleRun, kDelaySweep, kParameterUncertainty };

struct ScenarioEntry {
  std::string name;
  std::string description;
  ScenarioKind kind = ScenarioKind::kSingleRun;
  std::function<ScenarioSpec()> make;                       ///< references and events
  std::function<void(loop::BenchSetup&)> adjust = nullptr;  ///< changes to the bench (may be empty)
};

const std::vector<ScenarioEntry>& ScenarioLibrary();
const ScenarioEntry* FindScenario(const std::string& name);  ///< nullptr if unknown

/// A named scenario ready to run: its entry (kind), the bench with the entry's changes, its spec.
struct PreparedScenario {
  const ScenarioEntry* entry = nullptr;  ///< never nullptr once prepared
  loop::BenchSetup setup;
  ScenarioSpec spec;
};

/// The bench of `cfg` with the scenario's adjustments and its references and events (what
/// `velbench scenario NAME`, velbench.run_scenario and a sweep's scenario points run).
/// Throws std::invalid_argument "unknown scenario 'NAME' (one of: ...)" for a name not in the library.
PreparedScenario PrepareScenario(const std::string& name, const loop::BenchConfig& cfg);

/// RunOptions::record_every for a series sampled at `rate_hz` (> 0) on a loop of step `step_s`:
/// the nearest whole number of steps, at least 1.
int RecordEvery(double rate_hz, double step_s);

/// S1 (4.3.4): 0 -> 104.7 rad/s between 0.5 and 0.9 s (raised-cosine acceleration), powertrain
/// moment +500 N·m per side (M_drive = +1000 N·m), inverted to -500 N·m per side at t = 4 s.
ScenarioSpec TorqueInversion();

/// Ideal loop for comparison: no dead times, drive lag removed (G_Delta = 1).
void MakeDelaysIdeal(loop::BenchSetup& setup);

/// Scales J_Pt2W (through J_Ax, J_D, J_E, J_g) and K_Ax of the simulated plant on both sides.
void ScalePlant(loop::BenchSetup& setup, double J_Pt2W_scale, double K_Ax_scale);

// --- Monte Carlo -----------------------------------------------------------------------------

/// Draws when none are asked for (`velbench scenario --draws`, velbench.run_scenario(draws=)):
/// the delay sweep's draws and the parameter uncertainty's draws per group.
constexpr int kDefaultDelayDraws = 200;
constexpr int kDefaultUncertaintyDrawsPerGroup = 50;

struct DelayDraw {
  double T_m_s = 0.0;
  RunSummary run;
};

/// T_m uniform in [T_m_min, T_m_max] (4.3.5: 0.5-5 ms), `draws` runs of `base`; T_d unchanged.
std::vector<DelayDraw> RunDelaySweep(const loop::BenchSetup& setup, const ScenarioSpec& base, const RunOptions& options,
                                     int draws, double T_m_min_s = 0.5e-3, double T_m_max_s = 5e-3);

struct UncertaintyDraw {
  std::string group;  ///< "nominal", "J_Pt2W", "K_Ax" or "paired"
  double J_Pt2W_scale = 1.0, K_Ax_scale = 1.0;
  RunSummary run;
  bool over_rating = false;  ///< |M_M| exceeded the machine rating (limits.machine_moment_nm)
};

/// The nominal run, then `draws_per_group` runs each with J_Pt2W alone, K_Ax alone and both
/// scaled by factors uniform in [1 - spread, 1 + spread] (the controllers keep the nominal model).
/// Like the dissertation's study, the loops run without moment limits (a saturating ramp would
/// measure the limit, not the controller); runs that need more than the machine rating are
/// flagged `over_rating` instead (spec ch4b §12.16).
std::vector<UncertaintyDraw> RunParameterUncertainty(const loop::BenchSetup& setup, const ScenarioSpec& base,
                                                     const RunOptions& options, int draws_per_group,
                                                     double spread = 0.5);

}  // namespace velbench::scenario
