// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/axle_controller.hpp"

#include <stdexcept>

namespace velbench::control {

const char* ToString(AxleControllerKind kind) {
  switch (kind) {
    case AxleControllerKind::kPi:
      return "PI";
    case AxleControllerKind::kLq:
      return "LQ";
    case AxleControllerKind::kLqi:
      return "LQI";
    case AxleControllerKind::kLqiStar:
      return "LQI*";
  }
  return "?";
}

AxleControllerKind ParseAxleControllerKind(const std::string& name) {
  try {
    if (name.size() > 1 && name.back() == '*' &&
        ParseControllerKind(name.substr(0, name.size() - 1)) == ControllerKind::kLqi) {
      return AxleControllerKind::kLqiStar;
    }
    switch (ParseControllerKind(name)) {
      case ControllerKind::kPi:
        return AxleControllerKind::kPi;
      case ControllerKind::kLq:
        return AxleControllerKind::kLq;
      case ControllerKind::kLqi:
        return AxleControllerKind::kLqi;
    }
  } catch (const std::invalid_argument&) {
  }
  throw std::invalid_argument("unknown controller '" + name + "' (expected PI, LQ, LQI or LQI*)");
}

AxleController::AxleController(AxleControllerKind kind, const BenchControllers& gains, const AxleLimits& limits,
                               const MomentControllerParams& moment, double step_s)
    : kind_(kind), drive_limit_{limits.drive_moment_nm} {
  const MomentLimit machine{limits.machine_moment_nm};
  for (auto& s : speed_) {
    switch (kind) {
      case AxleControllerKind::kPi:
        s = std::make_unique<PiSpeedController>(gains.pi, step_s, machine);
        break;
      case AxleControllerKind::kLq:
        s = std::make_unique<LqSpeedController>(gains.model, gains.lq, step_s, machine);
        break;
      case AxleControllerKind::kLqi:
      case AxleControllerKind::kLqiStar:
        s = std::make_unique<LqiSpeedController>(gains.model, gains.lqi, step_s, machine);
        break;
    }
  }
  if (kind == AxleControllerKind::kLqiStar) {
    MomentControllerParams p = moment;
    p.max_drive_moment_nm = limits.drive_moment_nm;
    moment_.emplace(p, step_s);
  }
}

}  // namespace velbench::control
