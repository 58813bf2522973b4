// SPDX-License-Identifier: Apache-2.0
// One driven side in closed loop at 10 kHz with the dead times as sample buffers, in lockstep time.
#include "velbench/loop/single_wheel_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "velbench/control/speed_controllers.hpp"

using velbench::loop::LoopSample;
using velbench::loop::SingleWheelLoop;

namespace velbench::bench {
namespace {

control::PlantModel DesignModel() {
  return control::PlantModel::FromPlant(ThreeMassPlant<double>::FromTable(ThreeMassParams{}));
}

std::unique_ptr<control::SpeedController> Make(control::ControllerKind kind, double step) {
  switch (kind) {
    case control::ControllerKind::kPi:
      return std::make_unique<control::PiSpeedController>(control::PiGains{}, step);
    case control::ControllerKind::kLq:
      return std::make_unique<control::LqSpeedController>(DesignModel(), control::PublishedLq(), step);
    case control::ControllerKind::kLqi:
      return std::make_unique<control::LqiSpeedController>(DesignModel(), control::PublishedLqi(), step);
  }
  return nullptr;
}

struct Envelope {
  // Standard deviation of the speed error in [1, 2] s and in [9, 10] s: the oscillation, without
  // the constant offset that rounded published gains leave (F = 277 vs 276.89 exactly).
  double early = 0.0, late = 0.0;
};

double StdDev(const std::vector<double>& v) {
  double mean = 0.0, sq = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean) / static_cast<double>(v.size());
  return std::sqrt(sq);
}

// Holds w_ref = 50 rad/s after a smooth start and records how the error evolves.
Envelope RunLoop(double plant_J_W, control::ControllerKind kind, double T_d, double T_m) {
  LoopParams p;
  p.plant.J_W_kgm2 = plant_J_W;  // the true plant; the controller keeps its J_W = 0.1243 model
  p.T_d_s = T_d;
  p.T_m_s = T_m;
  auto controller = Make(kind, p.step_s);
  SingleWheelLoop loop(p, *controller);
  std::vector<double> early, late;
  for (int k = 0; k < 100000; ++k) {
    const double t = k * p.step_s;
    const double ref = t < 0.5 ? 50.0 * (t / 0.5 - std::sin(2 * M_PI * t / 0.5) / (2 * M_PI)) : 50.0;
    const LoopSample s = loop.Step(ref, 0.0);
    const double e = s.wheel->omega_machine_rad_s() - ref;
    if (t >= 1.0 && t < 2.0) early.push_back(e);
    if (t >= 9.0) late.push_back(e);
  }
  return {StdDev(early), StdDev(late)};
}

// ch4a §3.3: published gains designed on J_W = 0.1243, run on a plant with the Table 4.2 J_W =
// 0.464 and 0.9 ms dead time, are unstable: the 832 rad/s oscillation grows (~e^(1.1 t)).
TEST(SingleWheelLoop, PublishedGainsOnTableHubInertiaGrowUnstable) {
  for (auto kind : {control::ControllerKind::kLq, control::ControllerKind::kLqi}) {
    const Envelope env = RunLoop(0.464, kind, 0.2e-3, 0.7e-3);
    EXPECT_GT(env.late, 100.0 * env.early) << control::ToString(kind) << " early " << env.early << " late " << env.late;
  }
}

// The same gains on the plant they were designed for settle, with the same dead times.
TEST(SingleWheelLoop, PublishedGainsOnDesignPlantSettle) {
  for (auto kind : {control::ControllerKind::kPi, control::ControllerKind::kLq, control::ControllerKind::kLqi}) {
    const Envelope env = RunLoop(0.1243, kind, 0.2e-3, 0.7e-3);
    EXPECT_LT(env.late, 1e-6) << control::ToString(kind);
  }
}

// ... and on the 0.464 plant without dead times (same section: stable without delay).
TEST(SingleWheelLoop, MismatchWithoutDeadTimeStaysStable) {
  const Envelope env = RunLoop(0.464, control::ControllerKind::kLqi, 0.0, 0.0);
  EXPECT_LT(env.late, 1e-3);
}

}  // namespace
}  // namespace velbench::bench
