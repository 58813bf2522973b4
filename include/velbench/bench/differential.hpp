// SPDX-License-Identifier: Apache-2.0
#pragma once
// Differential friction (eq. 4.1) and the coupling of the two driven sides.
//
//   M_F = (M_F0 iD + k_M |M_e ig iD|) sgn(dw_D) + k_dw dw_D,   dw_D = w_Sx,left - w_Sx,right
//
// sgn is smoothed as tanh(dw_D / eps) with eps = sign_smoothing_rad_s (default 0.05 rad/s): the
// Coulomb term is discontinuous at dw_D = 0, and an explicit one-step coupling needs the slope
// (M_F0 iD + k_M |M|)/eps to stay well below 2 J_Pt2W / step (about 8e4 N·m·s/rad at 10 kHz; the
// default gives at most 2.5e3 at the 2100 N·m drive limit). Below |dw_D| ~ eps the friction acts
// like a stiff viscous coupling instead of stiction, which is what the bench controllers see.
// M_F brakes the faster output and drives the slower one: it enters the left side's eq. 4.3 as
// +M_F and the right side's as -M_F (each with the 1/2 of eq. 4.3).
//
// Usage:
//   double m_f = DifferentialFriction(params, w_left - w_right, drive_moment_nm);

#include <cmath>

namespace velbench::bench {

struct DifferentialParams {
  double M_F0_nm = 0.5;            ///< Coulomb constant (Table 4.2)
  double k_M = 0.06;               ///< load-dependent friction factor
  double k_dw_nms_per_rad = 0.06;  ///< viscous factor (Table 4.2 prints "-")
  double i_D = 2.5;                ///< differential ratio
  double sign_smoothing_rad_s = 0.05;
};

/// drive_moment_nm = M_e ig iD, the total differential output moment.
inline double DifferentialFriction(const DifferentialParams& p, double delta_omega_rad_s, double drive_moment_nm) {
  const double coulomb = p.M_F0_nm * p.i_D + p.k_M * std::abs(drive_moment_nm);
  return coulomb * std::tanh(delta_omega_rad_s / p.sign_smoothing_rad_s) + p.k_dw_nms_per_rad * delta_omega_rad_s;
}

}  // namespace velbench::bench
