// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/virtual_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "velbench/core/friction_brake.hpp"
#include "velbench/vehicle/powertrain.hpp"

namespace velbench::vehicle {

VirtualVehicle::VirtualVehicle(const VehicleParams& v, double initial_speed_m_s)
    : p_(v),
      rolling_(v.rolling, v.ambient_K),
      r_(v.driveline.wheel_radius_m),
      ratio_(v.driveline.total_ratio()),
      mass_factor_(RotationalMassFactor(v.body, v.driveline)),
      v_(initial_speed_m_s) {}

double VirtualVehicle::PedalTorque(double pedal) const {
  return std::clamp(pedal, 0.0, 1.0) * MaxMotorTorque(p_.powertrain, ratio_ * v_ / r_);
}

void VirtualVehicle::Step(const VirtualVehicleInputs& in, double dt) {
  const auto& pt = p_.powertrain;
  // The motor delivers what it can at this speed; the gear loses eta_g in either direction.
  const double t_max = MaxMotorTorque(pt, ratio_ * v_ / r_);
  const double motor = std::clamp(in.motor_torque_nm, -t_max, t_max);
  drive_moment_nm_ = motor >= 0.0 ? motor * ratio_ * pt.gear_efficiency : motor * ratio_ / pt.gear_efficiency;
  const double direction = core::FrictionBrakeDirection(v_ / r_);
  const double pressure = std::max(0.0, in.brake_pressure_pa);
  const double front = 2.0 * pressure * p_.brake.front_torque_per_pa_nm;
  const double rear = 2.0 * pressure * p_.brake.rear_torque_per_pa_nm;
  brake_driven_nm_ = p_.driveline.front_wheel_drive ? front : rear;
  const AxleLoads loads = StraightAxleLoads(p_.body, 0.0, in.slope_rad);
  // Rolling resistance only opposes motion; at standstill it is a reaction (as in the street model).
  const double f_roll = rolling_.Step(loads, v_, dt) * std::tanh(v_ / 0.05);
  const double f = drive_moment_nm_ / r_ - (front + rear) * direction / r_ - AeroDrag(p_.body, v_) - f_roll -
                   GradeResistance(p_.body, in.slope_rad);
  const double v_next = std::max(0.0, v_ + dt * f / (p_.body.mass_kg * mass_factor_));  // no reversing
  distance_m_ += 0.5 * (v_ + v_next) * dt;
  v_ = v_next;
}

}  // namespace velbench::vehicle
