// SPDX-License-Identifier: Apache-2.0
#include "velbench/scenario/smooth_profile.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace velbench::scenario {

SmoothProfile& SmoothProfile::To(double t_start_s, double duration_s, double level) {
  if (!(duration_s >= 0.0) || !std::isfinite(t_start_s) || !std::isfinite(level)) {
    throw std::invalid_argument("SmoothProfile: bad transition");
  }
  if (!segments_.empty() && t_start_s < segments_.back().t0 + segments_.back().duration) {
    throw std::invalid_argument("SmoothProfile: transitions must not overlap");
  }
  segments_.push_back({t_start_s, duration_s, final_level(), level});
  return *this;
}

double SmoothProfile::operator()(double t_s) const {
  double value = initial_;
  for (const Segment& s : segments_) {
    if (t_s < s.t0) break;
    if (s.duration == 0.0 || t_s >= s.t0 + s.duration) {
      value = s.level;
      continue;
    }
    const double tau = (t_s - s.t0) / s.duration;
    return s.from + (s.level - s.from) * (tau - std::sin(2.0 * std::numbers::pi * tau) / (2.0 * std::numbers::pi));
  }
  return value;
}

std::vector<double> SmoothProfile::change_times() const {
  std::vector<double> t;
  for (const Segment& s : segments_) t.push_back(s.t0);
  return t;
}

}  // namespace velbench::scenario
