// SPDX-License-Identifier: Apache-2.0
#pragma once
// Direction factor of a friction brake's moment, shared by every model with a friction brake
// (street model, roller dyno, the bench's side shafts, the daemon's virtual car).
//
// Usage:
//   const double m_brake = brake_magnitude_nm * core::FrictionBrakeDirection(omega_rad_s);

#include <cmath>

namespace velbench::core {

/// It opposes the rotation, and fades out within +-0.2 rad/s so that a held wheel at standstill is
/// not pushed backwards (smooth for the solver).
inline double FrictionBrakeDirection(double omega_rad_s) { return std::tanh(omega_rad_s / 0.2); }

}  // namespace velbench::core
