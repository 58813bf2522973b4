// SPDX-License-Identifier: Apache-2.0
// `velbench replay --bench vel`: a drive cycle (level 2) or a maneuver file (level 1) on the
// simulated VEL bench; summary table, JSON, CSV, LCM log and HTML report.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "velbench/loop/bench_config.hpp"
#include "velbench/io/config_path.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/csv_writer.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/io/maneuver_file.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/replay/bench_references.hpp"
#include "velbench/replay/dissertation_targets.hpp"
#include "velbench/replay/lcm_replay_recorder.hpp"
#include "velbench/replay/narx_motor_model.hpp"
#include "velbench/replay/vel_replay.hpp"
#include "velbench/report/replay_json.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/replay_command.hpp"
#include "velbench/run_verdict.hpp"
#include "velbench/scenario_command.hpp"
#include "velbench/terminal_progress.hpp"
#include "velbench/app/summary_json.hpp"

#ifndef VELBENCH_SCRIPTS_DIR
#define VELBENCH_SCRIPTS_DIR "scripts"
#endif

namespace velbench::app {
namespace {

// The table of the run's figures; next to them the dissertation's (targets) where it has some.
void PrintFigures(const replay::VelReplayResult& r) {
  const std::optional<replay::DissertationTargets> t = replay::DissertationTargetsFor(r);
  const replay::TargetJudgement j = t ? replay::JudgeAgainstTargets(r, *t) : replay::TargetJudgement{};
  auto verdict = [&](const std::string& text) { return t ? "  " + text : std::string(); };
  const char* ref = r.level >= 2 ? "street" : "maneuver";
  std::printf("  %-16s %12s %14s%s\n", (std::string("bench vs ") + ref).c_str(), "Pearson", "RMSE",
              t ? "          target (ch. 5 §5.1.4)" : "");
  auto speed_row = [&](const char* name, const replay::SignalMetrics& m, replay::TargetVerdict v) {
    std::printf("  %-16s %12.7f %11.4f rad/s", name, m.pearson, m.rmse);
    if (t)
      std::printf("   >= %.5f, <= %.3f%s", t->speed_pearson_min, t->speed_rmse_max,
                  verdict(replay::VerdictText(v)).c_str());
    std::printf("\n");
  };
  speed_row("wheel speed FL", r.wheel_speed_fl, j.wheel_speed_fl);
  speed_row("wheel speed FR", r.wheel_speed_fr, j.wheel_speed_fr);
  std::printf("  %-16s %12.7f %11.4f N·m ", "drive moment", r.drive_moment.pearson, r.drive_moment.rmse);
  if (t)
    std::printf("  >= %.4f, <= %.2f%s", t->moment_pearson_min, t->moment_rmse_max,
                verdict(replay::VerdictText(j.drive_moment_pearson, j.drive_moment_rmse)).c_str());
  std::printf("\n  %-16s %12.7f %11.1f W\n", "mech. power", r.mech_power.pearson, r.mech_power.rmse);
  std::printf("  drive moment     motor level (M / i); peak of the reference %.1f N·m\n", r.drive_moment_peak_nm);
  std::printf("  energy           %s %.4f kWh, bench %.4f kWh, difference %+.3f %%", ref, r.street_energy_j / 3.6e6,
              r.bench_energy_j / 3.6e6, r.energy_diff_pct);
  if (t) std::printf("   |diff| <= %.1f %%%s", t->energy_diff_pct_max, verdict(replay::VerdictText(j.energy)).c_str());
  std::printf("\n  SOC              %s %.4f, bench %.4f at the end\n", ref, r.final_soc_street, r.final_soc_bench);
}

void PrintSummary(const replay::VelReplayResult& r, const std::string& controller,
                  const io::CandumpReadResult* pedal_log, const io::CandumpPedalStats* pedal_stats) {
  std::printf(
      "replay %s on the VEL bench, level %d (%s, 10 kHz, dead times on): %lld steps in %.2f s wall (%.0fx real time)\n",
      r.name.c_str(), r.level, controller.c_str(), r.steps, r.wall_s, r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0);
  PrintFigures(r);
  if (pedal_log != nullptr) {
    std::printf("  pedal log        %s: %zu frames, %d malformed lines", pedal_log->source.c_str(),
                pedal_log->frames.size(), pedal_log->malformed_lines);
    for (const auto& m : pedal_log->malformed)
      std::printf("%s line %d (%s)", &m == &pedal_log->malformed.front() ? ": " : ", ", m.line, m.reason.c_str());
    std::printf("\n");
    if (pedal_stats != nullptr && !pedal_stats->coverage_warning.empty()) {
      std::printf("  pedal log        WARNING: %s\n", pedal_stats->coverage_warning.c_str());
    }
  }
  if (r.tripped) std::printf("  SAFETY TRIP      %s\n", r.trip_reason.c_str());
  if (r.interrupted) std::printf("  INTERRUPTED      after %.1f s; the figures cover that part\n", r.duration_s);
}

// Runs scripts/replay_report.py (matplotlib) on the run's CSV and summary. Returns its exit code.
int WriteReport(const std::string& report, const std::string& csv, const nlohmann::json& summary) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("VELBENCH_SCRIPTS_DIR");  // NOLINT(concurrency-mt-unsafe): nothing calls setenv
  const std::string script =
      std::string(env != nullptr && *env != '\0' ? env : VELBENCH_SCRIPTS_DIR) + "/replay_report.py";
  if (!fs::exists(script)) throw std::runtime_error("--report: " + script + " not found (set VELBENCH_SCRIPTS_DIR)");
  const std::string json_path = report + ".summary.json";
  {
    std::ofstream out(json_path);
    out << SummaryJsonText(summary) << "\n";
    if (!out) throw std::runtime_error("--report: cannot write " + json_path);
  }
  std::vector<std::string> args = {"python3", script, csv, "--summary", json_path, "-o", report};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The script's own messages go to stderr: stdout carries the summary, or the JSON with --json.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  std::fflush(stdout);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "python3", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("--report: cannot start python3");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  fs::remove(json_path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// The references of a run and what came with them: level 2/3 from the street model on a cycle
// (level 3 with the NARX powertrain), level 1 from a maneuver file with an optional pedal log.
using ReplayInputs = replay::ManeuverInputs;

ReplayInputs LoadReferences(const ReplayOptions& o, const vehicle::VehicleParams& vehicle) {
  ReplayInputs in;
  std::optional<replay::NarxMotorModel> narx;
  // The model's period must be the street model's load step: checked at load, naming the file.
  if (o.level == 3) narx.emplace(replay::LoadNarxMotorModel(o.narx, vehicle::StreetOptions{}.load_step_s));
  if (o.level >= 2) {
    if (!o.maneuver.empty() || !o.pedal_log.empty())
      throw std::invalid_argument("--maneuver and --pedal-log are for --level 1");
    const io::DriveCycle cycle = io::LoadDriveCycle(o.cycle);
    TerminalProgress street_progress("street model (references) for " + cycle.name, o.quiet);
    street_progress.set_simulated_duration_s(cycle.duration_s());
    in.refs =
        replay::StreetReferences(vehicle, cycle, 1e-3, o.stop, nullptr, &street_progress, narx ? &*narx : nullptr);
    return in;
  }
  const std::string path = o.maneuver.empty() ? o.cycle : o.maneuver;
  if (path.empty()) throw std::invalid_argument("replay --level 1: --maneuver FILE (or --cycle FILE) is required");
  const replay::PedalLogSource pedal{o.pedal_log, o.dbc, o.pedal_signal};
  in = replay::LoadManeuverInputs(vehicle, path, o.pedal_log.empty() ? nullptr : &pedal, 1e-3);
  if (in.pedal_stats && !in.pedal_stats->coverage_warning.empty()) {
    std::fprintf(stderr, "velbench: WARNING: %s\n", in.pedal_stats->coverage_warning.c_str());
  }
  return in;
}

// An output that could not be written to its end (a full disk, a file-size limit): where it
// stays, how many complete records it keeps and the simulated time of the last (-1: none).
struct IncompleteLog {
  std::string log;  // "lcm_log" or "csv"
  std::string path;
  long long records = 0;
  double last_t_s = -1.0;
  std::string error;
};

nlohmann::json Json(const std::vector<IncompleteLog>& logs) {
  nlohmann::json j = nlohmann::json::array();
  for (const IncompleteLog& l : logs) {
    j.push_back(
        {{"log", l.log}, {"path", l.path}, {"records", l.records}, {"last_t_s", l.last_t_s}, {"error", l.error}});
  }
  return j;
}

void PrintIncomplete(const std::vector<IncompleteLog>& logs) {
  for (const IncompleteLog& l : logs) {
    std::printf("  INCOMPLETE       %s %s: %lld complete %s, the last at t = %.3f s\n", l.log.c_str(), l.path.c_str(),
                l.records, l.log == "csv" ? "rows" : "events", l.last_t_s);
  }
}

void PrintIncompleteVerdict(const std::vector<IncompleteLog>& logs) {
  for (const IncompleteLog& l : logs) {
    std::fprintf(stderr, "velbench: LOG INCOMPLETE: %s (exit %d)\n", l.error.c_str(), core::kExitLogIncomplete);
  }
}

void PrintJson(nlohmann::json j, const ReplayOptions& o, const ReplayInputs& in, const replay::LcmReplayRecorder* lcm,
               const std::vector<IncompleteLog>& incomplete) {
  if (!o.csv.empty()) j["csv"] = o.csv;
  if (!o.lcm_log.empty()) {
    j["lcm_log"] = {{"path", o.lcm_log}, {"events", lcm->events()}, {"complete", !lcm->failed()}};
  }
  j["incomplete_logs"] = Json(incomplete);
  if (!o.report.empty()) j["report"] = o.report;
  if (in.pedal_log) {
    j["pedal_log"] = report::PedalLogJson(o.pedal_log, in);
  }
  std::cout << SummaryJsonText(j) << "\n";
}

// The CSV (asked for, or a temporary one for the report) and the report; the report's status.
// A CSV cut short by an I/O error goes to `incomplete` (no report is made from it).
int WriteOutputs(const ReplayOptions& o, const replay::VelReplayResult& r, const nlohmann::json& summary,
                 std::vector<IncompleteLog>& incomplete) {
  std::string csv = o.csv;
  const bool temp_csv = csv.empty() && !o.report.empty();
  if (temp_csv) csv = o.report + ".csv";
  try {
    if (!csv.empty()) io::WriteTimeSeriesCsv(csv, r.series);
  } catch (const io::CsvWriteError& e) {
    const double t = e.rows() > 0 ? r.series.at(static_cast<std::size_t>(e.rows() - 1), r.series.column("t_s")) : -1.0;
    incomplete.push_back({"csv", e.partial(), e.rows(), t, e.what()});
    return o.report.empty() ? 0 : core::kExitError;
  }
  int report_status = 0;
  if (!o.report.empty()) {
    report_status = WriteReport(o.report, csv, summary);
    if (temp_csv) std::filesystem::remove(csv);
  }
  return report_status;
}

// A trip or invalid figures say more than a log cut short; a cut log more than an interruption.
int ExitCode(const RunVerdict& verdict, const std::vector<IncompleteLog>& incomplete, int report_status) {
  const int code = verdict.exit_code();
  if (code == core::kExitSafetyTrip || code == core::kExitInvalidResult) return code;
  if (!incomplete.empty()) return core::kExitLogIncomplete;
  if (code != core::kExitOk) return code;
  return report_status == 0 ? core::kExitOk : core::kExitError;
}

}  // namespace

int RunBenchReplay(const ReplayOptions& o) {
  if (o.level < 1 || o.level > 3) throw std::invalid_argument("replay --bench vel: --level must be 1, 2 or 3");
  if ((o.level == 3) != !o.narx.empty())
    throw std::invalid_argument("replay --bench vel: --narx FILE goes with --level 3 (and only there)");
  const double rate_hz = o.rate_hz == 0.0 ? 100.0 : o.rate_hz;
  if (!(rate_hz > 0.0)) throw std::invalid_argument("--rate must be > 0");
  const vehicle::VehicleParams vehicle =
      vehicle::LoadVehicle(o.vehicle.empty() ? vehicle::DefaultVehiclePath() : o.vehicle);
  const loop::BenchSetup setup =
      loop::BenchSetup::FromConfig(loop::LoadBenchConfig(o.config.empty() ? loop::DefaultBenchConfigPath() : o.config));
  const ReplayInputs in = LoadReferences(o, vehicle);

  replay::VelReplayOptions opt;
  opt.stop = o.stop;
  opt.record_rate_hz = rate_hz;
  TerminalProgress progress("replay " + in.refs.name + " on the VEL bench", o.quiet);
  opt.progress = &progress;
  progress.set_simulated_duration_s(in.refs.duration_s);
  std::optional<replay::LcmReplayRecorder> lcm;
  if (!o.lcm_log.empty()) {
    lcm.emplace(o.lcm_log);
    opt.recorder = &*lcm;
  }
  const replay::VelReplayResult r = replay::RunVelReplay(setup, vehicle, in.refs, opt);
  progress.Done();
  if (lcm) lcm->Finish(r);
  const std::string controller = control::ToString(opt.controller);
  nlohmann::json summary = report::VelReplayJson(r, controller, setup.step_s);
  const RunVerdict verdict =
      JudgeRun(summary, replay::CheckReplayResult(r), RunEvents{r.interrupted, r.tripped, r.trip_reason});
  std::vector<IncompleteLog> incomplete;
  if (lcm && lcm->failed()) {
    incomplete.push_back(
        {"lcm_log", o.lcm_log, lcm->events(), static_cast<double>(lcm->last_utime_us()) * 1e-6, lcm->error()});
  }
  const int report_status = WriteOutputs(o, r, summary, incomplete);

  if (o.json) {
    PrintJson(summary, o, in, lcm ? &*lcm : nullptr, incomplete);
  } else {
    PrintSummary(r, controller, in.pedal_log ? &*in.pedal_log : nullptr, in.pedal_stats ? &*in.pedal_stats : nullptr);
    if (!o.csv.empty())
      std::printf("  time series      %s (%zu rows at %g Hz)\n", o.csv.c_str(), r.series.rows(), rate_hz);
    if (lcm) std::printf("  LCM log          %s (%lld events)\n", o.lcm_log.c_str(), lcm->events());
    if (!o.report.empty())
      std::printf("  report           %s%s\n", o.report.c_str(), report_status == 0 ? "" : " (FAILED, see above)");
    PrintIncomplete(incomplete);
  }
  std::fflush(stdout);
  PrintVerdict(verdict);
  PrintIncompleteVerdict(incomplete);
  return ExitCode(verdict, incomplete, report_status);
}

}  // namespace velbench::app
