// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/tire.hpp"

#include <limits>

namespace velbench::vehicle {

double MagicFormulaPeakSlip(double B, double C, double D, double E) {
  // Scan for the first sign change of the slope, then bisect it (the slope is smooth there).
  constexpr double kScanStep = 1e-4, kScanEnd = 10.0;
  auto slope = [&](double x) {
    double y = 0.0, dy = 0.0;
    MagicFormulaWithSlope(B, C, D, E, x, &y, &dy);
    return dy;
  };
  double lo = 0.0;
  for (double hi = kScanStep; hi <= kScanEnd; hi += kScanStep) {
    if (slope(hi) > 0.0) {
      lo = hi;
      continue;
    }
    for (int i = 0; i < 80; ++i) {
      const double mid = 0.5 * (lo + hi);
      (slope(mid) > 0.0 ? lo : hi) = mid;
    }
    return lo;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace velbench::vehicle
