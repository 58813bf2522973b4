// SPDX-License-Identifier: Apache-2.0
#pragma once
// Incremental-encoder speed measurement on the loading machine (ch4a §3.6, eq. 4.6 for its delay).
// The speed is the difference of two quantised angle readings over one step. With
// counts_per_rev = 0 the encoder is ideal and passes the speed through.
// The angle between samples is integrated with the trapezoidal rule from the sampled speed,
// which is exact for the linear speed change of one step and within O(step^3) otherwise.
//
// Usage:
//   Encoder encoder({.counts_per_rev = 4096}, 1e-4);
//   double w_meas = encoder.Step(w_M);

#include <cmath>
#include <cstdint>

namespace velbench::bench {

struct EncoderParams {
  std::int64_t counts_per_rev = 0;  ///< 0 = ideal (no quantisation)
};

class Encoder {
 public:
  Encoder(const EncoderParams& params, double step_s);

  double Step(double omega_rad_s) {
    if (counts_per_rev_ == 0) return omega_rad_s;
    angle_rad_ += 0.5 * (omega_rad_s + last_omega_) * step_s_;
    last_omega_ = omega_rad_s;
    const double counts = std::floor(angle_rad_ / rad_per_count_);
    const double speed = (counts - last_counts_) * rad_per_count_ / step_s_;
    last_counts_ = counts;
    return speed;
  }

  void Reset(double omega_rad_s = 0.0);
  double resolution_rad_s() const { return counts_per_rev_ == 0 ? 0.0 : rad_per_count_ / step_s_; }

 private:
  std::int64_t counts_per_rev_;
  double step_s_;
  double rad_per_count_ = 0.0;
  double angle_rad_ = 0.0;
  double last_omega_ = 0.0;
  double last_counts_ = 0.0;
};

}  // namespace velbench::bench
