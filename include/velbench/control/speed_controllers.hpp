// SPDX-License-Identifier: Apache-2.0
#pragma once
// Discrete speed controllers for one driven side, run at the loop step (default 100 us).
//
// Discretisation (the dissertation gives none, ch4a §6): each continuous controller is
// discretised exactly with its inputs held over the step (zero-order hold), the same assumption
// the plant's discretisation makes:
//   observer  x_hat[k+1] = Phi_o x_hat[k] + Gamma_o [u[k]; y[k]],  (Phi_o, Gamma_o) = ZOH(A - L C, [B1 L])
//   integrator xi[k+1] = xi[k] + step * (y[k] - w_ref[k])      (exact for held inputs)
// so the discrete loop converges to the continuous design as the step shrinks, and the only
// extra lag is the hold itself (half a step, 50 us at 10 kHz, against a 0.9 ms dead-time budget).
// A discrete redesign (DARE) at 10 kHz would move the poles by less than the 1 % the published
// gains are quoted to, and would lose the link to the published numbers.
//
// The observer is driven by the moment actually commanded (after the limit), so that adding a
// saturation keeps the estimate right; integrators stop integrating in the direction that
// pushes further into a saturated limit (conditional-integration anti-windup).
//
// Usage:
//   LqiSpeedController lqi(model, PublishedLqi(), 1e-4);
//   double u = lqi.Update(w_ref, w_meas);     // once per step
//
// Update never allocates.

#include <Eigen/Core>
#include <limits>

#include "velbench/control/design.hpp"

namespace velbench::control {

/// The three speed-loop structures of ch. 4.3.2 by name, for code that builds one speed controller
/// by hand (the single-wheel tests). The bench's controllers are AxleControllerKind: the
/// controller registry (controller_registry.hpp); a new controller does not extend this enum.
enum class ControllerKind { kPi, kLq, kLqi };
const char* ToString(ControllerKind kind);
/// Parses "PI", "LQ", "LQI" (case-insensitive); throws std::invalid_argument otherwise.
ControllerKind ParseControllerKind(const std::string& name);

struct MomentLimit {
  double max_abs_nm = std::numeric_limits<double>::infinity();
  double Clamp(double u) const { return u > max_abs_nm ? max_abs_nm : (u < -max_abs_nm ? -max_abs_nm : u); }
};

class SpeedController {
 public:
  virtual ~SpeedController() = default;
  /// One step: returns the (limited) moment reference u[k] from w_ref[k] and y[k].
  virtual double Update(double omega_ref_rad_s, double omega_meas_rad_s) = 0;
  virtual void Reset() = 0;
  /// For status telemetry: the integrator (PI: int e dt, LQI: xi; LQ: 0), rad.
  virtual double integrator_state() const { return 0.0; }
  /// For status telemetry: the observer's machine speed (PI has none: the measurement), rad/s.
  virtual double observed_machine_speed_rad_s() const = 0;
};

class PiSpeedController final : public SpeedController {
 public:
  PiSpeedController(const PiGains& gains, double step_s, MomentLimit limit = {});
  double Update(double omega_ref_rad_s, double omega_meas_rad_s) override;
  void Reset() override { integral_ = 0.0; }
  double integrator_state() const override { return integral_; }
  double observed_machine_speed_rad_s() const override { return last_meas_; }

 private:
  PiGains gains_;
  double step_s_;
  MomentLimit limit_;
  double integral_ = 0.0;  // int(e) dt, rad
  double last_meas_ = 0.0;
};

/// Luenberger observer x_hat' = A x_hat + B1 u + L (y - C x_hat), discretised by ZOH.
class DiscreteObserver {
 public:
  DiscreteObserver(const PlantModel& model, const Vector5d& L, double step_s);
  void Update(double u, double y) { x_ = phi_ * x_ + gamma_u_ * u + gamma_y_ * y; }
  const Vector5d& estimate() const { return x_; }
  void Reset() { x_.setZero(); }

 private:
  Matrix5d phi_;
  Vector5d gamma_u_, gamma_y_;
  Vector5d x_ = Vector5d::Zero();
};

class LqSpeedController final : public SpeedController {
 public:
  LqSpeedController(const PlantModel& model, const LqDesign& design, double step_s, MomentLimit limit = {});
  double Update(double omega_ref_rad_s, double omega_meas_rad_s) override;
  void Reset() override { observer_.Reset(); }
  double observed_machine_speed_rad_s() const override { return observer_.estimate()[0]; }
  const Vector5d& estimate() const { return observer_.estimate(); }

 private:
  LqDesign design_;
  MomentLimit limit_;
  DiscreteObserver observer_;
};

class LqiSpeedController final : public SpeedController {
 public:
  LqiSpeedController(const PlantModel& model, const LqiDesign& design, double step_s, MomentLimit limit = {});
  double Update(double omega_ref_rad_s, double omega_meas_rad_s) override;
  void Reset() override {
    observer_.Reset();
    xi_ = 0.0;
  }
  double integrator_state() const override { return xi_; }
  double observed_machine_speed_rad_s() const override { return observer_.estimate()[0]; }
  const Vector5d& estimate() const { return observer_.estimate(); }
  double integral() const { return xi_; }

 private:
  LqiDesign design_;
  double step_s_;
  MomentLimit limit_;
  DiscreteObserver observer_;
  double xi_ = 0.0;  // int(y - w_ref) dt, rad
};

}  // namespace velbench::control
