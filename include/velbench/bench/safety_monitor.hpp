// SPDX-License-Identifier: Apache-2.0
#pragma once
// Safety monitor of the bench loop: checks every period and, on a trip, latches a safe state in
// which all commands ramp to zero. A trip takes effect in the period it is detected: the command
// applied in that period is already the ramped one (one period at most from detection to action).
//
// Trips: overspeed (|w_meas| above the limit), divergence (|w_meas - w_ref| above the limit: the
// loop has lost the reference, as an unstable loop does), sustained saturation (a machine command
// at its limit for longer than allowed), non-finite values, external trips (watchdogs), drive faults (the
// hardware reports one: BenchHardware) and implausible measurements (the loop checks them:
// bench::MeasurementRange).
//
// Usage:
//   SafetyMonitor monitor(params, step_s);
//   AxleCommands applied = monitor.Apply(commands, measurements, step);

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace velbench::bench {

struct SafetyParams {
  double max_speed_rad_s = 230.0;           ///< 2000 rpm (209.4 rad/s, Table 4.1) + 10 %
  double max_tracking_error_rad_s = 25.0;   ///< divergence threshold
  double machine_moment_limit_nm = 2500.0;  ///< to recognise saturation (Table 4.1 nominal)
  double max_saturation_s = 0.5;            ///< longest time a command may sit at the limit
  double ramp_nm_per_s = 25000.0;           ///< safe-state ramp rate: 2500 N·m -> 0 in 0.1 s
};

enum class TripReason {
  kNone,
  kOverspeed,
  kDivergence,
  kSaturation,
  kNonFinite,
  kExternal,
  kDriveFault,
  kImplausibleMeasurement,  ///< a speed or moment measured NaN, infinite or beyond bench::MeasurementRange
};
const char* ToString(TripReason reason);

struct AxleCommands {
  std::array<double, 2> machine_moment_nm{0.0, 0.0};  ///< loading-machine moment references
  double drive_moment_nm = 0.0;                       ///< powertrain moment request (M_e ig iD)
};

struct AxleSignals {
  std::array<double, 2> omega_ref_rad_s{0.0, 0.0};
  std::array<double, 2> omega_meas_rad_s{0.0, 0.0};
};

class SafetyMonitor {
 public:
  SafetyMonitor(const SafetyParams& params, double step_s);

  /// Checks this period and returns the commands to apply. Inline: it runs every period of the
  /// 10 kHz loop (the ramp of the safe state is out of line).
  AxleCommands Apply(const AxleCommands& proposed, const AxleSignals& signals, std::int64_t step) {
    if (!tripped()) Check(0, proposed, signals, step);
    if (!tripped()) Check(1, proposed, signals, step);
    if (!tripped()) {
      last_applied_ = proposed;
      return proposed;
    }
    return RampToSafeState();
  }
  /// Trips from outside (e.g. a CAN watchdog); takes effect at the next Apply.
  void Trip(TripReason reason, std::int64_t step);

  bool tripped() const { return reason_ != TripReason::kNone; }
  TripReason reason() const { return reason_; }
  std::int64_t trip_step() const { return trip_step_; }
  int tripped_side() const { return side_; }  ///< -1 if not side-specific

 private:
  void Check(int s, const AxleCommands& proposed, const AxleSignals& signals, std::int64_t step) {
    const double w = signals.omega_meas_rad_s[s];
    const double e = w - signals.omega_ref_rad_s[s];
    const double u = proposed.machine_moment_nm[s];
    if (!std::isfinite(w) || !std::isfinite(u) || !std::isfinite(proposed.drive_moment_nm)) {
      Trip(TripReason::kNonFinite, step);
    } else if (std::abs(w) > params_.max_speed_rad_s) {
      Trip(TripReason::kOverspeed, step);
    } else if (std::abs(e) > params_.max_tracking_error_rad_s) {
      Trip(TripReason::kDivergence, step);
    } else {
      saturated_s_[s] = std::abs(u) >= params_.machine_moment_limit_nm ? saturated_s_[s] + step_s_ : 0.0;
      if (saturated_s_[s] > params_.max_saturation_s) Trip(TripReason::kSaturation, step);
    }
    if (tripped()) side_ = s;
  }
  /// The tripped period's commands: the last applied ones ramped toward zero.
  AxleCommands RampToSafeState();
  static double Toward(double value, double delta) {
    return value > delta ? value - delta : (value < -delta ? value + delta : 0.0);
  }
  SafetyParams params_;
  double step_s_;
  std::array<double, 2> saturated_s_{0.0, 0.0};
  AxleCommands last_applied_;
  TripReason reason_ = TripReason::kNone;
  std::int64_t trip_step_ = -1;
  int side_ = -1;
};

}  // namespace velbench::bench
