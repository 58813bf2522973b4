// SPDX-License-Identifier: Apache-2.0
#include "velbench/scenario_command.hpp"

#include "velbench/control/controller_registry.hpp"
#include "velbench/core/exit_codes.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "velbench/loop/bench_config.hpp"
#include "velbench/io/csv_writer.hpp"
#include "velbench/report/scenario_json.hpp"
#include "velbench/scenario/monte_carlo_summary.hpp"
#include "velbench/scenario/scenario_library.hpp"
#include "velbench/terminal_progress.hpp"
#include "velbench/app/summary_json.hpp"

namespace velbench::app {
namespace {

using scenario::RunSummary;

void PrintSummary(const RunSummary& r) {
  std::printf("scenario %s, controller %s, seed %llu: %lld steps (%.1f s simulated) in %.3f s wall\n",
              r.scenario.c_str(), control::ToString(r.controller), static_cast<unsigned long long>(r.seed),
              static_cast<long long>(r.steps), r.duration_s, r.wall_s);
  std::printf("  speed error w_M - w_ref     peak %.3f rad/s, after event %.3f rad/s, RMS %.4f rad/s\n",
              r.peak_error_rad_s, r.peak_error_after_event_rad_s, r.rms_error_rad_s);
  std::printf("  steady offset               before event %+.4f rad/s, at end %+.4f rad/s\n",
              r.offset_before_event_rad_s, r.offset_end_rad_s);
  if (r.recovery_time_s >= 0.0)
    std::printf("  recovery after event        %.3f s (|e - e_end| < 0.1 rad/s)\n", r.recovery_time_s);
  std::printf("  controller effort           max |M_M| %.1f N·m, RMS %.1f N·m, max |u| %.1f N·m%s\n",
              r.max_machine_moment_nm, r.rms_machine_moment_nm, r.max_command_nm, r.saturated ? " (SATURATED)" : "");
  std::printf("  moment fluctuation at end   std(M_M) %.2f N·m; drive-moment error %.3f N·m\n",
              r.machine_moment_std_end_nm, r.drive_moment_error_end_nm);
  if (r.interrupted)
    std::printf("  INTERRUPTED                 after %.3f s simulated; metrics cover that part\n", r.duration_s);
  std::printf("  result                      %s%s\n", r.stable ? "stable" : "UNSTABLE",
              r.tripped ? (std::string(", safety trip (") + bench::ToString(r.trip_reason) + ") at " +
                           std::to_string(r.trip_time_s) + " s")
                              .c_str()
                        : "");
}

int RunSingle(const loop::BenchSetup& setup, const scenario::ScenarioSpec& spec, const ScenarioCommandOptions& o,
              const scenario::RunOptions& run) {
  scenario::TimeSeries series;
  const RunSummary r = scenario::RunScenario(setup, spec, run, o.csv.empty() ? nullptr : &series);
  if (!o.csv.empty()) io::WriteTimeSeriesCsv(o.csv, series);
  if (o.json) {
    nlohmann::json j = report::ScenarioRunJson(r);
    if (!o.csv.empty()) j["csv"] = o.csv;
    std::cout << SummaryJsonText(j) << "\n";
  } else {
    PrintSummary(r);
    if (!o.csv.empty()) std::printf("  time series                 %s (%zu rows)\n", o.csv.c_str(), series.rows());
  }
  if (r.tripped) return core::kExitSafetyTrip;  // the summary says why and when
  return r.interrupted ? kExitInterrupted : 0;
}

void WriteDelaySweepCsv(const std::string& path, const std::vector<scenario::DelayDraw>& result) {
  io::CsvWriter csv(path, {"draw", "T_m_s", "stable", "peak_error_after_event_rad_s", "recovery_time_s",
                           "oscillation_early_rad_s", "oscillation_late_rad_s", "tripped"});
  for (std::size_t i = 0; i < result.size(); ++i) {
    const auto& r = result[i].run;
    const double row[] = {static_cast<double>(i),         result[i].T_m_s,      r.stable ? 1.0 : 0.0,
                          r.peak_error_after_event_rad_s, r.recovery_time_s,    r.oscillation_early_rad_s,
                          r.oscillation_late_rad_s,       r.tripped ? 1.0 : 0.0};
    csv.Row(row, 8);
  }
  csv.Commit();
}

int RunDelaySweep(const loop::BenchSetup& setup, const scenario::ScenarioSpec& spec, const ScenarioCommandOptions& o,
                  const scenario::RunOptions& run, TerminalProgress& progress) {
  const int requested_draws = o.draws > 0 ? o.draws : scenario::kDefaultDelayDraws;
  const auto result = scenario::RunDelaySweep(setup, spec, run, requested_draws);
  progress.Done();
  const scenario::DelaySweepSummary s = scenario::SummarizeDelaySweep(result, requested_draws);
  if (!o.csv.empty()) WriteDelaySweepCsv(o.csv, result);
  if (o.json) {
    std::cout << SummaryJsonText(report::DelaySweepJson(run, result, s)) << "\n";
  } else {
    std::printf("delay sweep (S1 per draw), controller %s, seed %llu: %d draws of T_m in 0.5-5 ms, %.2f s wall\n",
                control::ToString(run.controller), static_cast<unsigned long long>(run.seed), s.draws, s.wall_s);
    std::printf("  stable draws                %d of %d\n", s.stable_draws, s.draws);
    std::printf("  largest stable T_m          %.3f ms\n", s.largest_stable_Tm_s * 1e3);
    if (std::isfinite(s.smallest_unstable_Tm_s))
      std::printf("  smallest unstable T_m       %.3f ms\n", s.smallest_unstable_Tm_s * 1e3);
    else
      std::printf("  smallest unstable T_m       none (stable over the whole range)\n");
    if (s.interrupted) std::printf("  INTERRUPTED                 %d of %d draws done\n", s.draws, requested_draws);
  }
  return s.interrupted ? kExitInterrupted : 0;
}

void WriteUncertaintyCsv(const std::string& path, const std::vector<scenario::UncertaintyDraw>& result) {
  io::CsvWriter csv(path, {"group", "J_Pt2W_scale", "K_Ax_scale", "stable", "peak_error_after_event_rad_s",
                           "recovery_time_s", "rms_error_after_event_rad_s", "max_machine_moment_nm", "over_rating"});
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  for (const auto& d : result) {
    csv.TextRow({d.group, num(d.J_Pt2W_scale), num(d.K_Ax_scale), d.run.stable ? "1" : "0",
                 num(d.run.peak_error_after_event_rad_s), num(d.run.recovery_time_s),
                 num(d.run.rms_error_after_event_rad_s), num(d.run.max_machine_moment_nm), d.over_rating ? "1" : "0"});
  }
  csv.Commit();
}

void PrintUncertainty(const scenario::UncertaintySummary& s, const scenario::RunOptions& run, int draws,
                      double machine_rating_nm) {
  std::printf("parameter uncertainty (S1 per draw), controller %s, seed %llu: factors 0.5-1.5, %d draws per group\n",
              control::ToString(run.controller), static_cast<unsigned long long>(run.seed), draws);
  std::printf("  %-8s %5s %7s %11s %12s %12s %13s %10s\n", "group", "runs", "stable", "over rating", "peak e rad/s",
              "recovery s", "RMS e rad/s", "max M_M");
  for (const auto& g : s.groups) {
    std::printf("  %-8s %5d %7d %11d %12.3f %12.3f %13.4f %10.1f\n", g.group.c_str(), g.runs, g.stable, g.over_rating,
                g.worst_peak_error_after_event_rad_s, g.worst_recovery_time_s, g.worst_rms_error_after_event_rad_s,
                g.max_machine_moment_nm);
  }
  std::printf(
      "  (worst case over each group's draws; no moment limits in this study, runs above the\n"
      "   %.0f N·m machine rating are counted as over rating)\n",
      machine_rating_nm);
  if (s.interrupted) std::printf("  INTERRUPTED                 %d of %d runs done\n", s.runs, s.expected_runs);
}

int RunUncertainty(const loop::BenchSetup& setup, const scenario::ScenarioSpec& spec, const ScenarioCommandOptions& o,
                   const scenario::RunOptions& run, TerminalProgress& progress) {
  const int draws = o.draws > 0 ? o.draws : scenario::kDefaultUncertaintyDrawsPerGroup;
  const auto result = scenario::RunParameterUncertainty(setup, spec, run, draws);
  progress.Done();
  if (!o.csv.empty()) WriteUncertaintyCsv(o.csv, result);
  const scenario::UncertaintySummary s = scenario::SummarizeParameterUncertainty(result, draws);
  if (o.json) {
    std::cout << SummaryJsonText(report::UncertaintyJson(run, draws, s)) << "\n";
  } else {
    PrintUncertainty(s, run, draws, setup.limits.machine_moment_nm);
  }
  return s.interrupted ? kExitInterrupted : 0;
}

}  // namespace

int RunScenarioCommand(const ScenarioCommandOptions& o) {
  if (o.list) {
    for (const auto& e : scenario::ScenarioLibrary()) std::printf("%-24s %s\n", e.name.c_str(), e.description.c_str());
    return 0;
  }
  if (o.name.empty()) throw std::invalid_argument("scenario: give a scenario name (velbench scenario --list)");
  const scenario::PreparedScenario prepared = scenario::PrepareScenario(
      o.name, loop::LoadBenchConfig(o.config.empty() ? loop::DefaultBenchConfigPath() : o.config));
  const scenario::ScenarioKind kind = prepared.entry->kind;
  const loop::BenchSetup& setup = prepared.setup;
  const scenario::ScenarioSpec& spec = prepared.spec;
  scenario::RunOptions run;
  run.controller = control::ParseAxleControllerKind(o.controller);
  run.seed = o.seed;
  run.stop = o.stop;
  TerminalProgress progress("scenario " + o.name, o.quiet);
  if (kind != scenario::ScenarioKind::kSingleRun) run.progress = &progress;
  if (!(o.rate_hz > 0.0)) throw std::invalid_argument("--rate must be > 0");
  run.record_every = scenario::RecordEvery(o.rate_hz, setup.step_s);
  switch (kind) {
    case scenario::ScenarioKind::kSingleRun:
      return RunSingle(setup, spec, o, run);
    case scenario::ScenarioKind::kDelaySweep:
      return RunDelaySweep(setup, spec, o, run, progress);
    case scenario::ScenarioKind::kParameterUncertainty:
      return RunUncertainty(setup, spec, o, run, progress);
  }
  return 0;
}

CLI::App* AddScenarioCommand(CLI::App& app, ScenarioCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand("scenario", "Run a scenario of ch. 4.3.4-4.3.7 on the simulated two-wheel bench");
  cmd->add_option("name", o.name, "scenario name (see --list)");
  cmd->add_flag("--list", o.list, "list the scenarios");
  cmd->add_option("--controller", o.controller, control::ControllerNameList() + " (default LQI*)");
  cmd->add_option("--seed", o.seed, "random seed (noise, Monte Carlo draws)");
  cmd->add_option("--csv", o.csv, "write the time series (Monte Carlo: one row per draw)");
  cmd->add_option("--rate", o.rate_hz, "CSV sample rate in Hz (default 1000)");
  cmd->add_option("--draws", o.draws, "Monte Carlo draws (delay-sweep 200, param-uncertainty 50 per group)");
  cmd->add_option("--config", o.config, "bench configuration (default: config/bench/default.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", o.json, "print the summary as JSON (keys: docs/scenarios.md)");
  cmd->add_flag("--quiet", o.quiet, "no progress bar on stderr");
  return cmd;
}

}  // namespace velbench::app
