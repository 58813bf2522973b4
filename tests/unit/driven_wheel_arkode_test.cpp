// SPDX-License-Identifier: Apache-2.0
// The exact ZOH discretisation of drive lag + plant against an adaptive ARKODE integration of the
// continuous model (issue: "ZOH plant against the ARKODE reference over a 2 s torque-step
// scenario: max speed error below 1e-6 rad/s").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "velbench/bench/driven_wheel.hpp"
#include "velbench/ode/arkode_integrator.hpp"

namespace velbench::bench {
namespace {

struct Inputs {
  double moment_ref, side, friction;
};

// Torque steps on all three inputs within 2 s.
Inputs ScenarioInputs(double t) {
  Inputs in{0.0, 0.0, 0.0};
  if (t >= 0.05) in.moment_ref = 400.0;
  if (t >= 0.6) in.moment_ref = -250.0;
  if (t >= 1.3) in.moment_ref = 800.0;
  if (t >= 0.3) in.side = 150.0;
  if (t >= 1.0) in.side = -200.0;
  if (t >= 0.8) in.friction = 4.0;
  return in;
}

TEST(DrivenWheel, ZohMatchesArkodeReferenceOverTorqueSteps) {
  const double step = 1e-4;
  const auto plant = ThreeMassPlant<double>::FromTable(ThreeMassParams{});
  DrivenWheel wheel(plant, DriveLagParams{}, step);
  const auto model = DrivenWheel::ContinuousModel(plant, DriveLagParams{});
  const auto& a = model.first;  // not a structured binding: clang 14 (clang-tidy) cannot capture those in a lambda
  const auto& b = model.second;
  Inputs held{0, 0, 0};
  ode::ArkodeIntegrator ode(6, [&](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    dx = a * x + b * Eigen::Vector3d(held.moment_ref, held.side, held.friction);
  });
  ode.Reset(0.0, Eigen::VectorXd::Zero(6));
  double max_speed_error = 0.0, max_speed = 0.0;
  const int steps = 20000;  // 2 s
  for (int k = 0; k < steps; ++k) {
    held = ScenarioInputs(k * step);  // inputs change only at sample instants
    wheel.Step(held.moment_ref, held.side, held.friction);
    const Eigen::VectorXd ref = ode.AdvanceTo((k + 1) * step);
    for (int s : {1 + kOmegaM, 1 + kOmegaW, 1 + kOmegaSx}) {
      max_speed_error = std::max(max_speed_error, std::abs(wheel.state()(s) - ref(s)));
      max_speed = std::max(max_speed, std::abs(ref(s)));
    }
  }
  EXPECT_GT(max_speed, 50.0);  // the scenario does move the plant
  EXPECT_LT(max_speed_error, 1e-6) << "max speed " << max_speed;
}

TEST(DrivenWheel, DriveLagIsFirstOrderWithAlphaT) {
  // Drive lag alone: M_M(t) = u (1 - exp(-alpha_t t)) after a step (eq. 4.5).
  DrivenWheel wheel(ThreeMassPlant<double>::FromTable(ThreeMassParams{}), DriveLagParams{1800.0}, 1e-4);
  for (int k = 0; k < 10; ++k) wheel.Step(100.0, 0.0, 0.0);
  EXPECT_NEAR(wheel.machine_moment_nm(), 100.0 * (1.0 - std::exp(-1800.0 * 1e-3)), 1e-9);
}

}  // namespace
}  // namespace velbench::bench
