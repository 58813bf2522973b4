// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench controller of the driven axle: one speed controller per wheel (PI, LQ or LQI; each
// with its own observer and integrator) and, for LQI*, the driving-moment loop of eq. 4.30.
// The two loops act on different actuators (speed loops -> loading machines, moment loop ->
// powertrain moment request) and interact only through the plant (spec ch4b §3.3). Without the
// moment loop the powertrain gets the reference drive moment unchanged. Which loops a kind runs
// is its row in the controller registry (controller_registry.hpp).
//
// Usage:
//   AxleController ctl(AxleControllerKind::kLqiStar, gains, limits, moment, 1e-4);
//   AxleCommands cmd = ctl.Update(refs, omega_meas, hub_moment_sum_nm);

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "velbench/bench/safety_monitor.hpp"
#include "velbench/control/bench_controllers.hpp"
#include "velbench/control/controller_kind.hpp"
#include "velbench/control/controller_registry.hpp"
#include "velbench/control/moment_controller.hpp"
#include "velbench/control/speed_controllers.hpp"

namespace velbench::control {

struct AxleReferences {
  std::array<double, 2> omega_ref_rad_s{0.0, 0.0};
  double drive_moment_ref_nm = 0.0;  ///< M_drive,ref (total, at the differential output)
};

class AxleController {
 public:
  AxleController(AxleControllerKind kind, const BenchControllers& gains, const AxleLimits& limits,
                 const MomentControllerParams& moment, double step_s);

  bench::AxleCommands Update(const AxleReferences& ref, const std::array<double, 2>& omega_meas_rad_s,
                             double hub_moment_sum_nm) {
    bench::AxleCommands cmd;
    for (int s = 0; s < 2; ++s) {
      cmd.machine_moment_nm[s] = speed_[s]->Update(ref.omega_ref_rad_s[s], omega_meas_rad_s[s]);
    }
    cmd.drive_moment_nm = moment_ ? moment_->Update(ref.drive_moment_ref_nm, hub_moment_sum_nm)
                                  : drive_limit_.Clamp(ref.drive_moment_ref_nm);
    return cmd;
  }

  AxleControllerKind kind() const { return kind_; }
  const SpeedController& speed_controller(int side) const { return *speed_[side]; }
  double moment_integral_nms() const { return moment_ ? moment_->integral_nms() : 0.0; }

 private:
  AxleControllerKind kind_;
  std::array<std::unique_ptr<SpeedController>, 2> speed_;
  std::optional<MomentController> moment_;
  MomentLimit drive_limit_;
};

}  // namespace velbench::control
