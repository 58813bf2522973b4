// SPDX-License-Identifier: Apache-2.0
#pragma once
// Seeded random numbers that are the same on every platform and library: std::mt19937_64 is
// fully specified by the standard, and the conversion to [0, 1) is done here (53 bits) instead
// of by std::uniform_real_distribution, whose algorithm is implementation-defined.
//
// Usage:
//   core::Random rng(seed);
//   double x = rng.Uniform(-0.5, 0.5);

#include <cstdint>
#include <random>

namespace velbench::core {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace velbench::core
