// SPDX-License-Identifier: Apache-2.0
#pragma once
// Road-load coefficients from a coast-down: F(v) = F0 + F1 v + F2 v², with
//
//   m lambda dv/dt = -F(v)      (level road, no wind, drive disengaged; eq. 2.1-2.5)
//
// m (test mass) and lambda (rotational mass factor of eq. 2.5) known.
//
// Usage:
//   CoastdownLog log = ReadCoastdownLog("coast.csv");  // time_s, speed_m_s; # mass_kg, # rotational_mass_factor
//   CoastdownFitSummary s = FitCoastdown(log, {});      // options.mass_kg etc. override the log
//   double f2 = s.coefficients.F2_n_per_m2_s2;
//
// Method: start from the linear regression of -m lambda dv/dt (central differences over ±1 s) on
// [1, v, v²], the classic coast-down evaluation; then refine by single shooting of the ODE
// (RK4 at the log step) with the initial speed as a fourth parameter, which removes the
// differentiation-noise bias of the regression. The covariance (dense SVD) is computed in
// coordinates F0, F1 v_m, F2 v_m² divided by the mean force (v_m: mean speed), so each term is a
// force share and the condition number compares like with like. F1 is not sign-constrained
// (real coast-downs often give a small negative F1).

#include <optional>
#include <vector>

#include "velbench/fit/fit_log.hpp"
#include "velbench/fit/fit_types.hpp"

namespace velbench::fit {

struct RoadLoadCoefficients {
  double F0_n = 0.0;
  double F1_n_per_m_s = 0.0;
  double F2_n_per_m2_s2 = 0.0;
  double Force(double v) const { return F0_n + F1_n_per_m_s * v + F2_n_per_m2_s2 * v * v; }
};

struct CoastdownFitOptions {
  std::optional<double> mass_kg;                 ///< overrides the log's metadata
  std::optional<double> rotational_mass_factor;  ///< likewise
  double min_speed_ratio = 2.0;                  ///< v_max / v_min below this cannot separate F0, F1, F2
  int max_iterations = 100;
  ConditioningOptions conditioning;
  bool verbose = false;
};

struct CoastdownFitSummary {
  RoadLoadCoefficients coefficients;
  std::vector<FittedParameter> parameters;  ///< F0, F1, F2
  RoadLoadCoefficients regression;          ///< the differentiation-based start value
  double mass_kg = 0.0, rotational_mass_factor = 0.0;
  double initial_speed_m_s = 0.0;  ///< fitted v(t0)
  FitQuality speed;
  double noise_estimate_m_s = 0.0;
  SolverReport solver;
  Conditioning conditioning;
};

CoastdownFitSummary FitCoastdown(const CoastdownLog& log, const CoastdownFitOptions& options = {});

/// The speed trace of a coast-down from v0 (RK4 with `substeps` per log step).
std::vector<double> SimulateCoastdown(const RoadLoadCoefficients& f, double mass_kg, double rotational_mass_factor,
                                      double v0_m_s, double step_s, std::size_t samples, int substeps = 1);

}  // namespace velbench::fit
