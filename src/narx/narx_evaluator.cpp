// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx/narx_evaluator.hpp"

#include <utility>

namespace velbench::narx {

NarxEvaluator::NarxEvaluator(NarxModel model) : model_(std::move(model)) {
  model_.Validate();
  // 1/scale once here so that Step multiplies (NarxModel::Output uses the same product: the two
  // agree bit for bit).
  for (int j = 0; j < kRegressors; ++j) inv_scale_[j] = 1.0 / model_.scale[j];
  Reset(0.0);
}

void NarxEvaluator::Reset(double me_initial) {
  me_.fill(me_initial);
  vx_.fill(0.0);
  sd_.fill(0.0);
  w_.fill(0.0);
  head_ = 0;
  moment_head_ = 0;
  steps_ = 0;
}

void NarxEvaluator::Assemble() {
  for (int k = 0; k < kInputLags; ++k) {
    int slot = head_ - k;
    if (slot < 0) slot += kInputLags;
    regressors_[VxIndex(k)] = vx_[slot];
    regressors_[PedalIndex(k)] = sd_[slot];
    regressors_[OmegaIndex(k)] = w_[slot];
  }
  for (int k = 1; k <= kOutputLags; ++k) {
    int slot = moment_head_ - (k - 1);
    if (slot < 0) slot += kOutputLags;
    regressors_[MomentIndex(k)] = me_[slot];
  }
  for (int j = 0; j < kRegressors; ++j) z_[j] = (regressors_[j] - model_.mean[j]) * inv_scale_[j];
}

double NarxEvaluator::Advance(double vx, double sd, double w) {
  if (steps_ == 0) {
    // First-sample hold: all input lags take the first sample.
    vx_.fill(vx);
    sd_.fill(sd);
    w_.fill(w);
    head_ = 0;
  } else {
    head_ = head_ + 1 == kInputLags ? 0 : head_ + 1;
    vx_[head_] = vx;
    sd_[head_] = sd;
    w_[head_] = w;
  }
  Assemble();
  const double y = model_.OutputNormalised(z_);
  // The output becomes M_e(t-1) of the next step.
  moment_head_ = moment_head_ + 1 == kOutputLags ? 0 : moment_head_ + 1;
  me_[moment_head_] = y;
  ++steps_;
  return y;
}

double NarxEvaluator::Step(double vx_m_s, double pedal_pct, double omega_rad_s) {
  return Advance(vx_m_s, pedal_pct, omega_rad_s);
}

double NarxEvaluator::Step(double vx_m_s, double pedal_pct, double omega_rad_s, double measured_me_prev) {
  me_[moment_head_] = measured_me_prev;  // replaces the model's own M_e(t-1)
  return Advance(vx_m_s, pedal_pct, omega_rad_s);
}

}  // namespace velbench::narx
