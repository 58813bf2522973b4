// SPDX-License-Identifier: Apache-2.0
#pragma once
// Identification of the NARX torque model (spec ch5 §6.5, workflow of Fig 5.22/5.23) and its
// metrics (eq. 5.6, spec §6.7).
//
// What TrainNarx does, and why (the text gives no algorithm: spec §6.4, §12.5):
//   0. normalisation: mean/std per regressor from the training data (the M_e lags share M_e's);
//   1. linear ARX (y0 + L), ordinary least squares on the one-step regressors (Eigen QR): the
//      "linear part" of Fig 5.23, reported as its free-run fit;
//   2. NARX one-step: y0, L from step 1, sigmoid units with small random weights (fixed seed),
//      Levenberg-Marquardt (Ceres, analytic Jacobian, chunks of samples per residual block) on the
//      one-step prediction error -- the cheap, well-posed problem MATLAB's nlarx also solves by
//      default. At most `max_one_step_samples` rows (evenly strided): 100 Hz data is strongly
//      correlated, so striding loses little and keeps the hour-of-data case inside the budget;
//   3. NARX free-run refinement: LM on the simulation error of windows (default 5 s, tiling the
//      whole record) that start from the measured history, with the Jacobian propagated exactly
//      through the output recursion (forward sensitivities); every k-th sample is a residual so
//      that the rows stay <= max_free_run_rows. Level 3 runs the model in free run (spec §6.7), and a
//      one-step-optimal model can drift in free run; short windows keep the problem smooth
//      (long recursions make the cost surface rough) while still penalising drift.
//   Fits are free-run fits (eq. 5.6) over whole records unless named "one-step".
//
// Usage:
//   NarxTrainingOptions o; o.units = 10;
//   NarxTrainingSummary s;
//   NarxModel m = TrainNarx(train, o, &s);
//   NarxMetrics v = EvaluateFreeRun(m, validation);    // v.fit_pct, v.pearson, v.rmse

#include <cstdint>
#include <string>
#include <vector>

#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_model.hpp"

namespace velbench::narx {

/// eq. 5.6: 100 (1 - |y - yhat| / |y - mean(y)|). 100 for yhat = y, 0 for yhat = mean(y),
/// negative when worse than the mean; NaN for a constant y (undefined).
double FitPercent(const std::vector<double>& y, const std::vector<double>& yhat);
/// Pearson correlation; NaN when either signal is constant (undefined, spec §11 A6).
double Pearson(const std::vector<double>& y, const std::vector<double>& yhat);
double Rmse(const std::vector<double>& y, const std::vector<double>& yhat);

struct NarxMetrics {
  double fit_pct = 0.0, pearson = 0.0, rmse_nm = 0.0;
};
NarxMetrics Metrics(const std::vector<double>& y, const std::vector<double>& yhat);

/// Throws NarxDataError(data_file, 0, "sample period ... differs from the model's ...") unless the
/// data's sample period is the model's (within 1e-6 of it): the model must run at its own rate.
/// `velbench narx eval` and velbench.narx_evaluate check this before they simulate.
void CheckSamplePeriod(const NarxModel& model, const NarxData& data, const std::string& data_file);

/// Free run from Reset(me[0]) over the whole record.
std::vector<double> SimulateFreeRun(const NarxModel& model, const NarxData& data);
/// One step ahead with the measured M_e history (me_prev = me[t-1], me[0] at t = 0).
std::vector<double> SimulateOneStep(const NarxModel& model, const NarxData& data);
NarxMetrics EvaluateFreeRun(const NarxModel& model, const NarxData& data);
NarxMetrics EvaluateOneStep(const NarxModel& model, const NarxData& data);

struct NarxTrainingOptions {
  int units = 10;                     ///< toolbox default (spec §6.2); the text gives none
  std::uint64_t seed = 1;             ///< initial sigmoid weights
  double initial_weight_scale = 0.5;  ///< a: s_ij ~ U(-a, a) sqrt(3/15) on the 15 inputs, c_i ~ U(-a, a)
  // One-step stage.
  int max_one_step_samples = 24000;
  int one_step_iterations = 20;  ///< only a start: the one-step optimum at 100 Hz does not carry over to free run
  int chunk_samples = 500;       ///< residuals per Ceres residual block
  // Free-run stage (0 iterations: skip).
  int free_run_iterations = 100;
  double window_s = 5.0;
  int max_free_run_rows = 32000;  ///< residual stride = ceil(samples / this)
  int num_threads = 2;
  bool verbose = false;  ///< Ceres progress to stdout
};

struct NarxStageSummary {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0, seconds = 0.0;
  std::string termination;  ///< Ceres' message
};

struct NarxTrainingSummary {
  NarxModel linear;  ///< the ARX model (units = 0)
  double linear_one_step_fit_pct = 0.0, linear_free_run_fit_pct = 0.0;
  NarxStageSummary one_step, free_run;
  double one_step_fit_pct = 0.0;  ///< NARX on the training data
  double free_run_fit_pct = 0.0;
  double seconds = 0.0;
  int samples = 0, one_step_rows = 0, windows = 0, free_run_stride = 1;
  std::string Report() const;
};

/// Throws std::invalid_argument for too little data (validated with ValidateNarxData first).
NarxModel TrainNarx(const NarxData& train, const NarxTrainingOptions& options, NarxTrainingSummary* summary = nullptr);

/// Step 1 alone: the linear ARX model (units = 0) by least squares on the one-step regressors.
NarxModel FitLinearArx(const NarxData& train);

/// The one-step regressors of sample t (first-sample hold for t < 4; M_e lags from data).
Regressors DataRegressors(const NarxData& data, std::size_t t);

}  // namespace velbench::narx
