// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/encoder.hpp"

#include <numbers>
#include <stdexcept>

namespace velbench::bench {

Encoder::Encoder(const EncoderParams& params, double step_s) : counts_per_rev_(params.counts_per_rev), step_s_(step_s) {
  if (params.counts_per_rev < 0) throw std::invalid_argument("encoder counts_per_rev must be >= 0");
  if (!(step_s > 0.0)) throw std::invalid_argument("encoder step must be positive");
  if (counts_per_rev_ > 0) rad_per_count_ = 2.0 * std::numbers::pi / static_cast<double>(counts_per_rev_);
}

void Encoder::Reset(double omega_rad_s) {
  angle_rad_ = 0.0;
  last_omega_ = omega_rad_s;
  last_counts_ = 0.0;
}

}  // namespace velbench::bench
