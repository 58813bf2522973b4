// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx_command.hpp"

#include "velbench/core/exit_codes.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "velbench/io/csv_writer.hpp"
#include "velbench/report/json_format.hpp"
#include "velbench/report/narx_json.hpp"
#include "velbench/narx/narx_coverage.hpp"
#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/narx/narx_training.hpp"
#include "velbench/narx_coverage_report.hpp"
#include "velbench/app/summary_json.hpp"

namespace velbench::app {
namespace {

void PrintMetrics(const char* label, const narx::NarxMetrics& m) {
  std::printf("  %-28s fit %7.2f %%   rho %.6f   RMSE %.3f N*m\n", label, m.fit_pct, m.pearson, m.rmse_nm);
}

double MaxOf(const std::vector<double>& v) {
  double m = -HUGE_VAL;
  for (double x : v) m = std::max(m, x);
  return m;
}
double MinOf(const std::vector<double>& v) {
  double m = HUGE_VAL;
  for (double x : v) m = std::min(m, x);
  return m;
}

void PrintData(const char* label, const narx::NarxData& d) {
  std::printf("  %-11s %zu samples (%.1f s at %g Hz), pedal %.1f..%.1f %%, Vx max %.1f km/h, M_e %.1f..%.1f N*m\n",
              label, d.size(), static_cast<double>(d.size()) * d.sample_period_s, 1.0 / d.sample_period_s,
              MinOf(d.pedal_pct), MaxOf(d.pedal_pct), 3.6 * MaxOf(d.vx_m_s), MinOf(d.me_nm), MaxOf(d.me_nm));
}

nlohmann::json StageJson(const narx::NarxStageSummary& s) {
  return {{"iterations", s.iterations},
          {"initial_cost", s.initial_cost},
          {"final_cost", s.final_cost},
          {"seconds", s.seconds},
          {"termination", s.termination}};
}

int Generate(const NarxCommandOptions& o) {
  std::filesystem::create_directories(o.out);
  narx::NarxDataOptions train_options = narx::NarxDataOptions::Training(o.seed);
  train_options.duration_s = o.train_duration_s;
  const narx::NarxData train = narx::GenerateNarxData(train_options);
  const narx::NarxData validation = narx::GenerateNarxData(narx::NarxDataOptions::Validation(o.seed));
  const std::string train_path = (std::filesystem::path(o.out) / "train.csv").string();
  const std::string validation_path = (std::filesystem::path(o.out) / "validation.csv").string();
  narx::WriteNarxCsv(train, train_path);
  narx::WriteNarxCsv(validation, validation_path);
  std::printf(
      "narx generate (seed %llu): synthetic control unit (210 N*m, 68 kW, ratio 10, lag 50 ms, latency 20 ms, regen)\n",
      static_cast<unsigned long long>(o.seed));
  PrintData("train", train);
  PrintData("validation", validation);
  std::printf("  wrote %s, %s\n", train_path.c_str(), validation_path.c_str());
  return 0;
}

// The training-record coverage and its comparison with the validation record (spec §6.5 step 2).
void PrintTrainingCoverage(const narx::NarxCoverage& train, const narx::NarxCoverage& validation,
                           const narx::NarxCoverageComparison& comparison) {
  std::printf("coverage (spec ch5 §6.5 step 2; full report: velbench narx coverage)\n  training\n");
  PrintCoverageRanges(stdout, train);
  std::printf("  validation\n");
  PrintCoverageRanges(stdout, validation);
  PrintCoverageComparison(stdout, comparison);
  std::fflush(stdout);  // before the long training, also when stdout is a pipe
}

int Train(const NarxCommandOptions& o) {
  const narx::NarxData train = narx::LoadNarxCsv(o.train);
  const narx::NarxData validation = narx::LoadNarxCsv(o.validation);
  if (std::abs(validation.sample_period_s - train.sample_period_s) > 1e-6 * train.sample_period_s)
    throw narx::NarxDataError(o.validation, 0, "sample period differs from the training data's");
  const narx::NarxCoverage train_coverage = narx::ComputeCoverage(train);
  const narx::NarxCoverageComparison coverage = narx::CompareCoverage(train_coverage, validation);
  if (!o.json) PrintTrainingCoverage(train_coverage, narx::ComputeCoverage(validation), coverage);
  WarnCoverage(coverage);
  narx::NarxTrainingOptions to;
  to.units = o.units;
  to.seed = o.seed;
  to.one_step_iterations = o.one_step_iterations;
  to.free_run_iterations = o.free_run_iterations;
  to.window_s = o.window_s;
  to.verbose = o.verbose;
  narx::NarxTrainingSummary s;
  const narx::NarxModel m = narx::TrainNarx(train, to, &s);
  narx::SaveNarxModel(m, o.out);
  const narx::NarxMetrics linear_validation = narx::EvaluateFreeRun(s.linear, validation);
  const narx::NarxMetrics train_one_step = narx::EvaluateOneStep(m, train),
                          train_free_run = narx::EvaluateFreeRun(m, train);
  const narx::NarxMetrics validation_one_step = narx::EvaluateOneStep(m, validation);
  const narx::NarxMetrics validation_free_run = narx::EvaluateFreeRun(m, validation);
  if (o.json) {
    nlohmann::json one_step = StageJson(s.one_step), free_run = StageJson(s.free_run);
    one_step["rows"] = s.one_step_rows;
    free_run["windows"] = s.windows;
    free_run["residual_stride"] = s.free_run_stride;
    const nlohmann::json j = {
        {"model_file", o.out},
        {"units", m.units()},
        {"parameters", m.parameter_count()},
        {"sample_period_s", m.sample_period_s},
        {"seed", o.seed},
        {"train", report::NarxDataJson(train)},
        {"validation", report::NarxDataJson(validation)},
        {"linear",
         {{"free_run_fit_pct", report::FiniteOrNull(s.linear_free_run_fit_pct)},
          {"one_step_fit_pct", report::FiniteOrNull(s.linear_one_step_fit_pct)},
          {"validation_fit_pct", report::FiniteOrNull(linear_validation.fit_pct)}}},
        {"narx",
         {{"train", report::NarxMetricsJson(train_free_run)},
          {"train_one_step", report::NarxMetricsJson(train_one_step)},
          {"validation", report::NarxMetricsJson(validation_free_run)},
          {"validation_one_step", report::NarxMetricsJson(validation_one_step)}}},
        {"stages", {{"one_step", one_step}, {"free_run", free_run}}},
        {"training_s", s.seconds},
        {"coverage", CoverageComparisonJson(coverage)},
        {"paper", {{"linear_fit_pct", 57.0}, {"train_fit_pct", 98.25}, {"validation_fit_pct", 98.03}}}};
    std::cout << SummaryJsonText(j) << "\n";
    return 0;
  }
  std::printf("narx train: %d sigmoid units, %d parameters, sample period %g s\n", m.units(), m.parameter_count(),
              m.sample_period_s);
  PrintData("train", train);
  PrintData("validation", validation);
  std::fputs(s.Report().c_str(), stdout);
  PrintMetrics("linear, validation", linear_validation);
  PrintMetrics("NARX one-step, train", train_one_step);
  PrintMetrics("NARX free-run, train", train_free_run);
  PrintMetrics("NARX one-step, validation", validation_one_step);
  PrintMetrics("NARX free-run, validation", validation_free_run);
  std::printf("  (paper, ch. 5.3.3: linear 57 %%, NARX 98.25 %% training / 98.03 %% validation)\n");
  std::printf("  wrote %s\n", o.out.c_str());
  return 0;
}

int Eval(const NarxCommandOptions& o) {
  const narx::NarxModel m = narx::LoadNarxModel(o.model);
  const narx::NarxData d = narx::LoadNarxCsv(o.data);
  narx::CheckSamplePeriod(m, d, o.data);
  const auto free_run = narx::SimulateFreeRun(m, d);
  const auto one_step = narx::SimulateOneStep(m, d);
  if (!o.out.empty()) {
    io::CsvWriter csv(o.out, {"t_s", "me_nm", "me_free_run_nm", "me_one_step_nm"});
    for (std::size_t k = 0; k < d.size(); ++k) csv.Row({d.t_s[k], d.me_nm[k], free_run[k], one_step[k]});
    csv.Commit();
  }
  const narx::NarxMetrics free_run_metrics = narx::Metrics(d.me_nm, free_run),
                          one_step_metrics = narx::Metrics(d.me_nm, one_step);
  if (o.json) {
    nlohmann::json j = report::NarxEvalJson(o.model, d, free_run_metrics, one_step_metrics);
    if (!o.out.empty()) j["predictions_file"] = o.out;
    std::cout << SummaryJsonText(j) << "\n";
    return 0;
  }
  std::printf("narx eval: %s on %s (%zu samples)\n", o.model.c_str(), o.data.c_str(), d.size());
  PrintMetrics("free run", free_run_metrics);
  PrintMetrics("one step", one_step_metrics);
  if (!o.out.empty()) std::printf("  wrote %s\n", o.out.c_str());
  return 0;
}

// Full coverage report of a record, and with --validation its comparison with the training record.
int Coverage(const NarxCommandOptions& o) {
  const narx::NarxData train = narx::LoadNarxCsv(o.train);
  const narx::NarxCoverage train_coverage = narx::ComputeCoverage(train);
  nlohmann::json j = {{"train", CoverageJson(train_coverage)}};
  if (!o.json) PrintCoverageReport(stdout, train_coverage);
  if (!o.validation.empty()) {
    const narx::NarxData validation = narx::LoadNarxCsv(o.validation);
    const narx::NarxCoverage validation_coverage = narx::ComputeCoverage(validation);
    const narx::NarxCoverageComparison comparison = narx::CompareCoverage(train_coverage, validation);
    j["validation"] = CoverageJson(validation_coverage);
    j["comparison"] = CoverageComparisonJson(comparison);
    if (!o.json) {
      PrintCoverageReport(stdout, validation_coverage, &train_coverage);
      PrintCoverageComparison(stdout, comparison);
    }
    WarnCoverage(comparison);
  }
  if (o.json) std::cout << SummaryJsonText(j) << "\n";
  return 0;
}

}  // namespace

CLI::App* AddNarxCommand(CLI::App& app, NarxCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "narx", "NARX pedal-to-torque model (ch. 5.3): generate data, check coverage, train, evaluate");
  cmd->require_subcommand(1);
  CLI::App* gen =
      cmd->add_subcommand("generate", "write synthetic train.csv and validation.csv (virtual control unit)");
  gen->add_option("--out", o.out, "output directory")->required();
  gen->add_option("--seed", o.seed, "random seed (default 1)");
  gen->add_option("--train-duration", o.train_duration_s, "length of the training route in s (default 1200)")
      ->check(CLI::Range(60.0, 36000.0));
  gen->callback([&o] { o.action = "generate"; });
  CLI::App* train = cmd->add_subcommand("train", "identify the model (ARX, then NARX with Ceres LM) and save it");
  train->add_option("--train", o.train, "training CSV (t_s,vx_m_s,pedal_pct,omega_rad_s,me_nm)")
      ->required()
      ->check(CLI::ExistingFile);
  train->add_option("--validation", o.validation, "validation CSV")->required()->check(CLI::ExistingFile);
  train->add_option("--out", o.out, "model file to write")->required();
  train->add_option("--units", o.units, "sigmoid units (default 10)");
  train->add_option("--seed", o.seed, "seed of the initial sigmoid weights (default 1)");
  train->add_option("--one-step-iterations", o.one_step_iterations, "LM iterations on the one-step error (default 20)");
  train->add_option("--free-run-iterations", o.free_run_iterations,
                    "LM iterations on the free-run window error (default 100)");
  train->add_option("--window", o.window_s, "free-run window length in s (default 5)");
  CLI::Option* verbose = train->add_flag("--verbose", o.verbose, "Ceres progress per iteration (on stdout)");
  train->add_flag("--json", o.json, "print the results as one JSON object on stdout (no text)")->excludes(verbose);
  train->callback([&o] { o.action = "train"; });
  CLI::App* eval = cmd->add_subcommand("eval", "fit (eq. 5.6), Pearson and RMSE of a model on a data file");
  eval->add_option("--model", o.model, "model file")->required()->check(CLI::ExistingFile);
  eval->add_option("--data", o.data, "data CSV")->required()->check(CLI::ExistingFile);
  eval->add_option("--out", o.out, "write t_s, me_nm and the free-run and one-step predictions");
  eval->add_flag("--json", o.json, "print the metrics as JSON");
  eval->callback([&o] { o.action = "eval"; });
  CLI::App* coverage =
      cmd->add_subcommand("coverage", "ranges, percentiles, histograms and SD-vs-M_e grid of the data (Fig. 5.21)");
  coverage->add_option("--train", o.train, "training CSV")->required()->check(CLI::ExistingFile);
  coverage->add_option("--validation", o.validation, "validation CSV: compared with the training range")
      ->check(CLI::ExistingFile);
  coverage->add_flag("--json", o.json, "print the report as JSON");
  coverage->callback([&o] { o.action = "coverage"; });
  return cmd;
}

int RunNarxCommand(const NarxCommandOptions& o) {
  try {
    if (o.action == "generate") return Generate(o);
    if (o.action == "train") return Train(o);
    if (o.action == "eval") return Eval(o);
    if (o.action == "coverage") return Coverage(o);
  } catch (const narx::NarxDataError& e) {
    std::fprintf(stderr, "velbench: NARX data error: %s\n", e.what());
    return core::kExitBadInput;
  } catch (const narx::NarxFileError& e) {
    std::fprintf(stderr, "velbench: NARX model file error: %s\n", e.what());
    return core::kExitBadInput;
  }
  std::fprintf(stderr, "velbench narx: choose generate, train, eval or coverage\n");
  return core::kExitBadInput;
}

}  // namespace velbench::app
