// SPDX-License-Identifier: Apache-2.0
#pragma once
// The car around the bench when the bench daemon runs (issue 6): one step at a time, driven by
// what the car says on CAN — the motor torque request (or, without one, the accelerator pedal
// through the powertrain map) and the brake pressure — it gives the bench its references: the
// driven wheels' speed, the powertrain moment at the wheels M_drive,ref and the friction-brake
// moment on the driven wheels.
//
// The vehicle is the street model's (LongitudinalVehicle: eq. 2.2 with the same road-load blocks,
// rolling resistance with its tire temperature) with rolling wheels (WheelModel::kRolling,
// omega = V / r_e): the transient tire slip of the street model's forward mode is left out here,
// since a real-time step must be cheap and bounded and the daemon's references are followed by
// the bench's own speed loops anyway. Around it: the motor's torque limit and the gear
// efficiency, and the brakes as pressure x torque per pascal per wheel (BrakeParams).
//
// Usage:
//   VirtualVehicle car(vehicle);
//   car.Step({.motor_torque_nm = 80.0, .brake_pressure_pa = 0.0}, 1e-3);
//   double w_ref = car.wheel_speed_rad_s(), m_ref = car.drive_moment_nm();

#include "velbench/vehicle/longitudinal_vehicle.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

struct VirtualVehicleInputs {
  double motor_torque_nm = 0.0;    ///< at the motor shaft, from the VCU's request (> 0 traction)
  double brake_pressure_pa = 0.0;  ///< hydraulic pressure at the calipers
  double slope_rad = 0.0;
};

class VirtualVehicle {
 public:
  explicit VirtualVehicle(const VehicleParams& vehicle, double initial_speed_m_s = 0.0);

  /// Motor torque for an accelerator pedal 0..1 at the current speed: the street model's map,
  /// pedal x the largest torque (peak torque, then peak power).
  double PedalTorque(double pedal) const;

  /// The road load at the current speed, then the vehicle over dt (both every step).
  void Step(const VirtualVehicleInputs& in, double dt_s);

  double speed_m_s() const { return car_.speed_m_s(); }
  double wheel_speed_rad_s() const { return car_.driven_wheel_speed_rad_s(); }
  double drive_moment_nm() const { return drive_moment_nm_; }  ///< both driven wheels, at the wheels
  double brake_moment_nm() const { return brake_driven_nm_; }  ///< magnitude, both driven wheels
  double distance_m() const { return car_.distance_m(); }
  const LongitudinalVehicle& vehicle() const { return car_; }

 private:
  LongitudinalVehicle car_;
  double r_, ratio_;
  double drive_moment_nm_ = 0.0, brake_driven_nm_ = 0.0;
};

}  // namespace velbench::vehicle
