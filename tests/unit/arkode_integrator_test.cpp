// SPDX-License-Identifier: Apache-2.0
#include "velbench/ode/arkode_integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace velbench::ode {
namespace {

TEST(ArkodeIntegrator, ExplicitMatchesExponentialDecay) {
  ArkodeIntegrator ode(1, [](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx = -3.0 * x; });
  ode.Reset(0.0, Eigen::VectorXd::Constant(1, 2.0));
  const Eigen::VectorXd x = ode.AdvanceTo(1.0);
  EXPECT_NEAR(x(0), 2.0 * std::exp(-3.0), 1e-11);
  EXPECT_GT(ode.Summary().steps, 0);
}

TEST(ArkodeIntegrator, ImplicitHandlesStiffSystem) {
  ArkodeOptions opt;
  opt.method = ArkodeOptions::Method::kImplicit;
  opt.relative_tolerance = 1e-8;
  opt.absolute_tolerance = 1e-10;
  // x' = -1e6 (x - cos t): stiff; x tracks cos t closely.
  ArkodeIntegrator ode(
      1, [](double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx(0) = -1e6 * (x(0) - std::cos(t)); }, opt);
  ode.Reset(0.0, Eigen::VectorXd::Constant(1, 1.0));
  const Eigen::VectorXd x = ode.AdvanceTo(2.0);
  EXPECT_NEAR(x(0), std::cos(2.0) + std::sin(2.0) * 1e-6, 1e-7);
  // An explicit method is limited to h < ~2.8e-6 by stability here: ~7e5 steps for 2 s.
  EXPECT_LT(ode.Summary().steps, 70000) << ode.Summary().steps;
}

TEST(ArkodeIntegrator, RejectsTimeGoingBackwards) {
  ArkodeIntegrator ode(1, [](double, const Eigen::VectorXd&, Eigen::VectorXd& dx) { dx.setZero(); });
  ode.Reset(1.0, Eigen::VectorXd::Zero(1));
  EXPECT_THROW(ode.AdvanceTo(0.5), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::ode
