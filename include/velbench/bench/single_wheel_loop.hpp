#pragma once
// One driven side in closed loop, in lockstep simulated time (read -> update -> write):
//
//   w_ref --> SpeedController --u--> DeadTime T_d --> DrivenWheel (lag + plant) --w_M-->
//                  ^                                                                  |
//                  +------ y = Encoder(DeadTime T_m (w_M)) <--------------------------+
//
// Usage:
//   SingleWheelLoop loop(params, controller);     // controller outlives the loop
//   for (...) { auto s = loop.Step(w_ref, side_moment); }

#include "velbench/bench/driven_wheel.hpp"
#include "velbench/bench/encoder.hpp"
#include "velbench/control/speed_controllers.hpp"
#include "velbench/core/dead_time.hpp"

namespace velbench::bench {

struct LoopParams {
  ThreeMassParams plant;
  DriveLagParams drive;
  double T_d_s = 0.2e-3;  ///< drive dead time (ch4a §3.6)
  double T_m_s = 0.7e-3;  ///< measurement dead time
  EncoderParams encoder;
  double step_s = 1e-4;   ///< loop period (10 kHz)
};

struct LoopSample {
  double omega_ref_rad_s;
  double omega_meas_rad_s;   ///< what the controller saw
  double moment_ref_nm;      ///< controller output u
  const DrivenWheel* wheel;  ///< true states after the step
};

class SingleWheelLoop {
 public:
  SingleWheelLoop(const LoopParams& params, control::SpeedController& controller);

  /// One control period: the controller reads y[k], commands u[k]; the plant advances to k+1.
  LoopSample Step(double omega_ref_rad_s, double side_moment_nm, double friction_moment_nm = 0.0,
                  double measurement_noise_rad_s = 0.0) {
    const double u = controller_.Update(omega_ref_rad_s, measured_ + measurement_noise_rad_s);
    wheel_.Step(drive_delay_.Step(u), side_moment_nm, friction_moment_nm);
    measured_ = encoder_.Step(measurement_delay_.Step(wheel_.omega_machine_rad_s()));
    return {omega_ref_rad_s, measured_, u, &wheel_};
  }

  const DrivenWheel& wheel() const { return wheel_; }

 private:
  control::SpeedController& controller_;
  DrivenWheel wheel_;
  core::DeadTime drive_delay_;
  core::DeadTime measurement_delay_;
  Encoder encoder_;
  double measured_ = 0.0;
};

}  // namespace velbench::bench
