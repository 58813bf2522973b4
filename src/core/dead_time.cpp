// SPDX-License-Identifier: Apache-2.0
#include "velbench/core/dead_time.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace velbench::core {

DeadTime::DeadTime(double delay_s, double step_s, double initial) : delay_s_(delay_s) {
  if (!(step_s > 0.0)) throw std::invalid_argument("DeadTime: step must be positive");
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s)) {
    throw std::invalid_argument("DeadTime: delay must be finite and >= 0");
  }
  const double samples = delay_s / step_s;
  // Snap to a whole sample when the ratio is one up to rounding (0.7e-3 / 1e-4 = 6.999...).
  const double nearest = std::round(samples);
  const double exact = std::abs(samples - nearest) < 1e-9 ? nearest : samples;
  whole_ = static_cast<std::size_t>(std::floor(exact));
  fraction_ = exact - std::floor(exact);
  interpolate_ = fraction_ != 0.0;
  length_ = whole_ + 1;
  buffer_.assign(length_, initial);
}

void DeadTime::Reset(double value) { std::fill(buffer_.begin(), buffer_.end(), value); }

}  // namespace velbench::core
