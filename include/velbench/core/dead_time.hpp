// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pure dead time e^(-sT) as a sampled delay line: Step(x[k]) returns x(t_k - T).
// A delay that is not a whole number of steps is linearly interpolated between the two
// neighbouring samples (T = (n + f) * step: (1 - f) x[k-n] + f x[k-n-1]).
// The ring buffer is allocated once, in the constructor; Step never allocates.
//
// Usage:
//   DeadTime measurement_delay(0.7e-3, 1e-4);   // T_m = 0.7 ms at 10 kHz: 7 samples
//   double y_meas = measurement_delay.Step(omega_M);

#include <cstddef>
#include <vector>

namespace velbench::core {

class DeadTime {
 public:
  DeadTime() : DeadTime(0.0, 1.0) {}
  /// delay_s >= 0, step_s > 0; the line starts filled with `initial`.
  DeadTime(double delay_s, double step_s, double initial = 0.0);

  /// Pushes x[k] and returns the delayed value for the same instant.
  double Step(double x) {
    // The line holds x[k-L] .. x[k-1] (L = whole + 1), oldest_ points at x[k-L] = x[k-n-1]: it
    // is read, overwritten with x[k], and the next slot is then x[k-n]. One compare per step, no
    // index arithmetic (10 kHz x four dead times on the bench).
    double* line = buffer_.data();
    const double older = line[oldest_];
    line[oldest_] = x;
    oldest_ = oldest_ + 1 == length_ ? 0 : oldest_ + 1;
    const double newer = line[oldest_];
    if (!interpolate_) return newer;
    return (1.0 - fraction_) * newer + fraction_ * older;
  }

  void Reset(double value);
  double delay_s() const { return delay_s_; }
  std::size_t whole_samples() const { return whole_; }
  double fraction() const { return fraction_; }

 private:
  double delay_s_;
  std::size_t whole_;
  double fraction_;
  bool interpolate_;  ///< fraction_ != 0
  std::vector<double> buffer_;
  std::size_t length_;  ///< buffer_.size() = whole_ + 1
  std::size_t oldest_ = 0;
};

}  // namespace velbench::core
