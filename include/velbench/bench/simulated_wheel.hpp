// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated hardware of one driven side, behind the interface a real drive would have:
// write a moment reference, advance one period, read the measured machine speed and hub moment.
//
//   u --> DeadTime T_d --> DrivenWheel (drive lag + three-mass plant) --w_M--> DeadTime T_m --> Encoder --> y
//
// Usage:
//   SimulatedWheel wheel(params);
//   wheel.Step(u, side_moment_nm, friction_moment_nm);
//   double y = wheel.measured_speed_rad_s();

#include "velbench/bench/driven_wheel.hpp"
#include "velbench/bench/encoder.hpp"
#include "velbench/core/dead_time.hpp"

namespace velbench::bench {

struct LoopParams {
  ThreeMassParams plant;
  DriveLagParams drive;
  double T_d_s = 0.2e-3;  ///< drive dead time (ch4a §3.6)
  double T_m_s = 0.7e-3;  ///< measurement dead time
  EncoderParams encoder;
  double step_s = 1e-4;  ///< loop period (10 kHz)
};

class SimulatedWheel {
 public:
  explicit SimulatedWheel(const LoopParams& params);

  /// One period with the moment reference u held; M_Sx and M_F as in eq. 4.3. Always inline:
  /// twice per period of the 10 kHz loop (GCC's size estimate of the Eigen product keeps it out).
  [[gnu::always_inline]] void Step(double moment_ref_nm, double side_moment_nm, double friction_moment_nm) {
    wheel_.Step(drive_delay_.Step(moment_ref_nm), side_moment_nm, friction_moment_nm);
    measured_ = encoder_.Step(measurement_delay_.Step(wheel_.omega_machine_rad_s()));
  }

  /// Machine speed as the encoder reports it (delayed by T_m, quantised).
  double measured_speed_rad_s() const { return measured_; }
  /// Moment the powertrain delivers through the hub, from the hub torque sensor (CV-shaft
  /// moment, sign such that a driving powertrain reads positive; no sensor delay is modelled).
  double hub_drive_moment_nm() const { return -wheel_.hub_moment_nm(); }
  const DrivenWheel& wheel() const { return wheel_; }

 private:
  DrivenWheel wheel_;
  core::DeadTime drive_delay_;
  core::DeadTime measurement_delay_;
  Encoder encoder_;
  double measured_ = 0.0;
};

}  // namespace velbench::bench
