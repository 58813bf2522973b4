// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/axle_controller.hpp"

#include <utility>

namespace velbench::control {

AxleController::AxleController(AxleControllerKind kind, const BenchControllers& gains, const AxleLimits& limits,
                               const MomentControllerParams& moment, double step_s)
    : kind_(kind), drive_limit_{limits.drive_moment_nm} {
  AxleLoops loops = FindController(kind).make(gains, limits, moment, step_s);
  speed_ = std::move(loops.speed);
  moment_ = loops.moment;
}

}  // namespace velbench::control
