// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/energy_meter.hpp"

#include <algorithm>
#include <cmath>

#include "velbench/vehicle/result_checks.hpp"

namespace velbench::vehicle {

EnergyMeter::EnergyMeter(const VehicleParams& v, double step_s, const EnergyMeterOptions& o)
    : pt_(v.powertrain),
      split_braking_(o.split_braking),
      h_(step_s),
      load_every_(std::max(1LL, std::llround(std::max(o.load_step_s, step_s) / step_s))),
      battery_every_(std::max(1LL, std::llround(std::max(o.battery_step_s, step_s) / step_s))),
      battery_(v.battery, v.initial_soc, v.ambient_K),
      b_(battery_.StepPower(0.0, 0.0)) {  // the state at t = 0, for the first records
  RequireChargedBattery(v);
  stats_.min_soc = stats_.max_soc = b_.soc;
}

void EnergyMeter::Finish() {
  CloseLoadInterval();
  if (battery_time_ > 0.0) CloseBatteryInterval();
}

void EnergyMeter::CloseLoadInterval() {
  if (block_time_ <= 0.0) return;
  // Wheel energy and distance are booked per interval too (the per-step sums, grouped).
  e_.wheel_j += block_energy_;
  (block_energy_ >= 0.0 ? e_.wheel_traction_j : e_.wheel_braking_j) += block_energy_;
  stats_.distance_m += block_v_;  // left rectangle of V over the steps
  const PowerFlow flow =
      ComputePowerFlow(pt_, block_energy_ / block_time_, block_v_ / block_time_, motor_w_, split_braking_);
  if (flow.regen_limited) ++stats_.regen_limited_intervals;
  e_.loss_gear_j += flow.loss_gear_w * block_time_;
  e_.loss_motor_j += flow.loss_motor_w * block_time_;
  e_.loss_inverter_j += flow.loss_inverter_w * block_time_;
  e_.loss_brake_j += flow.loss_brake_w * block_time_;
  e_.aux_j += flow.aux_w * block_time_;
  e_.regen_j += std::max(0.0, -flow.dc_w) * block_time_;
  battery_power_sum_ += flow.battery_w * block_time_;
  battery_time_ += block_time_;
  battery_count_ += load_every_;
  block_energy_ = block_time_ = block_v_ = 0.0;
}

void EnergyMeter::CloseBatteryInterval() {
  const double p_mean = battery_power_sum_ / battery_time_;
  b_ = battery_.StepPower(p_mean, battery_time_);
  if (b_.voltage_limited) {
    ++stats_.voltage_limited_intervals;
    e_.unserved_j += (p_mean - b_.power_w) * battery_time_;
  }
  e_.terminal_j += b_.power_w * battery_time_;
  e_.loss_battery_j += b_.loss_w * battery_time_;
  e_.battery_j += (b_.power_w + b_.loss_w) * battery_time_;
  stats_.min_voltage_v = std::min(stats_.min_voltage_v, b_.voltage_v);
  stats_.max_voltage_v = std::max(stats_.max_voltage_v, b_.voltage_v);
  stats_.max_current_a = std::max(stats_.max_current_a, b_.current_a);
  stats_.min_current_a = std::min(stats_.min_current_a, b_.current_a);
  stats_.min_soc = std::min(stats_.min_soc, b_.soc);
  stats_.max_soc = std::max(stats_.max_soc, b_.soc);
  battery_power_sum_ = battery_time_ = 0.0;
  battery_count_ = 0;
}

}  // namespace velbench::vehicle
