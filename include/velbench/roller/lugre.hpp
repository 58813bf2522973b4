// SPDX-License-Identifier: Apache-2.0
#pragma once
// Tire-roller friction and the roller corrections of dissertation ch. 3 (spec ch3 §3.1, §3.2,
// §3.6-§3.8): the uniform-load steady-state LuGre force in its driving (eq. 3.7/3.8) and braking
// (eq. 3.9/3.10) parametrisations, the same force from the distributed (brush) LuGre model
// integrated numerically along the patch (§3.6.1, the cross-check), the mode logic (§3.8), the
// roller patch-length (eq. 3.11) and rolling-resistance (eq. 3.1/3.2) corrections, and the
// restraint load transfer and traction limit (eq. 3.3/3.4).
//
// Forces are normalised by the normal load F_z (multiply by F_z for newtons).
//
// Usage:
//   LugreParams p;                                            // spec §4 values
//   double L = RollerPatchLength(p.patch_length_flat_m, RollerGeometry{});   // L_LT, eq. 3.11
//   double f = LugreDriveForce(p, p.sigma0_drive, L, 10.0, 0.02) * f_z;     // N
//   double fd = LugreDistributedForce(p, p.sigma0_drive, L, 10.0, 0.2);      // same, numerically

#include "velbench/vehicle/road_load.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::roller {

/// LuGre parameters of §3.8 / §4 (dissertation 3.3.1).
struct LugreParams {
  double mu_h = 1.29;                ///< static (peak) friction, mu_s
  double mu_c = 0.93;                ///< Coulomb friction
  double v_s_m_s = 3.72;             ///< Stribeck velocity (hand-tuned)
  double stribeck_exponent = 0.5;    ///< eq. 3.8/3.10
  double sigma0_drive = 210.0;       ///< 1/m, driving
  double sigma0_brake = 130.0;       ///< 1/m, braking (only sigma0 differs)
  double sigma2_s_m = 0.2;           ///< viscous damping, both modes
  double patch_length_flat_m = 0.2;  ///< L_LE
};

/// g(v_r) of eq. 3.8/3.10: mu_c + (mu_h - mu_c) exp(-|v_r / v_s|^exponent).
double StribeckG(const LugreParams& p, double v_r);

/// eq. 3.7/3.8, normalised: F_d / F_z for driving slip s_d at wheel surface speed r_e omega.
double LugreDriveForce(const LugreParams& p, double sigma0, double patch_length_m, double re_omega_m_s, double s_d);
/// eq. 3.9/3.10, normalised: F_b / F_z for braking slip s_b (clamped to > -1) at vehicle speed V_x.
double LugreBrakeForce(const LugreParams& p, double sigma0, double patch_length_m, double v_x_m_s, double s_b);

/// Distributed LuGre (§3.6.1) in steady state, uniform load, integrated numerically along the
/// patch: dz/dzeta = (v_r - sigma0 |v_r| z / g) / |omega r|, z(0) = 0, and
/// F / F_z = (1/L) int_0^L sigma0 z dzeta + sigma2 v_r, by classical RK4 over `cells` cells
/// (the force integral is a state of the same RK4). `belt_speed_m_s` = |omega r| (> 0).
double LugreDistributedForce(const LugreParams& p, double sigma0, double patch_length_m, double belt_speed_m_s,
                             double v_r_m_s, int cells = 4000);

/// The mode logic of §3.8. The dissertation classifies by the sign of the measured bench
/// traction force; the simulation uses the slip sign (the fallback of §8.9: same sign as the
/// force for both tire models), standstill when the wheel and roller surface speeds are below
/// `standstill_m_s`.
enum class FrictionMode { kStandstill, kDrive, kBrake };
FrictionMode ClassifyMode(double slip, double v_x_m_s, double re_omega_m_s, double standstill_m_s = 1e-3);

/// The tire-roller force (normalised by F_z) for a slip from the Pacejka transient model
/// (§3.5: kappa' replaces the LuGre slip of eq. 3.6): driving -> eq. 3.7 with sigma0_drive,
/// braking -> eq. 3.9 with sigma0_brake, standstill -> 0. `convert_drive_slip` feeds
/// s_d = kappa' / (1 + kappa') instead of kappa' itself (§8.8 option; default: kappa').
double LugreRollerForce(const LugreParams& p, double patch_length_m, double slip, double v_x_m_s, double re_omega_m_s,
                        bool convert_drive_slip = false);

/// The same and its derivative d(F/F_z)/d(slip) at fixed speeds (analytic; for the implicit
/// integrator's Jacobian).
double LugreRollerForceWithSlope(const LugreParams& p, double patch_length_m, double slip, double v_x_m_s,
                                 double re_omega_m_s, bool convert_drive_slip, double* slope);

/// Roller geometry and the correction factors of §3.1 / §3.7 (dissertation 3.3.1).
struct RollerGeometry {
  /// R_r: not given in the text (§8.1); 0.5 m (1.0 m roller) is the radius for which eq. 3.2
  /// gives the reported +15 % (§3.7 table).
  double roller_radius_m = 0.5;
  double unloaded_tire_radius_m = 0.3114;  ///< r, 186/65 R15 geometry (§4)
  double e_FR = 0.52;                      ///< rolling-resistance correction (value used; formula gives 0.429, §8.2)
  double e_Calpha = 0.10;                  ///< patch-length correction
};

/// eq. 3.11: L_LT = L_LE / sqrt(1 + e_Calpha r / R_r).
double RollerPatchLength(double flat_patch_length_m, const RollerGeometry& g);
/// eq. 3.2: F_RR / F_R = sqrt(1 + e_FR r / R_r). With e_FR = 1 it is Clark's eq. 3.1.
double RollerRollingResistanceFactor(const RollerGeometry& g);
/// eq. 3.2's e_FR = 0.195 p / F_Zp (p in bar, F_Zp load fraction of the ETRTO rated load).
double RollingResistanceCorrectionFromFormula(double pressure_bar, double load_fraction);

/// eq. 3.3: axle loads of a rear-restrained car; F_rest > 0 in traction unloads the front.
vehicle::AxleLoads RestraintAxleLoads(const vehicle::BodyParams& b, double restraint_force_n,
                                      double restraint_height_m);
/// eq. 3.4: A_V,max = mu_h F_z,f(F_rest).
double TractionLimit(const vehicle::BodyParams& b, double mu_h, double restraint_force_n, double restraint_height_m);
/// The largest front-axle traction F_x with F_rest = F_x that satisfies F_x <= A_V,max(F_x)
/// (the intersection of Fig. 3.3): mu_h m g S_r / (l_w + mu_h h_rest).
double MaxTransmissibleTraction(const vehicle::BodyParams& b, double mu_h, double restraint_height_m);

}  // namespace velbench::roller
