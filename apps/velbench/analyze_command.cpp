// SPDX-License-Identifier: Apache-2.0
#include "velbench/analyze_command.hpp"

#include "velbench/core/exit_codes.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "velbench/control/bench_analysis.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/report/analysis_json.hpp"
#include "velbench/app/summary_json.hpp"

namespace velbench::app {
namespace {

std::string Poles(const Eigen::VectorXcd& p) {
  std::ostringstream os;
  os.precision(5);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const auto z = p(i);
    const bool real = std::abs(z.imag()) < 1e-6 * std::max(1.0, std::abs(z));  // split double pole
    if (!real && z.imag() < 0.0) continue;                                     // print each conjugate pair once
    if (os.tellp() > 0) os << ", ";
    const double re = std::abs(z.real()) < 1e-9 * std::max(1.0, std::abs(z)) ? 0.0 : z.real();
    os << re;
    if (!real) os << " ± j" << z.imag();
  }
  return os.str();
}

std::string Row(const Eigen::MatrixXd& v) {
  std::ostringstream os;
  os.precision(6);
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v.data()[i];
  os << "]";
  return os.str();
}

std::string Margin(double value, double omega, const char* unit) {
  char buf[64];
  if (!std::isfinite(value)) return "inf";
  std::snprintf(buf, sizeof buf, "%.2f %s @ %.0f", value, unit, omega);
  return buf;
}

void PrintText(const loop::BenchConfig& cfg, const control::BenchControllers& ctl, const control::BenchAnalysis& a) {
  const auto& p = cfg.loop.plant;
  std::printf("velbench analyze: %s\n  config %s\n\n", cfg.name.c_str(), cfg.source_file.c_str());
  std::printf("Plant (one driven side): J_T %.4f, J_W %.4f, J_Pt2W %.5f kg·m²\n", p.J_T_kgm2(), p.J_W_kgm2,
              p.J_Pt2W_kgm2());
  if (cfg.design_plant.J_W_kgm2 != p.J_W_kgm2 || cfg.design_plant.J_T_kgm2() != p.J_T_kgm2() ||
      cfg.design_plant.J_Pt2W_kgm2() != p.J_Pt2W_kgm2()) {
    std::printf("  controllers' model differs from the plant: J_W %.4f in the design model\n",
                cfg.design_plant.J_W_kgm2);
  }
  std::printf("  open-loop poles: %s\n", Poles(a.plant_poles).c_str());
  std::printf("Loop: step %.0f us, alpha_t %.0f rad/s, T_d %.2f ms, T_m %.2f ms; gains: %s\n\n", cfg.loop.step_s * 1e6,
              a.delays.alpha_t_rad_s, a.delays.T_d_s * 1e3, a.delays.T_m_s * 1e3,
              cfg.control.source == control::GainSource::kDesign ? "designed from Q, R" : "fixed (from config)");
  std::printf("PI   kp %g  ki %g\n", ctl.pi.kp, ctl.pi.ki);
  std::printf("LQ   K %s\n     L %s\n     F %.3f\n", Row(ctl.lq.K).c_str(), Row(ctl.lq.L).c_str(), ctl.lq.F);
  Eigen::MatrixXd k(1, 6);
  k << ctl.lqi.K_x, ctl.lqi.K_xi;
  std::printf("LQI  K %s\n     L %s\n     F %.3f\n\n", Row(k).c_str(), Row(ctl.lqi.L).c_str(), ctl.lqi.F);
  std::printf("Closed-loop poles without delay (Table 4.4):\n");
  for (const auto& c : a.controllers)
    std::printf("  %-4s %s\n", control::ToString(c.kind), Poles(c.closed_loop_poles).c_str());
  std::printf("\n%-4s %-6s %-14s %-20s %-20s %-9s %-9s %s\n", "", "delay", "Ms @ rad/s", "min PM @ rad/s", "GM @ rad/s",
              "BW rad/s", "Tm,max", "stable");
  for (const auto& c : a.controllers) {
    for (int which = 0; which < 2; ++which) {
      const auto& r = which == 0 ? c.ideal : c.with_delays;
      char ms[32];
      std::snprintf(ms, sizeof ms, "%.2f @ %.0f", r.Ms, r.Ms_omega_rad_s);
      char tm[16] = "";
      if (which == 1) std::snprintf(tm, sizeof tm, "%.2f ms", c.max_stable_Tm_s * 1e3);
      std::printf("%-4s %-6s %-14s %-20s %-20s %-9.1f %-9s %s\n", which == 0 ? control::ToString(c.kind) : "",
                  which == 0 ? "none" : "config", ms,
                  Margin(r.phase_margin_deg, r.phase_margin_omega_rad_s, "deg").c_str(),
                  Margin(r.gain_margin_db, r.gain_margin_omega_rad_s, "dB").c_str(), r.bandwidth_rad_s, tm,
                  which == 0 ? "" : (c.stable ? "yes" : "NO (unstable)"));
    }
  }
  std::printf("\nNoise to moment |N(j1e5)|: ");
  for (const auto& c : a.controllers)
    std::printf("%s %.4f  ", control::ToString(c.kind), c.with_delays.noise_gain_at_1e5);
  std::printf("\n%s\n", a.all_stable() ? "All controllers stable with the configured delays."
                                       : "WARNING: a controller is unstable with the configured delays.");
}

void PrintExtraDelays(const std::vector<report::ExtraDelayAnalysis>& extra) {
  std::printf("\nWith a transport dead time on the measurement path (T_m + extra; docs/drive-protocol.md):\n");
  std::printf("%-4s %-9s %-8s %-14s %-20s %-20s %-12s %s\n", "", "extra", "T_m", "Ms @ rad/s", "min PM @ rad/s",
              "GM @ rad/s", "Tm margin", "stable");
  for (const report::ExtraDelayAnalysis& e : extra) {
    for (const auto& c : e.analysis.controllers) {
      const auto& r = c.with_delays;
      char ms[32], extra_us[16], tm[16], left[16];
      std::snprintf(ms, sizeof ms, "%.2f @ %.0f", r.Ms, r.Ms_omega_rad_s);
      std::snprintf(extra_us, sizeof extra_us, "%.0f us", e.extra_s * 1e6);
      std::snprintf(tm, sizeof tm, "%.2f ms", e.analysis.delays.T_m_s * 1e3);
      std::snprintf(left, sizeof left, "%.2f ms", (c.max_stable_Tm_s - e.analysis.delays.T_m_s) * 1e3);
      std::printf("%-4s %-9s %-8s %-14s %-20s %-20s %-12s %s\n", control::ToString(c.kind), extra_us, tm, ms,
                  Margin(r.phase_margin_deg, r.phase_margin_omega_rad_s, "deg").c_str(),
                  Margin(r.gain_margin_db, r.gain_margin_omega_rad_s, "dB").c_str(), left,
                  c.stable ? "yes" : "NO (unstable)");
    }
  }
}

}  // namespace

int RunAnalyze(const AnalyzeOptions& options) {
  const std::string path = options.config.empty() ? loop::DefaultBenchConfigPath() : options.config;
  const loop::BenchConfig cfg = loop::LoadBenchConfig(path);
  const report::BenchAnalysisRun run = report::AnalyzeBenchConfig(cfg, options.extra_delay_s);
  if (options.json) {
    std::cout << SummaryJsonText(report::AnalysisJson(cfg, run)) << "\n";
  } else {
    PrintText(cfg, run.controllers, run.analysis);
    if (!run.extra.empty()) PrintExtraDelays(run.extra);
  }
  return run.all_stable ? core::kExitOk : core::kExitInvalidResult;  // an unstable design must not be run
}

void AddAnalyzeCommand(CLI::App& app, AnalyzeOptions& options) {
  CLI::App* cmd = app.add_subcommand("analyze", "Design the controllers and analyse their loops (ch. 4.3)");
  cmd->add_option("--config", options.config, "bench configuration (default: config/bench/default.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", options.json, "print the analysis as JSON (keys: docs/analyze.md)");
  cmd->add_option("--extra-delay", options.extra_delay_s,
                  "seconds of transport dead time added to T_m (the drives over UDP); repeat or comma-separate "
                  "for several, e.g. --extra-delay 0,100e-6")
      ->delimiter(',');
}

}  // namespace velbench::app
