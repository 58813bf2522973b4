// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/moment_controller.hpp"

#include <stdexcept>

namespace velbench::control {

MomentController::MomentController(const MomentControllerParams& params, double step_s)
    : params_(params), step_s_(step_s) {
  if (!(step_s > 0.0)) throw std::invalid_argument("moment controller step must be positive");
  if (!(params.max_drive_moment_nm > 0.0)) throw std::invalid_argument("drive moment limit must be > 0");
  if (params.k_FF < 0.0 || params.k_I_per_s < 0.0) throw std::invalid_argument("moment controller gains must be >= 0");
}

}  // namespace velbench::control
