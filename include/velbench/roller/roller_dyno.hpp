// SPDX-License-Identifier: Apache-2.0
#pragma once
// A chassis roller-dynamometer run of a drive cycle (dissertation ch. 3, spec ch3), in the style
// of the street model's forward mode, at a fixed step (1 ms):
//
//  - the car is rear-restrained (h_rest, eq. 3.3); its driven wheels stand on the roller(s), the
//    undriven axle stands still on the floor;
//  - a driver (the street model's PI follower with feed-forward and preview) works the
//    accelerator (motor torque within its limits) and the brake (regeneration first within
//    f_regen, then the friction brakes of the driven axle only: the others do not turn);
//  - the roller surface speed V follows m_sim dV/dt = F_x,front - F_RLS(V): the bench simulates
//    the car's mass (plus the undriven axle's rotating inertia) and the road load
//    F_RLS = F0 + F1 V + F2 V^2 (§3.3). Default coefficients: a least-squares fit to what the
//    street model charges that does not happen on the roller (aero + the undriven axle's
//    rolling resistance), standing in for the coast-down calibration (StreetFitRoadLoad);
//    alternatively the static "dyno-set" values (DynoSetRoadLoad) or given ones;
//  - each driven wheel: J dw/dt = M_drive,i - (F_x,i + F_RR,i) r_e, with the Pacejka transient
//    slip kappa' (eq. 2.18/2.28, vehicle/tire.hpp); F_RR,i is the tire-temperature rolling
//    resistance (eq. 2.7-2.10) on the restraint-dependent wheel load, times the roller factor of
//    eq. 3.2 (§3.1);
//  - the tire-roller force F_x,i: friction kNone -> the Magic Formula of kappa' (the street tire
//    on the roller); kLugre -> the roller-adapted LuGre steady-state force of kappa' (eq. 3.7/3.9,
//    drive/brake parameter sets, patch length L_LT of eq. 3.11, F_z from eq. 3.3 per wheel);
//  - energy: the wheel power M_drive omega through vehicle::EnergyMeter (loss chain eq. 2.83 and
//    the battery), like the street model.
//
// The run is compared with the street model's forward mode on the same cycle: battery power
// sampled every `record_interval_s` from both runs, RMSE and Pearson of the difference, and the
// battery-energy difference (%).
//
// Usage:
//   RollerOptions o;  o.friction = RollerOptions::Friction::kLugre;
//   core::TimeSeries series;
//   RollerSummary s = RunRollerDyno(vehicle::LoadVehicle("a_class_research_ev"),
//                                   io::LoadDriveCycle("nedc"), o, &series);

#include <optional>
#include <string>

#include "velbench/core/stop_token.hpp"
#include "velbench/core/time_series.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/roller/lugre.hpp"
#include "velbench/vehicle/street_model.hpp"
#include "velbench/vehicle/result_checks.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::roller {

/// F_RLS(v) = F0 + F1 v + F2 v|v| (sign kept; F0 fades in over 0.05 m/s so it never pushes).
struct RoadLoadCoefficients {
  double f0_n = 0.0, f1_n_per_m_s = 0.0, f2_n_per_m2_s2 = 0.0;
  double Force(double v) const;
};

/// The default bench road load for a vehicle: F0 = f_RR m g S_f / l_w (the undriven axle's
/// static flat-road rolling resistance; rear for a front-driven car), F1 = 0,
/// F2 = 1/2 rho A_F C_d (the driven tires roll on the roller themselves).
RoadLoadCoefficients DynoSetRoadLoad(const vehicle::VehicleParams& v);

/// The bench road load "calibrated by coast-down runs" (§3.2.2.1), here against the street
/// model: a least-squares fit of F0 + F1 v + F2 v^2 to what the street model's forward mode
/// charges that does not happen on the roller (aero drag + the undriven axle's share S_f/l_w of
/// the tire-temperature rolling resistance), sampled at 10 Hz where v > 0.5 m/s. `street`: a
/// street forward-mode series (columns v_m_s, F_aero_n, F_roll_n).
RoadLoadCoefficients StreetFitRoadLoad(const vehicle::VehicleParams& v, const core::TimeSeries& street);
/// The same from a street forward run of `cycle` at `step_s`.
RoadLoadCoefficients StreetFitRoadLoad(const vehicle::VehicleParams& v, const io::DriveCycle& cycle,
                                       double step_s = 1e-3);

struct RollerOptions {
  enum class Friction { kNone, kLugre };
  Friction friction = Friction::kLugre;
  double step_s = 1e-3;
  double record_interval_s = 0.1;  ///< time-series rows and the street comparison's samples
  double load_step_s = 0.01;       ///< driver, resistances and loss chain (held in between)
  double battery_step_s = 0.1;
  RollerGeometry geometry;
  LugreParams lugre;
  double restraint_height_m = 0.3;  ///< h_rest (§3.2)
  /// Where the bench road-load coefficients come from when `road_load` is empty.
  enum class RoadLoadSource { kStreetFit, kDynoSet };
  RoadLoadSource road_load_source = RoadLoadSource::kStreetFit;
  /// Bench road-load coefficients; set: used as given.
  std::optional<RoadLoadCoefficients> road_load;
  bool roller_rolling_resistance = true;  ///< apply eq. 3.2 (false: flat-road F_R on the roller)
  bool convert_drive_slip = false;        ///< §8.8: feed s_d = kappa'/(1+kappa') to eq. 3.7
  bool compare_street = true;             ///< also run the street model's forward mode
  const core::StopFlag* stop = nullptr;
};

/// Battery-power deviation between two runs sampled on the same grid.
struct PowerDeviation {
  double rmse_w = 0.0;  ///< sqrt(mean (P_roller - P_street)^2)
  double mean_w = 0.0;  ///< mean(P_roller - P_street)
  double pearson = 0.0;
  double energy_diff_pct = 0.0;  ///< 100 (E_roller - E_street) / E_street (battery energy)
  long long samples = 0;
};

struct RollerSummary {
  std::string vehicle, cycle, friction;
  double step_s = 0.0;
  long long steps = 0;
  double duration_s = 0.0, distance_m = 0.0;
  vehicle::StreetEnergy energy;  ///< battery, wheel, losses (EnergyMeter's booking)
  double battery_j = 0.0;
  double mean_battery_power_w = 0.0;  ///< battery_j / duration
  double consumption_wh_per_km = 0.0;
  double final_soc = 0.0;
  vehicle::EnergyMeterStats meter_stats;  ///< SOC, voltage and current extremes of the booking
  // Roller-specific.
  RoadLoadCoefficients road_load;
  std::string road_load_source;           ///< what was used: "street-fit", "dyno-set" or "given"
  double roller_patch_length_m = 0.0;     ///< L_LT (eq. 3.11)
  double roller_rr_factor = 0.0;          ///< eq. 3.2
  double rr_roller_j = 0.0;               ///< driven tires' rolling-resistance work on the roller
  double rr_flat_j = 0.0;                 ///< the same with the flat-road F_R (no eq. 3.2)
  double max_slip = 0.0, min_slip = 0.0;  ///< kappa' extremes of the driven wheels
  double rms_slip = 0.0;
  double max_restraint_force_n = 0.0, min_front_axle_load_n = 0.0;
  long long traction_limit_steps = 0;                      ///< steps with |F_x,front| > mu_h F_z,f (eq. 3.4)
  double speed_rmse_kmh = 0.0, max_speed_error_kmh = 0.0;  ///< roller speed vs the cycle
  // Comparison with the street model (forward mode), when compare_street.
  bool street_compared = false;
  double street_battery_j = 0.0, street_mean_battery_power_w = 0.0;
  PowerDeviation deviation;
  double wall_s = 0.0, street_wall_s = 0.0;
  bool interrupted = false;
};

/// Runs `cycle` on the roller bench; `series` (optional) gets one row per record interval:
/// t_s, v_ref_m_s, v_roller_m_s, omega_wheel_rad_s, slip, mode (1 drive, -1 brake, 0 standstill),
/// F_x_front_n (both wheels), F_z_front_n (axle), F_rr_roller_n (both), F_rls_n, M_powertrain_nm,
/// P_wheel_w, P_battery_w, P_battery_street_w (NaN without the comparison).
RollerSummary RunRollerDyno(const vehicle::VehicleParams& vehicle, const io::DriveCycle& cycle,
                            const RollerOptions& options = {}, core::TimeSeries* series = nullptr);

/// Deviation of `a` from `b` (same length); energies for the percentage.
PowerDeviation ComparePower(const std::vector<double>& a_w, const std::vector<double>& b_w, double energy_a_j,
                            double energy_b_j);

const char* FrictionName(RollerOptions::Friction f);

/// The validity checks of vehicle/result_checks.hpp on the roller's energy booking.
vehicle::ResultCheck CheckRollerResult(const RollerSummary& s);

}  // namespace velbench::roller
