// SPDX-License-Identifier: Apache-2.0
#pragma once
// Longitudinal tire force: Pacejka Magic Formula (eq. 2.11) driven by the transient slip of the
// single-contact-point relaxation model (eq. 2.14-2.29), with the dissertation's three low-speed
// measures: deflection limit (2.25), slip-dependent relaxation length (2.26) and blended
// low-speed damping (2.28/2.29). Slip > 0 drives, < 0 brakes.
//
// Usage:
//   TransientTire tire(params);
//   double dudt = tire.DeflectionRate(u, v, omega);      // for the integrator
//   double f_x = tire.Force(u, v, omega);                // N
//   tire.EndOfStep(u_ref, v, omega);                     // clamps u, updates sigma from kappa'

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

/// eq. 2.11 with X = slip.
inline double MagicFormula(double B, double C, double D, double E, double x) {
  const double phi = (1.0 - E) * x + (E / B) * std::atan(B * x);
  return D * std::sin(C * std::atan(B * phi));
}

/// eq. 2.11 and its slope dY/dX, sharing the transcendental calls (the integrator needs both).
inline void MagicFormulaWithSlope(double B, double C, double D, double E, double x, double* y, double* dy_dx) {
  const double bx = B * x;
  const double phi = (1.0 - E) * x + (E / B) * std::atan(bx);
  const double dphi = (1.0 - E) + E / (1.0 + bx * bx);
  const double bphi = B * phi;
  const double angle = C * std::atan(bphi);
  *y = D * std::sin(angle);
  *dy_dx = D * std::cos(angle) * C * B / (1.0 + bphi * bphi) * dphi;
}

/// The slip of the Magic Formula's first maximum (X > 0; the formula is odd), or +infinity where
/// the force keeps rising over |X| <= 10.
double MagicFormulaPeakSlip(double B, double C, double D, double E);

/// eq. 2.11 as the models use it. With E_x > 1 (Table 2.8: 1.37) the printed curve turns over
/// beyond its peak (4.96 kN at kappa = 0.0695), crosses zero near kappa = 0.22 and reverses the
/// force beyond (spec ch2 §15 item 8): a braked wheel that overshoots the peak would then be
/// pushed further into lock-up and run away backwards. Beyond the peak slip the force therefore
/// holds its peak value (a sliding tire keeps its friction; slope 0). Below the peak, and for
/// E_x <= 1 everywhere, it is eq. 2.11 as printed.
///
/// Usage:
///   const MagicFormulaCurve mf(tire_params);
///   double f = mf.Force(kappa);        // N
///   bool sliding = mf.BeyondPeak(kappa);
class MagicFormulaCurve {
 public:
  explicit MagicFormulaCurve(const TireParams& p)
      : p_(p),
        peak_slip_(p.E_x > 1.0 ? MagicFormulaPeakSlip(p.B_x, p.C_x, p.D_x_n, p.E_x)
                               : std::numeric_limits<double>::infinity()),
        peak_force_n_(std::isfinite(peak_slip_) ? MagicFormula(p.B_x, p.C_x, p.D_x_n, p.E_x, peak_slip_) : 0.0) {}

  bool BeyondPeak(double x) const { return !(std::abs(x) < peak_slip_); }
  double Force(double x) const {
    return BeyondPeak(x) ? std::copysign(peak_force_n_, x) : MagicFormula(p_.B_x, p_.C_x, p_.D_x_n, p_.E_x, x);
  }
  void ForceWithSlope(double x, double* y, double* dy_dx) const {
    if (BeyondPeak(x)) {
      *y = std::copysign(peak_force_n_, x);
      *dy_dx = 0.0;
      return;
    }
    MagicFormulaWithSlope(p_.B_x, p_.C_x, p_.D_x_n, p_.E_x, x, y, dy_dx);
  }
  double peak_slip() const { return peak_slip_; }  ///< +inf when the force is held nowhere
  double peak_force_n() const { return peak_force_n_; }

 private:
  TireParams p_;
  double peak_slip_, peak_force_n_;
};

class TransientTire {
 public:
  TransientTire(const TireParams& p, double wheel_radius_m)
      : p_(p),
        mf_(p),
        r_(wheel_radius_m),
        c_fk_(p.slip_stiffness()),
        kappa_max_(p.peak_slip_scale * 3.0 * p.D_x_n / p.slip_stiffness()),
        sigma_(p.sigma_kappa0_m) {}

  /// k_V,low of eq. 2.29: blended out above V_low.
  double LowSpeedDamping(double v) const {
    const double av = std::abs(v);
    if (av > p_.v_low_m_s) return 0.0;
    return 0.5 * p_.k_v_low0_ns_per_m * (1.0 + std::cos(std::numbers::pi * av / p_.v_low_m_s));
  }
  /// du/dt of eq. 2.18: -V_sx - |V_x| u / sigma.
  double DeflectionRate(double u, double v, double omega) const { return -(v - r_ * omega) - std::abs(v) * u / sigma_; }
  /// kappa' of eq. 2.28.
  double TransientSlip(double u, double v, double omega) const {
    return u / sigma_ - LowSpeedDamping(v) / c_fk_ * (v - r_ * omega);
  }
  double Force(double u, double v, double omega) const { return mf_.Force(TransientSlip(u, v, omega)); }
  /// After a step: deflection limit below V_low (2.25), then sigma from the new kappa' (2.26;
  /// kappa' of the previous step avoids an algebraic loop). Returns the possibly clamped u.
  double EndOfStep(double u, double v, double omega) {
    if (std::abs(v) < p_.v_low_m_s) {
      const double lim = sigma_ * kappa_max_;
      u = std::clamp(u, -lim, lim);
    }
    const double kappa = TransientSlip(u, v, omega);
    sigma_ = std::max(p_.sigma_kappa0_m * (1.0 - c_fk_ * std::abs(kappa) / (3.0 * p_.D_x_n)), p_.sigma_min_m);
    last_slip_ = kappa;
    return u;
  }
  /// The same with the slip kappa' already known (the integrator's value at the start of the
  /// step, which is "kappa' of the previous step" for the next one): no second evaluation.
  double EndOfStepWithSlip(double u, double v, double kappa) {
    if (std::abs(v) < p_.v_low_m_s) {
      const double lim = sigma_ * kappa_max_;
      u = std::clamp(u, -lim, lim);
    }
    sigma_ = std::max(p_.sigma_kappa0_m * (1.0 - c_fk_ * std::abs(kappa) / (3.0 * p_.D_x_n)), p_.sigma_min_m);
    last_slip_ = kappa;
    return u;
  }
  double sigma_m() const { return sigma_; }
  double slip() const { return last_slip_; }
  double peak_slip() const { return kappa_max_; }  ///< kappa'_max of the deflection limit (2.25)
  const MagicFormulaCurve& curve() const { return mf_; }

 private:
  TireParams p_;
  MagicFormulaCurve mf_;
  double r_;
  double c_fk_;
  double kappa_max_;
  double sigma_;
  double last_slip_ = 0.0;
};

}  // namespace velbench::vehicle
