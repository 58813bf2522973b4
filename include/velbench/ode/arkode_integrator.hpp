// SPDX-License-Identifier: Apache-2.0
#pragma once
// Adaptive reference integration of dx/dt = f(t, x) with SUNDIALS ARKODE (ARKStep).
// Explicit Runge-Kutta for non-stiff models (the bench plant), implicit DIRK with a dense
// Newton solver for stiff ones (tire relaxation at low speed). Used by tests as the reference
// the fixed-step models are checked against, and offline where stiffness needs it; never in
// the 10 kHz loop.
//
// Usage:
//   ArkodeIntegrator ode(5, [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {...});
//   ode.Reset(0.0, x0);
//   Eigen::VectorXd x1 = ode.AdvanceTo(1e-4);   // stops exactly at t (inputs may jump there)

#include <Eigen/Core>
#include <functional>
#include <memory>

namespace velbench::ode {

struct ArkodeOptions {
  enum class Method { kExplicit, kImplicit } method = Method::kExplicit;
  double relative_tolerance = 1e-12;
  double absolute_tolerance = 1e-12;
  long max_steps_per_call = 1000000;
};

struct ArkodeSummary {
  long steps = 0;
  long rhs_evaluations = 0;
};

class ArkodeIntegrator {
 public:
  using Rhs = std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx)>;
  ArkodeIntegrator(int states, Rhs rhs, ArkodeOptions options = {});
  ~ArkodeIntegrator();
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;

  void Reset(double t0, const Eigen::VectorXd& x0);
  /// Integrates to t_s (> current time) and returns x(t_s). Throws std::runtime_error on failure.
  Eigen::VectorXd AdvanceTo(double t_s);
  double time() const { return t_; }
  ArkodeSummary Summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
};

}  // namespace velbench::ode
