// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/cycle_driver.hpp"

#include <algorithm>
#include <cmath>

#include "velbench/vehicle/powertrain.hpp"

namespace velbench::vehicle {

CycleDriver::CycleDriver(const VehicleParams& v, const io::DriveCycle& cycle, double interval_s,
                         double brake_moment_per_pa_nm)
    : d_(v.driver),
      pt_(v.powertrain),
      ratio_(v.driveline.total_ratio()),
      max_pressure_pa_(v.brake.max_pressure_pa),
      brake_capacity_nm_(brake_moment_per_pa_nm * v.brake.max_pressure_pa),
      preview_(cycle, v.driver.preview_window_s),
      interval_s_(interval_s),
      brake_alpha_(1.0 - std::exp(-interval_s / v.brake.pressure_time_constant_s)) {}

double CycleDriver::Demand(double t, double v_ref, double a_ref, double v) {
  const double v_driver = preview_.active() ? preview_.Speed(t) : v_ref;
  const double a_driver = preview_.active() ? preview_.Acceleration(t + 0.5 * interval_s_) : a_ref;
  error_ = v_driver - v;
  return a_driver + d_.kp_per_s * error_ + d_.ki_per_s2 * integral_;
}

PedalCommand CycleDriver::Pedals(double m_req, double t_max, double v, bool standstill) const {
  PedalCommand c;
  if (standstill) {
    c.brake = 0.3;
  } else if (m_req >= 0.0) {
    const double motor_t = m_req / (ratio_ * pt_.gear_efficiency);
    c.pedal = t_max > 0.0 ? std::min(1.0, motor_t / t_max) : 0.0;
    c.saturated = motor_t >= t_max;
    c.powertrain_moment_nm = c.pedal * t_max * ratio_ * pt_.gear_efficiency;
  } else {
    const double demand = -m_req;
    const double regen_cap = t_max * ratio_ / pt_.gear_efficiency;
    const double regen = std::min(demand * RegenFactor(pt_, v), regen_cap);
    c.powertrain_moment_nm = -regen;
    c.brake = std::min(1.0, (demand - regen) / brake_capacity_nm_);
    c.saturated = c.brake >= 1.0;
  }
  return c;
}

double CycleDriver::EndInterval(bool saturated, double brake) {
  if (!saturated) integral_ += interval_s_ * error_;
  brake_pressure_pa_ += (brake * max_pressure_pa_ - brake_pressure_pa_) * brake_alpha_;
  return brake_pressure_pa_;
}

}  // namespace velbench::vehicle
