// SPDX-License-Identifier: Apache-2.0
#include "velbench/report/analysis_json.hpp"

#include <cmath>
#include <stdexcept>

#include "velbench/control/controller_kind.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/report/json_format.hpp"

namespace velbench::report {
namespace {

nlohmann::json ReportJson(const control::FrequencyReport& r) {
  nlohmann::json crossings = nlohmann::json::array();
  for (const auto& c : r.gain_crossovers)
    crossings.push_back({{"omega_rad_s", c.omega_rad_s}, {"phase_margin_deg", c.margin}});
  nlohmann::json phase = nlohmann::json::array();
  for (const auto& c : r.phase_crossovers)
    phase.push_back({{"omega_rad_s", c.omega_rad_s}, {"gain_margin_db", c.margin}});
  return {{"Ms", r.Ms},
          {"Ms_omega_rad_s", r.Ms_omega_rad_s},
          {"phase_margin_deg", FiniteOrNull(r.phase_margin_deg)},
          {"phase_margin_omega_rad_s", r.phase_margin_omega_rad_s},
          {"gain_margin_db", FiniteOrNull(r.gain_margin_db)},
          {"gain_margin_omega_rad_s", FiniteOrNull(std::isfinite(r.gain_margin_db) ? r.gain_margin_omega_rad_s : NAN)},
          {"gain_crossovers", crossings},
          {"phase_crossovers", phase},
          {"bandwidth_rad_s", r.bandwidth_rad_s},
          {"T_peak", r.T_peak},
          {"T_peak_omega_rad_s", r.T_peak_omega_rad_s},
          {"noise_gain_at_1e5_rad_s", r.noise_gain_at_1e5},
          {"noise_cl_peak", r.noise_cl_peak},
          {"noise_cl_peak_omega_rad_s", r.noise_cl_peak_omega_rad_s}};
}

nlohmann::json GainsJson(const control::LoopController& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const control::NamedGain& g : c.forms->Gains(c)) {
    if (g.value.size() == 1) {
      j[g.name] = g.value(0, 0);
    } else {
      j[g.name] = ToJson(g.value);
    }
  }
  return j;
}

}  // namespace

nlohmann::json AnalysisJson(const loop::BenchConfig& cfg, const control::BenchControllers& ctl,
                            const control::BenchAnalysis& a) {
  nlohmann::json j;
  j["config"] = cfg.source_file;
  j["name"] = cfg.name;
  j["step_s"] = cfg.loop.step_s;
  j["gains_source"] = cfg.control.source == control::GainSource::kDesign ? "design" : "fixed";
  const auto& p = cfg.loop.plant;
  j["plant"] = {{"J_T_kgm2", p.J_T_kgm2()},
                {"J_W_kgm2", p.J_W_kgm2},
                {"J_Pt2W_kgm2", p.J_Pt2W_kgm2()},
                {"A", ToJson(Eigen::MatrixXd(cfg.PlantModel().A))},
                {"B1", ToJson(Eigen::MatrixXd(cfg.PlantModel().B1))},
                {"C", ToJson(Eigen::MatrixXd(cfg.PlantModel().C))},
                {"design_J_W_kgm2", cfg.design_plant.J_W_kgm2},
                {"poles", ComplexToJson(a.plant_poles)}};
  j["delays"] = {{"alpha_t_rad_s", a.delays.alpha_t_rad_s}, {"T_d_s", a.delays.T_d_s}, {"T_m_s", a.delays.T_m_s}};
  j["weights"] = {
      {"LQ", {{"Q_diag", ToJson(Eigen::MatrixXd(cfg.control.lq_weights.Q_diag))}, {"R", cfg.control.lq_weights.R}}},
      {"LQI", {{"Q_diag", ToJson(Eigen::MatrixXd(cfg.control.lqi_weights.Q_diag))}, {"R", cfg.control.lqi_weights.R}}}};
  if (cfg.control.source == control::GainSource::kDesign) {
    j["design"] = {{"LQ",
                    {{"care_relative_residual", ctl.lq_summary.care_relative_residual},
                     {"observer_pole_error", ctl.lq_summary.observer_pole_error}}},
                   {"LQI",
                    {{"care_relative_residual", ctl.lqi_summary.care_relative_residual},
                     {"observer_pole_error", ctl.lqi_summary.observer_pole_error}}}};
  }
  for (const auto& c : a.controllers) {
    nlohmann::json cj = GainsJson(c.gains);
    cj["closed_loop_poles"] = ComplexToJson(c.closed_loop_poles);
    const nlohmann::json delayed = ReportJson(c.with_delays);
    for (auto it = delayed.begin(); it != delayed.end(); ++it) cj[it.key()] = it.value();
    cj["ideal"] = ReportJson(c.ideal);
    cj["stable"] = c.stable;
    cj["spectral_abscissa"] = c.spectral_abscissa;
    cj["max_stable_Tm_s"] = c.max_stable_Tm_s;
    j["controllers"][control::ToString(c.kind)] = cj;
  }
  j["all_stable"] = a.all_stable();
  return j;
}

nlohmann::json ExtraDelayJson(const std::vector<ExtraDelayAnalysis>& extra) {
  nlohmann::json out = nlohmann::json::array();
  for (const ExtraDelayAnalysis& e : extra) {
    nlohmann::json cs = nlohmann::json::object();
    for (const auto& c : e.analysis.controllers) {
      nlohmann::json cj = ReportJson(c.with_delays);
      cj["stable"] = c.stable;
      cj["spectral_abscissa"] = c.spectral_abscissa;
      cj["Tm_margin_s"] = c.max_stable_Tm_s - e.analysis.delays.T_m_s;
      cs[control::ToString(c.kind)] = cj;
    }
    out.push_back({{"extra_delay_s", e.extra_s},
                   {"T_m_s", e.analysis.delays.T_m_s},
                   {"controllers", cs},
                   {"all_stable", e.analysis.all_stable()}});
  }
  return out;
}

BenchAnalysisRun AnalyzeBenchConfig(const loop::BenchConfig& cfg, const std::vector<double>& extra_delay_s) {
  BenchAnalysisRun run;
  run.controllers = cfg.Controllers();  // a failed design: file:line error
  const control::LoopDelays delays{cfg.loop.drive.alpha_t_rad_s, cfg.loop.T_d_s, cfg.loop.T_m_s, false};
  run.analysis = control::AnalyzeBench(cfg.PlantModel(), run.controllers, delays);
  run.all_stable = run.analysis.all_stable();
  for (const double s : extra_delay_s) {
    if (!std::isfinite(s) || s < 0.0)
      throw std::invalid_argument("analyze: --extra-delay " + io::FormatShortest(s) + ": a dead time >= 0 s");
    control::LoopDelays d = delays;
    d.T_m_s += s;
    run.extra.push_back({s, control::AnalyzeBench(cfg.PlantModel(), run.controllers, d)});
    run.all_stable = run.all_stable && run.extra.back().analysis.all_stable();
  }
  return run;
}

nlohmann::json AnalysisJson(const loop::BenchConfig& cfg, const BenchAnalysisRun& run) {
  nlohmann::json j = AnalysisJson(cfg, run.controllers, run.analysis);
  if (!run.extra.empty()) j["extra_delay"] = ExtraDelayJson(run.extra);
  return j;
}

}  // namespace velbench::report
