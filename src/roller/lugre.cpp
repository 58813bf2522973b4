// SPDX-License-Identifier: Apache-2.0
#include "velbench/roller/lugre.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace velbench::roller {
namespace {

double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// 1 + (exp(-x) - 1) / x for x >= 0 (the uniform-load bracket of eq. 3.7/3.9); the series
// x/2 - x^2/6 + x^3/24 - x^4/120 below 1e-4 avoids the cancellation (spec §9).
double PatchBracket(double x) {
  if (x < 1e-4) return x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x / 120.0)));
  return 1.0 + std::expm1(-x) / x;
}

// |F|/F_z without the sigma2 term, and its derivative, in t = |slip| >= 0 at belt-speed ratio
// `brake` (x = a t / (g (1 - t)) when braking, a t / g when driving), Stribeck speed `w` t.
double MagnitudeWithSlope(const LugreParams& p, double a, double w, double t, bool brake, double* d) {
  const double q_arg = std::abs(w * t / p.v_s_m_s);
  const double n = p.stribeck_exponent;
  const double q = n == 0.5 ? std::sqrt(q_arg) : std::pow(q_arg, n);
  const double e = (p.mu_h - p.mu_c) * std::exp(-q);
  const double g = p.mu_c + e;
  const double t_g1 = -e * n * q;  // t dg/dt (finite at t -> 0)
  const double one = brake ? 1.0 - t : 1.0;
  const double x_over_t = a / (g * one);
  const double x = x_over_t * t;
  // d x / dt = (a / (g one)) (1/one' - t g'/g) with 1/one' = 1/(1-t) braking, 1 driving.
  const double dx = x_over_t * ((brake ? 1.0 / one : 1.0) - t_g1 / g);
  double over_x, bracket_slope;
  if (x < 1e-3) {
    over_x = 0.5 - x * (1.0 / 6.0 - x / 24.0);
    bracket_slope = 0.5 - x * (1.0 / 3.0 - x / 8.0);
  } else {
    const double ex = std::exp(-x);  // one exponential for phi and phi'
    over_x = (1.0 - (1.0 - ex) / x) / x;
    bracket_slope = (1.0 - ex * (1.0 + x)) / (x * x);
  }
  *d = t_g1 * over_x * x_over_t + g * bracket_slope * dx;
  return g * over_x * x;
}

}  // namespace

double LugreRollerForceWithSlope(const LugreParams& p, double patch_length_m, double slip, double v_x_m_s,
                                 double re_omega_m_s, bool convert_drive_slip, double* slope) {
  *slope = 0.0;
  switch (ClassifyMode(slip, v_x_m_s, re_omega_m_s)) {
    case FrictionMode::kDrive: {
      const double s_d = convert_drive_slip ? slip / (1.0 + slip) : slip;
      const double ds = convert_drive_slip ? 1.0 / ((1.0 + slip) * (1.0 + slip)) : 1.0;
      double dm = 0.0;
      const double mag =
          MagnitudeWithSlope(p, p.sigma0_drive * patch_length_m, re_omega_m_s, std::abs(s_d), false, &dm);
      *slope = (dm + p.sigma2_s_m * re_omega_m_s) * ds;
      return (s_d > 0.0 ? mag : -mag) + p.sigma2_s_m * re_omega_m_s * s_d;
    }
    case FrictionMode::kBrake: {
      const double s_b = std::max(slip, -1.0 + 1e-9);
      double dm = 0.0;
      const double mag = MagnitudeWithSlope(p, p.sigma0_brake * patch_length_m, v_x_m_s, -s_b, true, &dm);
      *slope = dm + p.sigma2_s_m * v_x_m_s;
      return -mag + p.sigma2_s_m * v_x_m_s * s_b;
    }
    case FrictionMode::kStandstill:
      break;
  }
  return 0.0;
}

double StribeckG(const LugreParams& p, double v_r) {
  const double a = std::abs(v_r / p.v_s_m_s);
  const double e = p.stribeck_exponent == 0.5 ? std::sqrt(a) : std::pow(a, p.stribeck_exponent);
  return p.mu_c + (p.mu_h - p.mu_c) * std::exp(-e);
}

double LugreDriveForce(const LugreParams& p, double sigma0, double patch_length_m, double re_omega_m_s, double s_d) {
  const double v_r = re_omega_m_s * s_d;  // r_e omega s_d = r_e omega - V_x
  const double g = StribeckG(p, v_r);
  const double x = sigma0 * patch_length_m * std::abs(s_d) / g;
  return Sign(v_r) * g * PatchBracket(x) + p.sigma2_s_m * v_r;
}

double LugreBrakeForce(const LugreParams& p, double sigma0, double patch_length_m, double v_x_m_s, double s_b) {
  s_b = std::max(s_b, -1.0 + 1e-9);  // spec §9: clamp s_b >= -1 + eps
  const double v_r = v_x_m_s * s_b;  // V_x s_b = r_e omega - V_x
  const double g = StribeckG(p, v_r);
  const double x = sigma0 * patch_length_m * std::abs(s_b) / (g * std::abs(1.0 + s_b));
  return Sign(v_r) * g * PatchBracket(x) + p.sigma2_s_m * v_r;
}

double LugreDistributedForce(const LugreParams& p, double sigma0, double patch_length_m, double belt_speed_m_s,
                             double v_r_m_s, int cells) {
  if (!(belt_speed_m_s > 0.0) || cells < 1)
    throw std::invalid_argument("distributed LuGre: belt speed > 0, cells >= 1");
  const double g = StribeckG(p, v_r_m_s);
  const double c = sigma0 * std::abs(v_r_m_s) / g;
  const double inv_b = 1.0 / belt_speed_m_s;
  // State (z, I) with dz/dzeta = (v_r - c z)/|omega r| and dI/dzeta = sigma0 z.
  const auto dz = [&](double z) { return (v_r_m_s - c * z) * inv_b; };
  const double h = patch_length_m / cells;
  double z = 0.0, integral = 0.0;
  for (int i = 0; i < cells; ++i) {
    const double k1 = dz(z), l1 = sigma0 * z;
    const double z2 = z + 0.5 * h * k1;
    const double k2 = dz(z2), l2 = sigma0 * z2;
    const double z3 = z + 0.5 * h * k2;
    const double k3 = dz(z3), l3 = sigma0 * z3;
    const double z4 = z + h * k3;
    const double k4 = dz(z4), l4 = sigma0 * z4;
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    integral += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
  }
  // Uniform load f_n = F_z / L.
  return integral / patch_length_m + p.sigma2_s_m * v_r_m_s;
}

FrictionMode ClassifyMode(double slip, double v_x_m_s, double re_omega_m_s, double standstill_m_s) {
  if (std::abs(v_x_m_s) < standstill_m_s && std::abs(re_omega_m_s) < standstill_m_s) return FrictionMode::kStandstill;
  if (slip > 0.0) return re_omega_m_s > 0.0 ? FrictionMode::kDrive : FrictionMode::kStandstill;
  if (slip < 0.0) return v_x_m_s > standstill_m_s ? FrictionMode::kBrake : FrictionMode::kStandstill;
  return FrictionMode::kStandstill;  // zero slip: zero force either way
}

double LugreRollerForce(const LugreParams& p, double patch_length_m, double slip, double v_x_m_s, double re_omega_m_s,
                        bool convert_drive_slip) {
  switch (ClassifyMode(slip, v_x_m_s, re_omega_m_s)) {
    case FrictionMode::kDrive: {
      const double s_d = convert_drive_slip ? slip / (1.0 + slip) : slip;
      return LugreDriveForce(p, p.sigma0_drive, patch_length_m, re_omega_m_s, s_d);
    }
    case FrictionMode::kBrake:
      return LugreBrakeForce(p, p.sigma0_brake, patch_length_m, v_x_m_s, slip);
    case FrictionMode::kStandstill:
      break;
  }
  return 0.0;
}

double RollerPatchLength(double flat_patch_length_m, const RollerGeometry& g) {
  return flat_patch_length_m / std::sqrt(1.0 + g.e_Calpha * g.unloaded_tire_radius_m / g.roller_radius_m);
}

double RollerRollingResistanceFactor(const RollerGeometry& g) {
  return std::sqrt(1.0 + g.e_FR * g.unloaded_tire_radius_m / g.roller_radius_m);
}

double RollingResistanceCorrectionFromFormula(double pressure_bar, double load_fraction) {
  return 0.195 * pressure_bar / load_fraction;
}

vehicle::AxleLoads RestraintAxleLoads(const vehicle::BodyParams& b, double restraint_force_n,
                                      double restraint_height_m) {
  const double fg = b.mass_kg * b.gravity_m_s2;
  const double transfer = restraint_force_n * restraint_height_m / b.wheelbase_m;
  vehicle::AxleLoads l;
  l.front_n = fg * b.cg_to_rear_m / b.wheelbase_m - transfer;
  l.rear_n = fg * b.cg_to_front_m / b.wheelbase_m + transfer;
  return l;
}

double TractionLimit(const vehicle::BodyParams& b, double mu_h, double restraint_force_n, double restraint_height_m) {
  return mu_h * RestraintAxleLoads(b, restraint_force_n, restraint_height_m).front_n;
}

double MaxTransmissibleTraction(const vehicle::BodyParams& b, double mu_h, double restraint_height_m) {
  // F = mu (m g S_r - F h) / l_w  =>  F = mu m g S_r / (l_w + mu h).
  return mu_h * b.mass_kg * b.gravity_m_s2 * b.cg_to_rear_m / (b.wheelbase_m + mu_h * restraint_height_m);
}

}  // namespace velbench::roller
