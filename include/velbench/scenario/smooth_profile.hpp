// SPDX-License-Identifier: Apache-2.0
#pragma once
// A reference signal made of levels joined by smooth transitions. A transition from a to b over
// [t0, t0 + T] follows a + (b - a) s(tau), s(tau) = tau - sin(2 pi tau) / (2 pi), tau = (t - t0)/T:
// its slope is zero at both ends, so a speed profile built this way has a raised-cosine
// acceleration pulse (the "integrated smooth acceleration profile" of 4.3.4, which avoids moment
// spikes). A transition of duration 0 is a step.
//
// Usage:
//   SmoothProfile speed(0.0);
//   speed.To(0.5, 0.4, 104.7);      // 0 -> 104.7 rad/s between 0.5 s and 0.9 s
//   double w_ref = speed(t);

#include <vector>

namespace velbench::scenario {

class SmoothProfile {
 public:
  explicit SmoothProfile(double initial = 0.0) : initial_(initial) {}

  /// Appends a transition starting at t_start_s (not before the previous one ends).
  SmoothProfile& To(double t_start_s, double duration_s, double level);

  double operator()(double t_s) const;
  double final_level() const { return segments_.empty() ? initial_ : segments_.back().level; }
  /// Times at which the profile changes (starts of transitions).
  std::vector<double> change_times() const;

 private:
  struct Segment {
    double t0, duration, from, level;
  };
  double initial_;
  std::vector<Segment> segments_;
};

}  // namespace velbench::scenario
