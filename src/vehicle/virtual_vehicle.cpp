// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/virtual_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "velbench/vehicle/powertrain.hpp"

namespace velbench::vehicle {

VirtualVehicle::VirtualVehicle(const VehicleParams& v, double initial_speed_m_s)
    : car_(v, {.wheels = WheelModel::kRolling}, initial_speed_m_s),
      r_(v.driveline.wheel_radius_m),
      ratio_(v.driveline.total_ratio()) {}

double VirtualVehicle::PedalTorque(double pedal) const {
  return std::clamp(pedal, 0.0, 1.0) * MaxMotorTorque(car_.vehicle().powertrain, ratio_ * car_.speed_m_s() / r_);
}

void VirtualVehicle::Step(const VirtualVehicleInputs& in, double dt) {
  const VehicleParams& p = car_.vehicle();
  const auto& pt = p.powertrain;
  // The motor delivers what it can at this speed; the gear loses eta_g in either direction.
  const double t_max = MaxMotorTorque(pt, ratio_ * car_.speed_m_s() / r_);
  const double motor = std::clamp(in.motor_torque_nm, -t_max, t_max);
  drive_moment_nm_ = motor >= 0.0 ? motor * ratio_ * pt.gear_efficiency : motor * ratio_ / pt.gear_efficiency;
  const double pressure = std::max(0.0, in.brake_pressure_pa);
  const double front = 2.0 * pressure * p.brake.front_torque_per_pa_nm;
  const double rear = 2.0 * pressure * p.brake.rear_torque_per_pa_nm;
  brake_driven_nm_ = p.driveline.front_wheel_drive ? front : rear;
  car_.UpdateRoadLoad(in.slope_rad, 0.0, dt);
  car_.Step({.drive_moment_nm = drive_moment_nm_, .brake_front_nm = front, .brake_rear_nm = rear}, dt);
}

}  // namespace velbench::vehicle
