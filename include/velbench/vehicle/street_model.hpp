// SPDX-License-Identifier: Apache-2.0
#pragma once
// The street vehicle model of ch. 2: a speed trace in, wheel speeds, moments, powertrain losses
// and battery energy out. A loop over the cycle around the one vehicle model, LongitudinalVehicle
// (longitudinal_vehicle.hpp: eq. 2.2, the road load, the wheels), stepped at the model step.
//
//  backward (eq. 2.1-2.10, 2.78-2.83): the cycle's speed and acceleration give the driving
//    resistance F_d = F_A + F_R + F_C + m lambda* a; the driven wheels get M_drive = F_d r_e / 2;
//    quasi-static wheels (WheelModel::kQuasiStatic: the slip at which the tire transmits it) give
//    the wheel speeds, P_mech = sum M w, then the loss chain and the battery.
//  forward: a driver model (CycleDriver: PI speed follower with feed-forward) turns the speed
//    error into an accelerator pedal (motor torque within its torque/power limits) or a brake
//    pedal (blended: regeneration first within f_regen and the motor limits, the rest by the
//    hydraulic brakes); the vehicle speed follows from the tire forces (WheelModel::kTransientSlip:
//    transient Pacejka slip). This is the mode that produces the bench references (issue 5).
//
// Straight driving: the two wheels of an axle see the same load, moment and speed, so one wheel
// per axle is integrated and counted twice. Integration: every block runs at the fixed model
// step. The wheel/tire states (and the vehicle speed in forward mode) are integrated either with
// the linearly implicit (Rosenbrock) Euler method, stable at any step where the tire relaxation
// is stiff (|V|/sigma up to 600 1/s, wheel mode up to 540 rad/s) — the default — or, with
// `wheel_integrator = kArkode`, adaptively by SUNDIALS ARKODE (DIRK, dense Newton) within each
// step, the reference the fixed-step result is checked against. Multi-rate: the resistances,
// tire temperatures, driver, brakes and loss chain run every `load_step_s` (10 ms) on held values,
// the battery every `battery_step_s` (100 ms), each on the mean power of its interval, which keeps
// the energy exact (their time constants are 80 ms to minutes; the cycle's samples are 1 s apart).
//
// Usage:
//   StreetModel model(vehicle, {.mode = StreetOptions::Mode::kBackward, .step_s = 1e-3});
//   StreetSummary s = model.Run(io::LoadDriveCycle("wltc_class3b"), &series);

#include <string>
#include <vector>

#include "velbench/core/progress.hpp"
#include "velbench/core/stop_token.hpp"
#include "velbench/core/time_series.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/longitudinal_vehicle.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

/// Per-step references for the bench (forward mode): what the street car's driven wheels see.
struct ReferenceTrace {
  double step_s = 0.0;
  std::vector<double> omega_driven_rad_s;    ///< driven-wheel speed (both sides, straight driving)
  std::vector<double> powertrain_moment_nm;  ///< M_drive,ref: powertrain moment at the wheels, total
  std::vector<double> brake_moment_nm;       ///< friction brakes on the driven wheels, total magnitude
  std::vector<double> speed_m_s;             ///< vehicle speed
  std::vector<double> pedal;                 ///< accelerator pedal 0..1
  std::vector<double> soc;                   ///< battery state of charge
};

/// Level 3 (ch. 5 §4): the motor moment from an identified model (the NARX of ch. 5 §6) instead
/// of the physical pedal map. Stepped once per load interval, which must equal its sample period.
class MotorMomentModel {
 public:
  virtual ~MotorMomentModel() = default;
  virtual double sample_period_s() const = 0;
  /// The motor moment (N·m, < 0: regeneration) for the driver's pedal (0..1), the vehicle speed
  /// and the mean driven-wheel speed of this sample.
  virtual double Step(double pedal, double speed_m_s, double wheel_speed_rad_s) = 0;
};

struct StreetOptions {
  enum class Mode { kBackward, kForward };
  using WheelIntegrator = vehicle::WheelIntegrator;
  Mode mode = Mode::kBackward;
  double step_s = 1e-3;
  WheelIntegrator wheel_integrator = WheelIntegrator::kFixed;
  double record_interval_s = 0.1;  ///< time-series rows (0: none)
  /// The battery equivalent circuit (time constants >= 13 s) runs at this interval on the mean
  /// terminal power of the interval (or at the model step if that is longer).
  double battery_step_s = 0.1;
  /// Driving resistances, driver, brakes and the loss chain run at this interval (held in
  /// between; the wheel/tire states run at every step). 0: every step.
  double load_step_s = 0.01;
  const core::StopFlag* stop = nullptr;     ///< polled every step; the run ends early when set
  ReferenceTrace* references = nullptr;     ///< filled every step when set
  MotorMomentModel* motor_model = nullptr;  ///< forward mode: level 3 (nullptr: physical map)
  core::ProgressSink* progress = nullptr;
};

/// The options of `velbench replay --model street --mode M --integrator I` (velbench.run_street,
/// a sweep's street points): mode "backward" or "forward", integrator "fixed" or "arkode"; the rest
/// default. Throws std::invalid_argument "mode must be backward or forward" ("integrator must be ...").
StreetOptions StreetOptionsFromText(const std::string& mode, const std::string& integrator = "fixed");

/// StreetOptions::record_interval_s for rows at `rate_hz` (> 0), not closer than the model step.
double StreetRecordInterval(double rate_hz, double step_s);

/// Energies over the run (J). Balance: battery_j = wheel_j + every loss_*_j + aux_j.
struct StreetEnergy {
  double wheel_j = 0.0;                                  ///< integral of P_mech (powertrain power at the wheels)
  double wheel_traction_j = 0.0, wheel_braking_j = 0.0;  ///< its positive / negative parts
  double battery_j = 0.0;                                ///< drawn from the cells: integral of V_OC I
  double terminal_j = 0.0;                               ///< at the battery terminals: integral of V I (= P_ins)
  double regen_j = 0.0;                                  ///< returned to the DC link by regeneration
  double loss_gear_j = 0.0, loss_motor_j = 0.0, loss_inverter_j = 0.0, loss_brake_j = 0.0, loss_battery_j = 0.0;
  double aux_j = 0.0;
  double friction_brake_j = 0.0;  ///< forward mode: energy the hydraulic brakes dissipated
  double unserved_j = 0.0;        ///< power the battery could not deliver (voltage limit)
};

struct StreetSummary {
  std::string vehicle, cycle, mode;
  double step_s = 0.0;
  long long steps = 0;
  double duration_s = 0.0, distance_m = 0.0, cycle_distance_m = 0.0;
  StreetEnergy energy;
  double initial_soc = 0.0, final_soc = 0.0;
  double min_soc = 0.0, max_soc = 0.0;  ///< over the run
  double consumption_wh_per_km = 0.0;   ///< battery_j / distance
  double regen_share = 0.0;             ///< regen_j / |wheel braking energy|
  double min_voltage_v = 0.0, max_voltage_v = 0.0, max_current_a = 0.0, min_current_a = 0.0;
  long long voltage_limited_steps = 0, motor_limited_steps = 0;
  /// Steps beyond the tires' friction: backward mode, a driven wheel needed more than the tire's
  /// peak force (the cycle asks more than the driven axle transmits: the figures are invalid);
  /// forward mode, a tire slid (slip beyond its peak: locked or spinning).
  long long friction_limit_steps = 0;
  double tire_peak_force_n = 0.0;  ///< the tire's peak longitudinal force (Magic Formula maximum)
  // Forward mode: speed tracking against the cycle (UN GTR 15 tolerance +-2 km/h, +-1 s).
  double max_speed_error_kmh = 0.0;
  long long tolerance_violations = 0;  ///< 10 Hz samples outside the tolerance band
  double wall_s = 0.0;
  bool interrupted = false;        ///< stopped early on request (totals cover the part run)
  double BalanceResidual() const;  ///< |battery - (wheel + losses + aux)| / battery
};

class StreetModel {
 public:
  StreetModel(const VehicleParams& vehicle, const StreetOptions& options);
  StreetSummary Run(const io::DriveCycle& cycle, core::TimeSeries* series = nullptr) const;
  const VehicleParams& vehicle() const { return v_; }

 private:
  VehicleParams v_;
  StreetOptions o_;
};

}  // namespace velbench::vehicle
