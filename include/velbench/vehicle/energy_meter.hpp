// SPDX-License-Identifier: Apache-2.0
#pragma once
// The energy booking of ch. 2.3 for a run of fixed steps: powertrain power at the wheels in, the
// loss chain (eq. 2.83) and the battery equivalent circuit out, multi-rate like the street model:
// the loss chain every `load_step_s` on the interval's mean wheel power and vehicle speed, the
// battery every `battery_step_s` on the mean terminal power (the time constants are 80 ms to
// minutes). Every watt is booked to one account, so StreetEnergy's balance closes exactly.
// Used by the street model and, on the bench's measured quantities, by the bench replay.
//
// Usage:
//   EnergyMeter meter(vehicle, 1e-3, {.split_braking = false});
//   for (...) meter.Step(m_drive * omega, speed_m_s, omega_motor);   // once per model step
//   meter.Finish();                                                    // books the open intervals
//   double e = meter.energy().battery_j, soc = meter.battery().soc;

#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/powertrain.hpp"
#include "velbench/vehicle/street_model.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

struct EnergyMeterOptions {
  double load_step_s = 0.01;
  double battery_step_s = 0.1;
  /// ComputePowerFlow's split_braking: true when negative wheel power still has to be split
  /// between regeneration and friction brakes (backward mode).
  bool split_braking = true;
};

struct EnergyMeterStats {
  double min_voltage_v = 1e300, max_voltage_v = 0.0, max_current_a = 0.0, min_current_a = 0.0;
  long long voltage_limited_intervals = 0;
  long long regen_limited_intervals = 0;  ///< loss-chain intervals whose braking exceeded the motor
  double distance_m = 0.0;
  double min_soc = 1e300, max_soc = -1e300;  ///< over the battery intervals (and the initial state)
};

class EnergyMeter {
 public:
  EnergyMeter(const VehicleParams& vehicle, double step_s, const EnergyMeterOptions& options);

  /// One model step. `motor_speed_rad_s` is taken as held over the loss-chain interval (its last
  /// value is used). `last_step` closes the open intervals (the run's final step). True when the
  /// step closed a loss-chain interval: energy(), battery() and stats() change only then.
  bool Step(double wheel_power_w, double speed_m_s, double motor_speed_rad_s, bool last_step = false) {
    block_energy_ += wheel_power_w * h_;
    block_time_ += h_;
    block_v_ += speed_m_s * h_;
    motor_w_ = motor_speed_rad_s;
    if (++load_phase_ == load_every_ || last_step) {
      load_phase_ = 0;
      CloseLoadInterval();
      if (battery_count_ >= battery_every_ || last_step) CloseBatteryInterval();
      return true;
    }
    return false;
  }
  /// Books what is open (an interrupted run), so the balance closes for the part that ran.
  void Finish();

  const StreetEnergy& energy() const { return e_; }
  const BatteryStep& battery() const { return b_; }  ///< after the last battery interval
  const EnergyMeterStats& stats() const { return stats_; }
  long long load_every() const { return load_every_; }

 private:
  void CloseLoadInterval();
  void CloseBatteryInterval();

  PowertrainParams pt_;
  bool split_braking_;
  double h_;
  long long load_every_, battery_every_;
  Battery battery_;
  BatteryStep b_;
  StreetEnergy e_;
  EnergyMeterStats stats_;
  long long load_phase_ = 0, battery_count_ = 0;
  double block_energy_ = 0.0, block_time_ = 0.0, block_v_ = 0.0, motor_w_ = 0.0;
  double battery_power_sum_ = 0.0, battery_time_ = 0.0;
};

}  // namespace velbench::vehicle
