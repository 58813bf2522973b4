// SPDX-License-Identifier: Apache-2.0
// `velbench fit`: identification from logs and synthetic logs (usage: fit_command.hpp).
#include "velbench/fit_command.hpp"

#include "velbench/core/exit_codes.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "velbench/fit/battery_fit.hpp"
#include "velbench/fit/coastdown_fit.hpp"
#include "velbench/fit/fit_log.hpp"
#include "velbench/fit/plant_fit.hpp"
#include "velbench/fit/synthetic_logs.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/report/json_format.hpp"
#include "velbench/app/summary_json.hpp"

namespace velbench::app {
namespace {

constexpr int kExitLogError = core::kExitBadInput;
constexpr int kExitIllConditioned = core::kExitInvalidResult;  // the fit must not be used

nlohmann::json ParametersJson(const std::vector<fit::FittedParameter>& ps) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : ps) {
    out.push_back({{"name", p.name},
                   {"unit", p.unit},
                   {"value", p.value},
                   {"std", report::FiniteOrNull(p.std_dev)},
                   {"initial", p.initial}});
  }
  return out;
}

nlohmann::json QualityJson(const fit::FitQuality& q) {
  return {{"samples", q.samples}, {"rmse", q.rmse}, {"fit_percent", q.fit_percent}};
}

nlohmann::json SolverJson(const fit::SolverReport& s) {
  return {{"iterations", s.iterations},     {"wall_s", s.wall_s},         {"converged", s.converged},
          {"initial_cost", s.initial_cost}, {"final_cost", s.final_cost}, {"message", s.message}};
}

nlohmann::json ConditioningJson(const fit::Conditioning& c) {
  return {{"covariance_available", c.covariance_available},
          {"condition_number", report::FiniteOrNull(c.condition_number)},
          {"max_relative_std", report::FiniteOrNull(c.max_relative_std)},
          {"ill_conditioned", c.ill_conditioned},
          {"warning", c.warning}};
}

void PrintTable(const std::vector<fit::FittedParameter>& ps) {
  std::printf("  %-12s %16s %12s  %s\n", "parameter", "value", "±std", "unit");
  for (const auto& p : ps) {
    std::printf("  %-12s %16.7g %12.3g  %s\n", p.name.c_str(), p.value, p.std_dev, p.unit.c_str());
  }
}

int Status(const fit::SolverReport& s, const fit::Conditioning& c) {
  return c.ill_conditioned || !s.converged ? kExitIllConditioned : 0;
}

// Solver, conditioning and the exit status shared by the three fits.
int PrintVerdict(const fit::SolverReport& s, const fit::Conditioning& c) {
  std::printf("  solver      %d iterations, %.2f s, %s (%s)\n", s.iterations, s.wall_s,
              s.converged ? "converged" : "NOT CONVERGED", s.message.c_str());
  std::printf("  conditioning  condition number %.3g, largest relative std %.3g\n", c.condition_number,
              c.max_relative_std);
  if (c.ill_conditioned) std::printf("  WARNING: %s\n", c.warning.c_str());
  if (!s.converged) std::printf("  WARNING: the optimiser did not converge; the values are not a fit\n");
  return Status(s, c);
}

int FitPlantCommand(const FitCommandOptions& o) {
  const fit::PlantLog log = fit::ReadPlantLog(o.log);
  fit::PlantFitOptions options;
  const loop::BenchConfig cfg = loop::LoadBenchConfig(o.config.empty() ? loop::DefaultBenchConfigPath() : o.config);
  options.initial = bench::ThreeMassPlant<double>::FromTable(cfg.loop.plant);
  options.segment_s = o.segment_s;
  options.use_hub_speed = !o.no_hub;
  const fit::PlantFitSummary s = fit::FitPlant(log, options);
  const bool hub = s.hub_speed.samples > 0;
  if (o.json) {
    nlohmann::json j = {{"fit", "plant"},
                        {"log", o.log},
                        {"samples", log.size()},
                        {"step_s", log.step_s},
                        {"segments", s.segments},
                        {"parameters", ParametersJson(s.parameters)},
                        {"machine_speed", QualityJson(s.machine_speed)},
                        {"free_run_rmse_rad_s", s.free_run_rmse_rad_s},
                        {"noise_estimate_rad_s", s.noise_estimate_rad_s},
                        {"max_continuity_gap", s.max_continuity_gap},
                        {"solver", SolverJson(s.solver)},
                        {"conditioning", ConditioningJson(s.conditioning)}};
    if (hub) j["hub_speed"] = QualityJson(s.hub_speed);
    std::cout << SummaryJsonText(j) << "\n";
    return Status(s.solver, s.conditioning);
  }
  std::printf("fit plant: %s, %zu samples at %.0f Hz (%.2f s), outputs omega_machine%s, %d segments of %g s\n",
              o.log.c_str(), log.size(), 1.0 / log.step_s, static_cast<double>(log.size()) * log.step_s,
              hub ? " + omega_hub" : "", s.segments, o.segment_s);
  PrintTable(s.parameters);
  std::printf("  machine speed  RMSE %.4g rad/s, fit %.3f %%; free run over the whole log RMSE %.4g rad/s\n",
              s.machine_speed.rmse, s.machine_speed.fit_percent, s.free_run_rmse_rad_s);
  if (hub) std::printf("  hub speed      RMSE %.4g rad/s, fit %.3f %%\n", s.hub_speed.rmse, s.hub_speed.fit_percent);
  std::printf("  noise estimate %.4g rad/s; largest segment gap %.3g noise std\n", s.noise_estimate_rad_s,
              s.max_continuity_gap);
  return PrintVerdict(s.solver, s.conditioning);
}

int FitBatteryCommand(const FitCommandOptions& o) {
  const fit::BatteryLog log = fit::ReadBatteryLog(o.log);
  fit::BatteryFitOptions options;
  options.ocv_knot_spacing = o.knot_spacing;
  const fit::BatteryFitSummary s = fit::FitBattery(log, options);
  if (o.json) {
    const nlohmann::json j = {{"fit", "battery"},
                              {"log", o.log},
                              {"samples", log.size()},
                              {"step_s", log.step_s},
                              {"parameters", ParametersJson(s.parameters)},
                              {"initial_link_voltages_v", {s.v1_0_v, s.v2_0_v}},
                              {"voltage", QualityJson(s.voltage)},
                              {"noise_estimate_v", s.noise_estimate_v},
                              {"solver", SolverJson(s.solver)},
                              {"conditioning", ConditioningJson(s.conditioning)}};
    std::cout << SummaryJsonText(j) << "\n";
    return Status(s.solver, s.conditioning);
  }
  std::printf("fit battery: %s, %zu samples every %g s (%.0f s), 2-RC circuit, %zu OCV knots\n", o.log.c_str(),
              log.size(), log.step_s, static_cast<double>(log.size()) * log.step_s, s.circuit.ocv_soc.size());
  PrintTable(s.parameters);
  std::printf("  time constants  tau1 %.4g s, tau2 %.4g s\n", s.circuit.R1_ohm * s.circuit.C1_f,
              s.circuit.R2_ohm * s.circuit.C2_f);
  std::printf("  voltage  RMSE %.4g V, fit %.3f %%; noise estimate %.4g V\n", s.voltage.rmse, s.voltage.fit_percent,
              s.noise_estimate_v);
  return PrintVerdict(s.solver, s.conditioning);
}

int FitCoastdownCommand(const FitCommandOptions& o) {
  const fit::CoastdownLog log = fit::ReadCoastdownLog(o.log);
  fit::CoastdownFitOptions options;
  options.mass_kg = o.mass_kg;
  options.rotational_mass_factor = o.rotational_mass_factor;
  const fit::CoastdownFitSummary s = fit::FitCoastdown(log, options);
  if (o.json) {
    const nlohmann::json j = {
        {"fit", "coastdown"},
        {"log", o.log},
        {"samples", log.size()},
        {"step_s", log.step_s},
        {"mass_kg", s.mass_kg},
        {"rotational_mass_factor", s.rotational_mass_factor},
        {"parameters", ParametersJson(s.parameters)},
        {"regression", {s.regression.F0_n, s.regression.F1_n_per_m_s, s.regression.F2_n_per_m2_s2}},
        {"initial_speed_m_s", s.initial_speed_m_s},
        {"speed", QualityJson(s.speed)},
        {"noise_estimate_m_s", s.noise_estimate_m_s},
        {"solver", SolverJson(s.solver)},
        {"conditioning", ConditioningJson(s.conditioning)}};
    std::cout << SummaryJsonText(j) << "\n";
    return Status(s.solver, s.conditioning);
  }
  std::printf("fit coastdown: %s, %zu samples every %g s (%.1f s), m %g kg, lambda %.4g\n", o.log.c_str(), log.size(),
              log.step_s, static_cast<double>(log.size()) * log.step_s, s.mass_kg, s.rotational_mass_factor);
  PrintTable(s.parameters);
  std::printf("  regression start  F0 %.5g, F1 %.5g, F2 %.5g\n", s.regression.F0_n, s.regression.F1_n_per_m_s,
              s.regression.F2_n_per_m2_s2);
  std::printf("  speed  RMSE %.4g m/s, fit %.3f %%; noise estimate %.4g m/s\n", s.speed.rmse, s.speed.fit_percent,
              s.noise_estimate_m_s);
  return PrintVerdict(s.solver, s.conditioning);
}

int SynthCommand(const FitCommandOptions& o) {
  const std::string seed = std::to_string(o.seed);
  if (o.synth_kind == "plant") {
    const std::string config = o.config.empty() ? loop::DefaultBenchConfigPath() : o.config;
    const loop::BenchConfig cfg = loop::LoadBenchConfig(config);
    fit::PlantSynthOptions so;
    so.seed = o.seed;
    if (o.noise) so.noise_rad_s = *o.noise;
    const fit::PlantLog log = fit::SynthesizePlantLog(bench::ThreeMassPlant<double>::FromTable(cfg.loop.plant), so);
    fit::WritePlantLog(o.out, log,
                       {"synthetic plant log (velbench fit synth plant), seed " + seed + ", noise " +
                        io::FormatShortest(so.noise_rad_s) + " rad/s, plant of " + config});
    std::printf("wrote %s: %zu samples at %.0f Hz, noise %g rad/s\n", o.out.c_str(), log.size(), 1.0 / so.step_s,
                so.noise_rad_s);
  } else if (o.synth_kind == "battery") {
    fit::BatterySynthOptions so;
    so.seed = o.seed;
    if (o.noise) so.noise_v = *o.noise;
    const fit::BatteryLog log = fit::SynthesizeBatteryLog(fit::DefaultBatteryTruth(), so);
    fit::WriteBatteryLog(o.out, log,
                         {"synthetic battery log (velbench fit synth battery), seed " + seed + ", noise " +
                          io::FormatShortest(so.noise_v) + " V, docs/identification.md"});
    std::printf("wrote %s: %zu samples every %g s, noise %g V\n", o.out.c_str(), log.size(), so.step_s, so.noise_v);
  } else {
    fit::CoastdownSynthOptions so;
    so.seed = o.seed;
    if (o.noise) so.noise_m_s = *o.noise;
    const fit::CoastdownLog log = fit::SynthesizeCoastdownLog(fit::DefaultCoastdownTruth(), so);
    fit::WriteCoastdownLog(o.out, log,
                           {"synthetic coast-down log (velbench fit synth coastdown), seed " + seed + ", noise " +
                            io::FormatShortest(so.noise_m_s) + " m/s"});
    std::printf("wrote %s: %zu samples every %g s, noise %g m/s\n", o.out.c_str(), log.size(), so.step_s, so.noise_m_s);
  }
  return 0;
}

}  // namespace

int RunFitCommand(const FitCommandOptions& o) {
  // Log and identification problems are the user's input, not a crash: exit 2 with the message.
  try {
    if (o.action == "synth") return SynthCommand(o);
    if (o.action == "plant") return FitPlantCommand(o);
    if (o.action == "battery") return FitBatteryCommand(o);
    if (o.action == "coastdown") return FitCoastdownCommand(o);
  } catch (const fit::FitLogError& e) {
    std::fprintf(stderr, "velbench: fit log error: %s\n", e.what());
    return kExitLogError;
  } catch (const fit::IdentificationError& e) {
    std::fprintf(stderr, "velbench: cannot identify: %s\n", e.what());
    return kExitLogError;
  }
  std::fprintf(stderr, "velbench fit: unknown action '%s'\n", o.action.c_str());
  return core::kExitBadInput;
}

CLI::App* AddFitCommand(CLI::App& app, FitCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand("fit", "Identify plant, battery or road-load parameters from a log (Ceres)");
  cmd->require_subcommand(1);
  auto add_fit = [&](const char* name, const char* what) {
    CLI::App* sub = cmd->add_subcommand(name, what);
    sub->add_option("--log", o.log, "CSV log (columns: docs/identification.md)")->required()->check(CLI::ExistingFile);
    sub->add_flag("--json", o.json, "print the summary as JSON");
    sub->callback([&o, name] { o.action = name; });
    return sub;
  };
  CLI::App* plant = add_fit("plant", "three-mass plant J_T, J_W, J_Pt2W, K_S, D_S, K_Ax, D_Ax (eq. 4.3)");
  plant
      ->add_option("--config", o.config,
                   "start values from this bench configuration's plant (default config/bench/default.yaml)")
      ->check(CLI::ExistingFile);
  plant->add_option("--segment", o.segment_s, "multiple-shooting segment length in s (default 0.05)");
  plant->add_flag("--no-hub", o.no_hub, "ignore omega_hub_rad_s even if logged");
  CLI::App* battery = add_fit("battery", "2-RC equivalent circuit R0, R1, C1, R2, C2 and OCV(SOC)");
  battery->add_option("--knot-spacing", o.knot_spacing, "SOC between OCV knots (default 0.1)");
  CLI::App* coast = add_fit("coastdown", "road load F0 + F1 v + F2 v^2 from a coast-down");
  coast->add_option("--mass-kg", o.mass_kg, "test mass (overrides '# mass_kg:' in the log)");
  coast->add_option("--rotational-mass-factor", o.rotational_mass_factor, "lambda of eq. 2.5 (overrides the log)");

  CLI::App* synth = cmd->add_subcommand("synth", "write a synthetic log from known parameters");
  synth->add_option("kind", o.synth_kind, "plant | battery | coastdown")
      ->required()
      ->check(CLI::IsMember({"plant", "battery", "coastdown"}));
  synth->add_option("--out", o.out, "the CSV log to write")->required();
  synth->add_option("--seed", o.seed, "random seed (default 1)");
  synth->add_option("--noise", o.noise,
                    "noise std: rad/s (plant, default 0.01), V (battery, 0.02), m/s (coastdown, 0.01)");
  synth->add_option("--config", o.config, "plant: the true plant from this bench configuration")
      ->check(CLI::ExistingFile);
  synth->callback([&o] { o.action = "synth"; });
  return cmd;
}

}  // namespace velbench::app
