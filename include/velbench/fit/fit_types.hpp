// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pieces every identification summary shares: a fitted parameter with its standard deviation,
// the fit quality, the solver's report and the conditioning verdict.
//
// Usage:
//   PlantFitSummary s = FitPlant(log, {});
//   for (const FittedParameter& p : s.parameters) printf("%s = %g +- %g\n", p.name.c_str(), p.value, p.std_dev);
//   if (s.conditioning.ill_conditioned) puts(s.conditioning.warning.c_str());

#include <Eigen/Core>
#include <string>
#include <vector>

namespace velbench::fit {

struct FittedParameter {
  std::string name;
  std::string unit;
  double value = 0.0;
  double std_dev = 0.0;  ///< from the covariance; NaN when the covariance is unavailable
  double initial = 0.0;  ///< the start value of the optimisation
};

struct FitQuality {
  std::size_t samples = 0;  ///< measured samples the residuals cover (all outputs)
  double rmse = 0.0;        ///< root mean square of the output residuals, output units
  /// 100 (1 - |y - y_hat| / |y - mean(y)|), the normalised-RMSE fit of System Identification
  /// practice (MATLAB's compare): 100 is perfect, 0 no better than the mean.
  double fit_percent = 0.0;
};

struct SolverReport {
  int iterations = 0;         ///< Ceres iterations, all stages
  double wall_s = 0.0;        ///< the whole fit, including covariance
  double initial_cost = 0.0;  ///< Ceres cost (1/2 sum r^2) of the last stage
  double final_cost = 0.0;
  bool converged = false;  ///< Ceres reported CONVERGENCE
  std::string message;     ///< Ceres' termination message
};

/// Whether the data determine the parameters. The covariance is computed in scaled coordinates
/// (log-parameters, or parameters divided by their start values), so its condition number is
/// dimensionless: it compares the best and worst determined directions in relative terms.
struct Conditioning {
  bool covariance_available = false;  ///< ceres::Covariance succeeded (Jacobian numerically full rank)
  double condition_number = 0.0;      ///< of the scaled covariance (inf when not available)
  double max_relative_std = 0.0;      ///< largest std_dev / |value| over the parameters
  bool ill_conditioned = false;
  std::string warning;  ///< why, in words (empty when well conditioned)
};

/// Thresholds of the ill-conditioned verdict, shared by the three fits.
struct ConditioningOptions {
  double max_condition_number = 1e10;  ///< of the scaled covariance
  double max_relative_std = 0.1;       ///< a parameter known to worse than 10 % is not identified
};

/// The verdict for a scaled covariance (NaN-free, symmetric) of the named parameters.
Conditioning JudgeCovariance(const Eigen::MatrixXd& scaled_covariance, const std::vector<FittedParameter>& parameters,
                             const ConditioningOptions& options);
/// The verdict when ceres::Covariance failed (rank-deficient Jacobian).
Conditioning RankDeficient(const std::string& detail);

/// RMSE and fit % of predictions against measurements.
FitQuality Quality(const std::vector<double>& measured, const std::vector<double>& predicted);

}  // namespace velbench::fit
