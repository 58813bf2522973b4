// SPDX-License-Identifier: Apache-2.0
#pragma once
// Offline identification of the three-mass plant (eq. 4.3, ch4a §3.2) from a bench log:
// J_T, J_W, J_Pt2W, K_S, D_S, K_Ax, D_Ax, from the logged machine moment M_M and the known
// powertrain-side moment (inputs) and the measured machine speed (+ the hub speed, if logged).
//
// Usage:
//   PlantLog log = ReadPlantLog("run.csv");                     // columns: fit_log.hpp
//   PlantFitOptions options;
//   options.initial = ThreeMassPlant<double>::FromTable(nominal);  // start of the search
//   PlantFitSummary s = FitPlant(log, options);                  // throws IdentificationError
//   if (s.conditioning.ill_conditioned) warn(s.conditioning.warning);
//   ThreeMassPlant<double> fitted = s.plant;                     // s.parameters: value +- std
//
// What is fitted is what the model has: the plant uses the lumped J_T = J_M + J_S and
// J_Pt2W = J_Ax + [J_D iD² + (J_E + J_g) iD² ig²]/2, so those two lumps are identified, not their
// parts (no bench signal separates J_M from J_S, or the gearbox from the motor).
//
// Method:
//   - Model: ThreeMassPlant<T>::Derivatives itself (its RHS is scalar-templated, so it runs on
//     ceres::Jet directly; nothing is re-implemented here), inputs held over each sample period,
//     integrated by classical RK4 with the log's step (10 kHz: h·ω = 0.13 at the 1305 rad/s mode,
//     local error ~1e-7 relative).
//   - Multiple shooting: the log is cut into segments of `segment_s`; each segment's initial
//     5-state is a parameter block; continuity between segments is a weighted residual (a penalty,
//     not a hard constraint; the summary reports the largest gap relative to the noise). Short
//     segments keep the problem near-convex from a ±30 % start (single shooting over 10 s of a
//     lightly damped plant has many local minima: a 15 % frequency error is many cycles out).
//   - Positivity: the parameters are p = p0·exp(θ), θ free; this also scales them all to O(1).
//   - Stages: segment states with θ held (linear least squares in the states), then all at a
//     soft continuity weight, then all at the final weight (a continuation: faster and more
//     robust than the stiff weight from the start).
//   - Covariance: ceres::Covariance (sparse QR) of θ, scaled by the residual variance
//     s² = SSR/(N - n_params); std(p) = p·std(θ). Rank deficiency or a condition number above
//     `conditioning.max_condition_number` marks the fit ill-conditioned (never silently good).
//   - Quality: RMSE and fit % of the multiple-shooting predictions, and a free-run simulation of
//     the whole log with the fitted plant from the first segment's fitted state.

#include <string>
#include <vector>

#include "velbench/bench/three_mass_plant.hpp"
#include "velbench/fit/fit_log.hpp"
#include "velbench/fit/fit_types.hpp"

namespace velbench::fit {

struct PlantFitOptions {
  bench::ThreeMassPlant<double> initial = bench::ThreeMassPlant<double>::FromTable({});  ///< start
  double segment_s = 0.05;  ///< multiple-shooting segment length
  /// Weight of a continuity gap relative to a speed residual (rad/s per rad/s); twist gaps are
  /// weighted as speeds times kContinuityTwistRate (1000 rad/s, about the fast mode).
  double continuity_weight = 100.0;
  /// Continuation: solve at this weight first, then at continuity_weight (plant_fit.cpp).
  double continuity_weight_start = 10.0;
  bool use_hub_speed = true;  ///< use omega_hub_rad_s when the log has it
  int max_iterations = 100;
  int num_threads = 2;
  double min_duration_s = 1.0;  ///< shorter logs cannot resolve the 17 Hz mode's damping
  ConditioningOptions conditioning;
  bool verbose = false;  ///< Ceres' per-iteration progress to stdout
};

struct PlantFitSummary {
  bench::ThreeMassPlant<double> plant;      ///< the fitted parameters
  std::vector<FittedParameter> parameters;  ///< J_T, J_W, J_Pt2W, K_S, D_S, K_Ax, D_Ax
  Eigen::Matrix<double, 7, 7> covariance;   ///< of the parameters, SI units (NaN if unavailable)
  FitQuality machine_speed;                 ///< multiple-shooting prediction of omega_machine
  FitQuality hub_speed;                     ///< the same for omega_hub (samples = 0 if unused)
  double free_run_rmse_rad_s = 0.0;         ///< machine speed, one simulation over the whole log
  double noise_estimate_rad_s = 0.0;        ///< s = sqrt(SSR/(N - n_params))
  double max_continuity_gap = 0.0;          ///< largest weighted gap / s (1 = one noise std)
  int segments = 0;
  SolverReport solver;
  Conditioning conditioning;
};

PlantFitSummary FitPlant(const PlantLog& log, const PlantFitOptions& options = {});

/// The parameters of a ThreeMassPlant in the order and with the names of the summary.
std::vector<FittedParameter> PlantParameters(const bench::ThreeMassPlant<double>& plant);

}  // namespace velbench::fit
