// SPDX-License-Identifier: Apache-2.0
#pragma once
// The driver who follows a drive cycle in forward mode (street model, roller dynamometer): a PI
// speed follower with feed-forward of the reference acceleration, reading the trace ahead
// (PreviewedTrace), and the physical pedal map that turns the moment it wants at the wheels into
// an accelerator pedal (motor torque within its torque/power limits) or a brake pedal (blended:
// regeneration first within f_regen and the motor limits, the rest by the hydraulic brakes, whose
// pressure follows the pedal with the booster's time constant). The feed-forward of the
// resistances (what moment the acceleration needs) is the caller's: the street car and the car on
// the rollers meet different ones.
//
// Usage, once per load interval:
//   CycleDriver driver(vehicle, cycle, load_dt, brake_moment_per_pa_nm);
//   const double a_cmd = driver.Demand(t, v_ref, a_ref, v);          // m/s^2
//   const double m_req = (m lambda a_cmd + resistances) * r_e;        // the caller's feed-forward
//   const PedalCommand c = driver.Pedals(m_req, t_max, v, CycleDriver::Standstill(v_ref, a_ref, v));
//   const double p_brake = driver.EndInterval(c.saturated, c.brake);  // Pa

#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/cycle_trace.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

struct PedalCommand {
  double pedal = 0.0;                 ///< accelerator 0..1
  double brake = 0.0;                 ///< brake pedal 0..1
  double powertrain_moment_nm = 0.0;  ///< at the wheels, both driven wheels (< 0: regeneration)
  bool saturated = false;             ///< a pedal at its stop (the speed integral holds)
};

class CycleDriver {
 public:
  /// `interval_s`: the load interval the driver acts at; `brake_moment_per_pa_nm`: the
  /// friction-brake moment per pascal of the wheels the driver brakes with.
  CycleDriver(const VehicleParams& vehicle, const io::DriveCycle& cycle, double interval_s,
              double brake_moment_per_pa_nm);

  /// The car and the reference stand (or are about to): the driver holds the car on the brake.
  static bool Standstill(double v_ref_m_s, double a_ref_m_s2, double v_m_s) {
    return v_ref_m_s <= 0.0 && v_m_s < 0.5 && a_ref_m_s2 <= 0.0;
  }
  /// The acceleration the driver asks for at t: the (previewed) reference acceleration plus PI on
  /// the speed error. `v_ref`, `a_ref`: the trace itself at t (used when the preview is off).
  double Demand(double t_s, double v_ref_m_s, double a_ref_m_s2, double v_m_s);
  /// The physical pedal map for `m_req_nm` at the wheels with the motor's largest torque now.
  PedalCommand Pedals(double m_req_nm, double t_max_nm, double v_m_s, bool standstill) const;
  /// Ends the interval: the speed error is integrated unless a pedal saturated, and the brake
  /// pressure follows the brake pedal (first order). Returns the pressure (Pa).
  double EndInterval(bool saturated, double brake);

  double brake_capacity_nm() const { return brake_capacity_nm_; }  ///< brake moment at full pedal
  double brake_pressure_pa() const { return brake_pressure_pa_; }

 private:
  DriverParams d_;
  PowertrainParams pt_;
  double ratio_, max_pressure_pa_, brake_capacity_nm_;
  PreviewedTrace preview_;
  double interval_s_, brake_alpha_;
  double integral_ = 0.0, error_ = 0.0, brake_pressure_pa_ = 0.0;
};

}  // namespace velbench::vehicle
