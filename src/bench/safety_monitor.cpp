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
    case TripReason::kImplausibleMeasurement:
      return "implausible measurement";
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

AxleCommands SafetyMonitor::RampToSafeState() {
  const double delta = params_.ramp_nm_per_s * step_s_;
  for (double& m : last_applied_.machine_moment_nm) m = std::isfinite(m) ? Toward(m, delta) : 0.0;
  last_applied_.drive_moment_nm =
      std::isfinite(last_applied_.drive_moment_nm) ? Toward(last_applied_.drive_moment_nm, delta) : 0.0;
  return last_applied_;
}

}  // namespace velbench::bench
