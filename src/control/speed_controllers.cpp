// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/speed_controllers.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

#include "velbench/core/zoh.hpp"

namespace velbench::control {

const char* ToString(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kPi:
      return "PI";
    case ControllerKind::kLq:
      return "LQ";
    case ControllerKind::kLqi:
      return "LQI";
  }
  return "?";
}

ControllerKind ParseControllerKind(const std::string& name) {
  std::string upper = name;
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (upper == "PI") return ControllerKind::kPi;
  if (upper == "LQ") return ControllerKind::kLq;
  if (upper == "LQI") return ControllerKind::kLqi;
  throw std::invalid_argument("unknown controller '" + name + "' (expected PI, LQ or LQI)");
}

PiSpeedController::PiSpeedController(const PiGains& gains, double step_s, MomentLimit limit)
    : gains_(gains), step_s_(step_s), limit_(limit) {
  if (!(step_s > 0.0)) throw std::invalid_argument("controller step must be positive");
}

double PiSpeedController::Update(double omega_ref_rad_s, double omega_meas_rad_s) {
  last_meas_ = omega_meas_rad_s;
  const double e = omega_ref_rad_s - omega_meas_rad_s;
  const double unlimited = gains_.kp * e + gains_.ki * integral_;
  const double u = limit_.Clamp(unlimited);
  // Conditional integration: hold the integral while saturated and the error drives further out.
  const bool saturated = u != unlimited;
  if (!saturated || (unlimited > 0.0) != (e > 0.0)) integral_ += step_s_ * e;
  return u;
}

DiscreteObserver::DiscreteObserver(const PlantModel& model, const Vector5d& L, double step_s) {
  Eigen::MatrixXd b(5, 2);
  b.col(0) = model.B1;
  b.col(1) = L;
  const auto [phi, gamma] = core::ZohDiscretize(model.A - L * model.C, b, step_s);
  phi_ = phi;
  gamma_u_ = gamma.col(0);
  gamma_y_ = gamma.col(1);
}

LqSpeedController::LqSpeedController(const PlantModel& model, const LqDesign& design, double step_s, MomentLimit limit)
    : design_(design), limit_(limit), observer_(model, design.L, step_s) {}

double LqSpeedController::Update(double omega_ref_rad_s, double omega_meas_rad_s) {
  const double u = limit_.Clamp(-(design_.K * observer_.estimate())(0, 0) + design_.F * omega_ref_rad_s);
  observer_.Update(u, omega_meas_rad_s);
  return u;
}

LqiSpeedController::LqiSpeedController(const PlantModel& model, const LqiDesign& design, double step_s,
                                       MomentLimit limit)
    : design_(design), step_s_(step_s), limit_(limit), observer_(model, design.L, step_s) {
  if (!(step_s > 0.0)) throw std::invalid_argument("controller step must be positive");
}

double LqiSpeedController::Update(double omega_ref_rad_s, double omega_meas_rad_s) {
  const double unlimited =
      -(design_.K_x * observer_.estimate())(0, 0) - design_.K_xi * xi_ + design_.F * omega_ref_rad_s;
  const double u = limit_.Clamp(unlimited);
  const double e = omega_meas_rad_s - omega_ref_rad_s;  // xi' = y - w_ref; u grows with -xi
  const bool saturated = u != unlimited;
  if (!saturated || (unlimited > 0.0) == (e > 0.0)) xi_ += step_s_ * e;
  observer_.Update(u, omega_meas_rad_s);
  return u;
}

}  // namespace velbench::control
