// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/safety_monitor.hpp"

#include <cmath>
#include <stdexcept>

namespace velbench::bench {

const char* ToString(TripReason reason) {
  switch (reason) {
    case TripReason::kNone:
      return "none";
    case TripReason::kOverspeed:
      return "overspeed";
    case TripReason::kDivergence:
      return "divergence";
    case TripReason::kSaturation:
      return "saturation";
    case TripReason::kNonFinite:
      return "non-finite";
    case TripReason::kExternal:
      return "external";
    case TripReason::kDriveFault:
      return "drive fault";
  }
  return "?";
}

SafetyMonitor::SafetyMonitor(const SafetyParams& params, double step_s) : params_(params), step_s_(step_s) {
  if (!(step_s > 0.0)) throw std::invalid_argument("safety monitor step must be positive");
  if (!(params.ramp_nm_per_s > 0.0)) throw std::invalid_argument("safety ramp rate must be > 0");
}

void SafetyMonitor::Trip(TripReason reason, std::int64_t step) {
  if (tripped()) return;
  reason_ = reason;
  trip_step_ = step;
}

AxleCommands SafetyMonitor::Apply(const AxleCommands& proposed, const AxleSignals& signals, std::int64_t step) {
  if (!tripped()) {
    for (int s = 0; s < 2 && !tripped(); ++s) {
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
  }
  if (!tripped()) {
    last_applied_ = proposed;
    return proposed;
  }
  const double delta = params_.ramp_nm_per_s * step_s_;
  for (double& m : last_applied_.machine_moment_nm) m = std::isfinite(m) ? Toward(m, delta) : 0.0;
  last_applied_.drive_moment_nm =
      std::isfinite(last_applied_.drive_moment_nm) ? Toward(last_applied_.drive_moment_nm, delta) : 0.0;
  return last_applied_;
}

}  // namespace velbench::bench
