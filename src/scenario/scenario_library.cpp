// SPDX-License-Identifier: Apache-2.0
#include "velbench/scenario/scenario_library.hpp"

#include "velbench/control/design.hpp"
#include "velbench/core/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace velbench::scenario {
namespace {

constexpr double kS1Speed = 104.72;  // 1000 rpm

ScenarioSpec SpeedRamp() {
  ScenarioSpec s;
  s.name = "speed-ramp";
  s.duration_s = 3.0;
  s.speed_left.To(0.5, 0.4, kS1Speed);
  s.speed_right.To(0.5, 0.4, kS1Speed);
  s.event_time_s = 0.5;
  return s;
}

ScenarioSpec DisturbanceLevels() {
  // Constant 50 rad/s, powertrain moment per side stepped through -500, -250, 0, 250, 500 N·m.
  ScenarioSpec s;
  s.name = "disturbance-levels";
  s.duration_s = 17.0;
  s.speed_left.To(0.5, 0.4, 50.0);
  s.speed_right.To(0.5, 0.4, 50.0);
  const double per_side[] = {-500.0, -250.0, 0.0, 250.0, 500.0};
  for (int i = 0; i < 5; ++i) s.drive_moment.To(2.0 + 3.0 * i, 0.0, 2.0 * per_side[i]);
  s.event_time_s = 14.0;
  return s;
}

ScenarioSpec Noise() {
  ScenarioSpec s = TorqueInversion();
  s.name = "noise";
  s.noise_amplitude_rad_s = 0.5;  // 4.3.4: +-0.5 rad/s on the speed feedback
  return s;
}

ScenarioSpec TwoWheelManeuver() {
  // S2 (4.3.7, Fig. 4.32); timings and the left/right split are not in the text.
  ScenarioSpec s;
  s.name = "two-wheel";
  s.duration_s = 75.0;
  for (SmoothProfile* w : {&s.speed_left, &s.speed_right}) w->To(0.0, 7.0, 60.0);
  s.speed_left.To(35.0, 2.0, 62.0).To(43.0, 2.0, 60.0);  // different left/right speeds
  s.speed_right.To(35.0, 2.0, 58.0).To(43.0, 2.0, 60.0);
  for (SmoothProfile* w : {&s.speed_left, &s.speed_right}) w->To(48.0, 5.0, 100.0).To(65.0, 5.0, 0.0);
  s.drive_moment = SmoothProfile(394.0);  // driving from standstill
  s.drive_moment.To(20.0, 1.0, 894.0)
      .To(30.0, 1.0, 394.0)    // uphill segment
      .To(65.0, 0.0, -1045.0)  // braking to standstill within 5 s
      .To(70.0, 0.5, 0.0);
  s.event_time_s = 65.0;
  s.stability_reference_s = 71.0;  // after the last change (70-70.5 s)
  return s;
}

ScenarioSpec Mismatch() {
  ScenarioSpec s = TorqueInversion();
  s.name = "mismatch";
  return s;
}

}  // namespace

ScenarioSpec TorqueInversion() {
  ScenarioSpec s;
  s.name = "torque-inversion";
  s.duration_s = 10.0;
  s.speed_left.To(0.5, 0.4, kS1Speed);
  s.speed_right.To(0.5, 0.4, kS1Speed);
  s.drive_moment = SmoothProfile(1000.0);  // +500 N·m per side
  s.drive_moment.To(4.0, 0.0, -1000.0);    // -> -500 N·m per side
  s.event_time_s = 4.0;
  return s;
}

void MakeDelaysIdeal(loop::BenchSetup& setup) {
  setup.ForBothSides([](bench::LoopParams& p) {
    p.T_d_s = 0.0;
    p.T_m_s = 0.0;
    p.drive.alpha_t_rad_s = 1e7;  // lag far beyond the loop bandwidth: M_M = u within the step
  });
}

void ScalePlant(loop::BenchSetup& setup, double J_Pt2W_scale, double K_Ax_scale) {
  setup.ForBothSides([&](bench::LoopParams& p) {
    p.plant.J_Ax_kgm2 *= J_Pt2W_scale;
    p.plant.J_D_kgm2 *= J_Pt2W_scale;
    p.plant.J_E_kgm2 *= J_Pt2W_scale;
    p.plant.J_g_kgm2 *= J_Pt2W_scale;
    p.plant.K_Ax_nm_per_rad *= K_Ax_scale;
  });
}

const std::vector<ScenarioEntry>& ScenarioLibrary() {
  static const std::vector<ScenarioEntry> library = {
      {"speed-ramp", "0 -> 104.7 rad/s in 0.4 s, no load (4.3.4)", ScenarioKind::kSingleRun, SpeedRamp},
      {"torque-inversion", "S1: ramp to 104.7 rad/s, +500 -> -500 N·m per side at 4 s, 0.9 ms dead time (4.3.4)",
       ScenarioKind::kSingleRun, TorqueInversion},
      {"torque-inversion-ideal", "S1 without dead times and drive lag (G_Delta = 1)", ScenarioKind::kSingleRun,
       TorqueInversion, MakeDelaysIdeal},
      {"disturbance-levels", "50 rad/s, powertrain moment -500, -250, 0, 250, 500 N·m per side (4.3.5)",
       ScenarioKind::kSingleRun, DisturbanceLevels},
      {"noise", "S1 with uniform +-0.5 rad/s noise on the measured speeds (4.3.4)", ScenarioKind::kSingleRun, Noise},
      {"delay-sweep", "Monte Carlo: S1 with T_m uniform in 0.5-5 ms (4.3.5)", ScenarioKind::kDelaySweep,
       TorqueInversion},
      {"param-uncertainty", "Monte Carlo: S1 with J_Pt2W, K_Ax and both scaled by 0.5-1.5 (4.3.5-4.3.6)",
       ScenarioKind::kParameterUncertainty, TorqueInversion},
      {"two-wheel", "S2: both wheels through the differential, uphill, left/right split, braking (4.3.7)",
       ScenarioKind::kSingleRun, TwoWheelManeuver},
      {"mismatch", "S1 with the published gains on the Table 4.2 hub inertia J_W = 0.464 (unstable, spec ch4a §3.3)",
       ScenarioKind::kSingleRun, Mismatch,
       [](loop::BenchSetup& s) {
         s.ForBothSides([](bench::LoopParams& p) { p.plant.J_W_kgm2 = 0.464; });
         s.gains.lq = control::PublishedLq();
         s.gains.lqi = control::PublishedLqi();
       }},
  };
  return library;
}

const ScenarioEntry* FindScenario(const std::string& name) {
  for (const auto& e : ScenarioLibrary())
    if (e.name == name) return &e;
  return nullptr;
}

PreparedScenario PrepareScenario(const std::string& name, const loop::BenchConfig& cfg) {
  const ScenarioEntry* entry = FindScenario(name);
  if (entry == nullptr) {
    std::string known;
    for (const auto& e : ScenarioLibrary()) known += (known.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("unknown scenario '" + name + "' (one of: " + known + ")");
  }
  PreparedScenario p;
  p.entry = entry;
  p.setup = loop::BenchSetup::FromConfig(cfg);
  if (entry->adjust) entry->adjust(p.setup);
  p.spec = entry->make();
  return p;
}

int RecordEvery(double rate_hz, double step_s) {
  return std::max(1, static_cast<int>(std::llround(1.0 / (rate_hz * step_s))));
}

std::vector<DelayDraw> RunDelaySweep(const loop::BenchSetup& setup, const ScenarioSpec& base, const RunOptions& options,
                                     int draws, double T_m_min_s, double T_m_max_s) {
  core::Random rng(options.seed);
  std::vector<DelayDraw> out;
  out.reserve(static_cast<std::size_t>(draws));
  RunOptions run = options;
  run.record_every = 0;
  for (int i = 0; i < draws; ++i) {
    if (options.stop != nullptr && options.stop->requested()) break;
    if (options.progress != nullptr) options.progress->Update(static_cast<double>(i) / draws);
    const double tm = rng.Uniform(T_m_min_s, T_m_max_s);
    loop::BenchSetup s = setup;
    s.ForBothSides([tm](bench::LoopParams& p) { p.T_m_s = tm; });
    run.seed = options.seed + static_cast<std::uint64_t>(i) + 1;
    out.push_back({tm, RunScenario(s, base, run)});
  }
  return out;
}

std::vector<UncertaintyDraw> RunParameterUncertainty(const loop::BenchSetup& setup, const ScenarioSpec& base,
                                                     const RunOptions& options, int draws_per_group, double spread) {
  core::Random rng(options.seed);
  RunOptions run = options;
  run.record_every = 0;
  const double rating = setup.limits.machine_moment_nm;
  loop::BenchSetup unlimited = setup;
  unlimited.limits.machine_moment_nm = std::numeric_limits<double>::infinity();
  unlimited.limits.drive_moment_nm = std::numeric_limits<double>::infinity();
  unlimited.safety.machine_moment_limit_nm = std::numeric_limits<double>::infinity();
  std::vector<UncertaintyDraw> out;
  auto add = [&](const std::string& group, double j, double k) {
    loop::BenchSetup s = unlimited;
    ScalePlant(s, j, k);
    UncertaintyDraw d{group, j, k, RunScenario(s, base, run)};
    d.over_rating = d.run.max_machine_moment_nm > rating;
    out.push_back(d);
  };
  add("nominal", 1.0, 1.0);
  for (const char* group : {"J_Pt2W", "K_Ax", "paired"}) {
    const std::string g = group;
    for (int i = 0; i < draws_per_group; ++i) {
      if (options.stop != nullptr && options.stop->requested()) return out;
      if (options.progress != nullptr)
        options.progress->Update(static_cast<double>(out.size()) / (1.0 + 3.0 * draws_per_group));
      const double j = g == "K_Ax" ? 1.0 : rng.Uniform(1.0 - spread, 1.0 + spread);
      const double k = g == "J_Pt2W" ? 1.0 : rng.Uniform(1.0 - spread, 1.0 + spread);
      add(g, j, k);
    }
  }
  return out;
}

}  // namespace velbench::scenario
