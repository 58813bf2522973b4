// SPDX-License-Identifier: Apache-2.0
#pragma once
// How a run walks a drive cycle: CycleCursor (the trace as DriveCycle interpolates it, O(1) per
// step for a run that only goes forward) and PreviewedTrace (the forward-mode driver's view: the
// trace averaged over a window centred on now). Shared by the street model and the roller
// dynamometer, whose drivers follow the cycle the same way.
//
// Usage:
//   CycleCursor cursor(cycle);            double v = cursor.Speed(t), a = cursor.Acceleration(t);
//   PreviewedTrace driver(cycle, 1.0);    double v_d = driver.Speed(t), a_d = driver.Acceleration(t);

#include <algorithm>
#include <cstddef>
#include <vector>

#include "velbench/io/drive_cycle.hpp"

namespace velbench::vehicle {

// Walks the cycle's samples forward with the model time (the run never goes back), so each
// step costs O(1) instead of a binary search; the same linear interpolation as DriveCycle.
class CycleCursor {
 public:
  explicit CycleCursor(const io::DriveCycle& c) : c_(c) { Cache(); }
  void Seek(double t) {
    bool moved = false;
    while (i_ + 2 < c_.time_s.size() && t >= c_.time_s[i_ + 1]) {
      ++i_;
      moved = true;
    }
    if (moved) Cache();
  }
  double Speed(double t) {
    Seek(t);
    if (t <= c_.time_s.front()) return c_.speed_mps.front();
    if (t >= c_.time_s.back()) return c_.speed_mps.back();
    return c_.speed_mps[i_] + slope_ * (t - c_.time_s[i_]);
  }
  double Acceleration(double t) {
    Seek(t);
    if (t < c_.time_s.front() || t > c_.time_s.back()) return 0.0;
    return slope_;
  }
  double Slope(double t) { return c_.slope_rad.empty() ? 0.0 : c_.SlopeAt(t); }

 private:
  void Cache() { slope_ = (c_.speed_mps[i_ + 1] - c_.speed_mps[i_]) / (c_.time_s[i_ + 1] - c_.time_s[i_]); }
  const io::DriveCycle& c_;
  std::size_t i_ = 0;
  double slope_ = 0.0;  // acceleration of the current interval
};

// The driver's view of the cycle in forward mode: the trace averaged over a window centred on
// now. A driver reads ahead (the cycle display, CarMaker's preview driver) and does not jump the
// pedal at every 1 s sample where the linearly interpolated trace changes its acceleration; the
// averaged trace has a continuous acceleration, (v(t + T/2) - v(t - T/2)) / T. Window 0: the
// trace itself.
class PreviewedTrace {
 public:
  PreviewedTrace(const io::DriveCycle& c, double window_s) : c_(c), half_(0.5 * window_s) {
    distance_m_.resize(c.time_s.size(), 0.0);
    for (std::size_t i = 1; i < c.time_s.size(); ++i) {
      distance_m_[i] =
          distance_m_[i - 1] + 0.5 * (c.speed_mps[i] + c.speed_mps[i - 1]) * (c.time_s[i] - c.time_s[i - 1]);
    }
  }
  bool active() const { return half_ > 0.0; }
  double Speed(double t) const { return (DistanceAt(t + half_) - DistanceAt(t - half_)) / (2.0 * half_); }
  double Acceleration(double t) const { return (c_.SpeedAt(t + half_) - c_.SpeedAt(t - half_)) / (2.0 * half_); }

 private:
  // Travelled distance of the trace, extended with the end speeds beyond its ends.
  double DistanceAt(double t) const {
    const auto& ts = c_.time_s;
    if (t <= ts.front()) return c_.speed_mps.front() * (t - ts.front());
    if (t >= ts.back()) return distance_m_.back() + c_.speed_mps.back() * (t - ts.back());
    const auto i = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin()) - 1;
    const double dt = t - ts[i];
    return distance_m_[i] + c_.speed_mps[i] * dt + 0.5 * c_.AccelerationAt(t) * dt * dt;
  }
  const io::DriveCycle& c_;
  double half_;
  std::vector<double> distance_m_;
};

}  // namespace velbench::vehicle
