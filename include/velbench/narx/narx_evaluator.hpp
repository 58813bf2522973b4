// SPDX-License-Identifier: Apache-2.0
#pragma once
// Sample-by-sample evaluation of a NarxModel, fit for the 100 Hz real-time loop of model level 3:
// fixed-size ring buffers for the input and moment histories, no allocation after construction.
//
// Initial-history rule (spec §11 A4): FIRST-SAMPLE HOLD. After Reset(me_initial) the first Step
// fills every input lag with that step's own values (Vx(t-k) = Vx(0) for k > t), and the moment
// lags hold me_initial (M_e(t-k) = me_initial for k > t). A car that stands still with the pedal
// released is thus in a consistent steady state from the first sample, which zeros would not be
// for the speed inputs of a moving start.
//
// Two modes (spec §11 A8), selectable per step:
//   free run  Step(vx, sd, w):          the moment lags are the model's own past outputs
//                                       (what level 3 does: only SD, Vx, w are known, spec §6.7);
//   one step  Step(vx, sd, w, me_prev): M_e(t-1) is the measured value me_prev; a run of one-step
//                                       calls thus uses measured M_e(t-1..t-4) (after 4 steps).
// Step must be called once per model.sample_period_s (default 0.01 s = 100 Hz).
//
// Usage:
//   NarxEvaluator ev(model);            // copies the model; allocates here only
//   ev.Reset(0.0);
//   for (...) me = ev.Step(vx_m_s, pedal_pct, omega_wheel_rad_s);

#include <array>

#include "velbench/narx/narx_model.hpp"

namespace velbench::narx {

class NarxEvaluator {
 public:
  explicit NarxEvaluator(NarxModel model);

  /// Starts a new record: the next Step is sample 0 (first-sample hold, see above).
  void Reset(double me_initial);
  /// Free run: M_e at this sample, fed back as M_e(t-1) of the next.
  double Step(double vx_m_s, double pedal_pct, double omega_rad_s);
  /// One step ahead: `measured_me_prev` (M_e at the previous sample, N*m) replaces the model's own
  /// previous output before the prediction (at sample 0 pass the initial moment).
  double Step(double vx_m_s, double pedal_pct, double omega_rad_s, double measured_me_prev);

  /// The raw regressors of the last Step (order of narx_model.hpp), for tests and diagnostics.
  const Regressors& last_regressors() const { return regressors_; }
  const NarxModel& model() const { return model_; }
  long long steps() const { return steps_; }

 private:
  double Advance(double vx, double sd, double w);
  void Assemble();

  NarxModel model_;
  Regressors inv_scale_{};
  // Ring buffers: head_ is the slot of the newest input sample; moment_head_ of M_e(t-1).
  std::array<double, kInputLags> vx_{}, sd_{}, w_{};
  std::array<double, kOutputLags> me_{};
  int head_ = 0, moment_head_ = 0;
  long long steps_ = 0;
  Regressors regressors_{}, z_{};
};

}  // namespace velbench::narx
