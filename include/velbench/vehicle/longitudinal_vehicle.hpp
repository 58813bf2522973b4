// SPDX-License-Identifier: Apache-2.0
#pragma once
// The vehicle's longitudinal motion of ch. 2.1, one step at a time: the one vehicle model behind
// the street model (batch, a loop over a drive cycle: StreetModel) and the bench daemon's virtual
// car (per step: VirtualVehicle). Moments at the wheels in; speed, wheel speeds, distance and the
// road load out. Powertrain, brake hydraulics, driver and energy booking belong to the caller.
//
// Usage (per step, as the daemon's car):
//   LongitudinalVehicle car(vehicle, {.wheels = WheelModel::kRolling}, /*initial_speed_m_s=*/0.0);
//   car.UpdateRoadLoad(/*slope_rad=*/0.0, /*load_transfer_accel_m_s2=*/0.0, dt);
//   car.Step({.drive_moment_nm = 800.0, .brake_front_nm = 0.0}, dt);
//   double v = car.speed_m_s(), w = car.driven_wheel_speed_rad_s(), x = car.distance_m();
// Batch (StreetModel::Run): UpdateRoadLoad every load interval (10 ms), Step every model step.
//
// The road load of eq. 2.2 (F_A, eq. 2.3; F_R with its tire temperatures, eq. 2.7-2.10; F_C,
// eq. 2.6; axle loads eq. 2.34/2.35) is evaluated in one place, UpdateRoadLoad, and held for the
// steps that follow (the rolling resistance only opposes motion: at standstill it is a reaction,
// smoothed over 0.05 m/s); F_A follows the speed at every step.
//
// The wheels are an option (WheelModel), and with them the form eq. 2.2 takes:
//   kRolling        omega = V / r_e (no slip), the rotating inertias lumped into lambda* (eq. 2.5):
//                   m lambda* dV/dt = M_drive / r_e - M_brake / r_e - F_A - F_R - F_C, explicit
//                   Euler, no reversing. Cheap and bounded: the daemon's car, whose references the
//                   bench follows with its own speed loops.
//   kTransientSlip  per axle J w' = M - F_x r_e with the transient Pacejka tire (eq. 2.14-2.29),
//                   m dV/dt = sum F_x - F_A - F_R - F_C, each wheel carrying J_W and its share of
//                   the powertrain; linearly implicit (Rosenbrock) Euler, stable at any step where
//                   the tire relaxation is stiff, or ARKODE (WheelIntegrator::kArkode) as the
//                   reference. The street model's forward mode (the bench references).
//   kQuasiStatic    the motion is prescribed (V and dV/dt from the cycle) and eq. 2.2 runs
//                   inverted (RequiredDriveForce); each driven wheel takes the slip at which the
//                   tire transmits its moment (eq. 2.78 with J_W only, as printed), the undriven
//                   wheel the slip that spins it up. The street model's backward mode.
// Straight driving: both wheels of an axle see the same load, moment and speed; one wheel per
// axle is integrated and counted twice. The inputs are per axle (both wheels together).

#include <array>
#include <limits>
#include <memory>
#include <optional>

#include "velbench/vehicle/magic_formula_table.hpp"
#include "velbench/vehicle/road_load.hpp"
#include "velbench/vehicle/tire.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

enum class WheelModel { kRolling, kTransientSlip, kQuasiStatic };
/// kTransientSlip: fixed-step linearly implicit Euler, or SUNDIALS ARKODE (DIRK, dense Newton)
/// restarted within every step (the reference the fixed step is checked against).
enum class WheelIntegrator { kFixed, kArkode };

struct LongitudinalOptions {
  WheelModel wheels = WheelModel::kRolling;
  WheelIntegrator integrator = WheelIntegrator::kFixed;
};

/// One step's moments, per axle (both wheels), and the prescribed motion of kQuasiStatic.
struct LongitudinalInputs {
  double drive_moment_nm = 0.0;  ///< powertrain moment at the driven axle's wheels (> 0 traction)
  double brake_front_nm = 0.0;   ///< friction brakes of the front axle: magnitude, opposing the rotation
  double brake_rear_nm = 0.0;
  double accel_m_s2 = 0.0;     ///< kQuasiStatic: dV/dt over the step
  double end_speed_m_s = 0.0;  ///< kQuasiStatic: V at the end of the step
};

/// The road load of eq. 2.2 as UpdateRoadLoad evaluated it (N).
struct RoadLoad {
  double aero_n = 0.0;     ///< F_A at the speed of the evaluation
  double rolling_n = 0.0;  ///< F_R, all four wheels, signed like the speed
  double grade_n = 0.0;    ///< F_C
  /// F_R as it acts on the car: opposing motion, a reaction at standstill (x tanh(V / 0.05 m/s)).
  double rolling_opposing_n = 0.0;
  double opposing_n = 0.0;  ///< rolling_opposing_n + grade_n: what resists besides F_A
};

class LongitudinalVehicle {
 public:
  /// At rest relative to the road at `initial_speed_m_s`: wheels rolling, tires undeflected,
  /// tire temperatures at ambient (cold start).
  LongitudinalVehicle(const VehicleParams& vehicle, const LongitudinalOptions& options, double initial_speed_m_s = 0.0);

  /// Evaluates the road load at the current speed (axle loads with the transfer of
  /// `load_transfer_accel_m_s2`) and holds it for the following steps; the tire temperatures
  /// advance over `interval_s` (eq. 2.9).
  const RoadLoad& UpdateRoadLoad(double slope_rad, double load_transfer_accel_m_s2, double interval_s);
  /// eq. 2.2 inverted: the drive force at the wheels that the acceleration needs against the held
  /// road load, F_A + F_R + F_C + m lambda a (lambda: mass_factor()).
  double RequiredDriveForce(double accel_m_s2) const {
    return road_.aero_n + road_.rolling_n + road_.grade_n + vehicle_.body.mass_kg * mass_factor_ * accel_m_s2;
  }
  /// Advances the state by dt (the wheel model's eq. 2.2 on the held road load).
  void Step(const LongitudinalInputs& in, double dt_s);

  double speed_m_s() const { return x_[kV]; }
  double front_wheel_speed_rad_s() const { return rolling() ? x_[kV] / r_ : x_[kWf]; }
  double rear_wheel_speed_rad_s() const { return rolling() ? x_[kV] / r_ : x_[kWr]; }
  double driven_wheel_speed_rad_s() const {
    return vehicle_.driveline.front_wheel_drive ? front_wheel_speed_rad_s() : rear_wheel_speed_rad_s();
  }
  double distance_m() const { return distance_m_; }  ///< trapezoidal integral of V
  const RoadLoad& road_load() const { return road_; }
  double tire_temperature_K(int wheel) const { return rolling_.temperature_K(wheel); }
  double front_slip() const { return front_.slip(); }  ///< kappa' at the last step's end (0: kRolling)
  /// The last step went beyond the tires' friction: kTransientSlip, a tire slid (slip beyond its
  /// peak: locked or spinning); kQuasiStatic, a driven wheel needed more than the tire's peak
  /// force. kRolling: never.
  bool beyond_friction_limit() const { return beyond_friction_; }
  /// lambda of eq. 2.2 as this wheel model counts the rotating inertias: kRolling and
  /// kQuasiStatic lambda* (eq. 2.5); kTransientSlip 1 + 2 (J_f + J_r) / (m r_e^2), the inertias
  /// its wheel states carry (the driver's feed-forward mass).
  double mass_factor() const { return mass_factor_; }
  const VehicleParams& vehicle() const { return vehicle_; }

 private:
  enum { kV = 0, kWf = 1, kUf = 2, kWr = 3, kUr = 4 };
  using State = std::array<double, 5>;  // [V, w_front, u_front, w_rear, u_rear]
  struct WheelMoments {
    double front_nm = 0.0, rear_nm = 0.0;  // per wheel: drive - brake
  };
  struct ArkodeWheels;

  bool rolling() const { return options_.wheels == WheelModel::kRolling; }
  WheelMoments MomentsPerWheel(const LongitudinalInputs& in) const;
  void StepRolling(const LongitudinalInputs& in, double dt);
  void StepTransient(const LongitudinalInputs& in, double h);
  void StepTransientFixed(const WheelMoments& moments_per_wheel, double h);
  void StepQuasiStatic(const LongitudinalInputs& in, double h);
  double QuasiStaticSlip(int i, double moment_nm, double inertia_kgm2, double accel_m_s2);
  State Rhs(const State& x, const WheelMoments& m) const;  // kTransientSlip, for ARKODE

  VehicleParams vehicle_;
  LongitudinalOptions options_;
  double r_;
  double mass_factor_;
  double j_front_ = 0.0, j_rear_ = 0.0;  // per wheel, as the wheel model counts them
  double inv_j_[2] = {0.0, 0.0}, inv_c_ = 0.0;
  RollingResistance rolling_;
  RoadLoad road_;
  State x_{};
  double distance_m_ = 0.0;
  long long steps_ = 0;  // ARKODE restarts at t = steps * dt
  TransientTire front_, rear_;
  std::optional<MagicFormulaTable> mf_;  // kTransientSlip, kQuasiStatic
  double kappa_[2] = {0.0, 0.0};         // slip at the start of the current fixed step
  // kQuasiStatic: the driven wheel's slip, solved once per held (moment, acceleration).
  double qs_moment_[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double qs_accel_[2] = {0.0, 0.0}, qs_kappa_[2] = {0.0, 0.0};
  bool qs_beyond_[2] = {false, false};
  bool beyond_friction_ = false;
  // Restarted at every step, so copies of the vehicle may share it (not across threads).
  std::shared_ptr<ArkodeWheels> arkode_;
};

}  // namespace velbench::vehicle
