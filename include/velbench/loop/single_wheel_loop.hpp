// SPDX-License-Identifier: Apache-2.0
#pragma once
// One driven side in closed loop, in lockstep simulated time (read -> update -> write):
// the controller reads y[k], commands u[k]; the simulated wheel advances to k+1.
//
// Usage:
//   SingleWheelLoop loop(params, controller);     // controller outlives the loop
//   for (...) { auto s = loop.Step(w_ref, side_moment); }

#include "velbench/bench/simulated_wheel.hpp"
#include "velbench/control/speed_controllers.hpp"

namespace velbench::loop {

struct LoopSample {
  double omega_ref_rad_s;
  double omega_meas_rad_s;          ///< what the controller saw
  double moment_ref_nm;             ///< controller output u
  const bench::DrivenWheel* wheel;  ///< true states after the step
};

class SingleWheelLoop {
 public:
  SingleWheelLoop(const bench::LoopParams& params, control::SpeedController& controller)
      : controller_(controller), wheel_(params) {}

  LoopSample Step(double omega_ref_rad_s, double side_moment_nm, double friction_moment_nm = 0.0,
                  double measurement_noise_rad_s = 0.0) {
    const double y = wheel_.measured_speed_rad_s() + measurement_noise_rad_s;
    const double u = controller_.Update(omega_ref_rad_s, y);
    wheel_.Step(u, side_moment_nm, friction_moment_nm);
    return {omega_ref_rad_s, y, u, &wheel_.wheel()};
  }

  const bench::DrivenWheel& wheel() const { return wheel_.wheel(); }

 private:
  control::SpeedController& controller_;
  bench::SimulatedWheel wheel_;
};

}  // namespace velbench::loop
