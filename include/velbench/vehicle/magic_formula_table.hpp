// SPDX-License-Identifier: Apache-2.0
#pragma once
// The longitudinal Magic Formula and its slope, tabulated for the model loop: cubic Hermite
// interpolation on 8192 intervals over |slip| <= 1 (the exact function, with its exact slope, at
// the nodes), the exact formula outside. Maximum error below 1e-9 of D over the range (tested);
// it replaces two atan, a sin and a cos per axle and step with a few multiplications. Beyond the
// peak slip the force holds its peak (MagicFormulaCurve, tire.hpp: E_x > 1 reverses it there).
//
// Usage:
//   MagicFormulaTable mf(tire);
//   double f, df; mf.Evaluate(slip, &f, &df);

#include <vector>

#include "velbench/vehicle/tire.hpp"

namespace velbench::vehicle {

class MagicFormulaTable {
 public:
  explicit MagicFormulaTable(const TireParams& p, int intervals = 8192, double range = 1.0)
      : p_(p),
        curve_(p),
        range_(range),
        step_(2.0 * range / intervals),
        inv_step_(intervals / (2.0 * range)),
        y_(static_cast<std::size_t>(intervals) + 1),
        dy_(static_cast<std::size_t>(intervals) + 1) {
    for (int i = 0; i <= intervals; ++i) {
      MagicFormulaWithSlope(p.B_x, p.C_x, p.D_x_n, p.E_x, -range + i * step_, &y_[static_cast<std::size_t>(i)],
                            &dy_[static_cast<std::size_t>(i)]);
    }
  }

  const MagicFormulaCurve& curve() const { return curve_; }
  void Evaluate(double x, double* y, double* dy) const {
    if (!(x > -range_ && x < range_) || curve_.BeyondPeak(x)) {
      curve_.ForceWithSlope(x, y, dy);
      return;
    }
    const double s = (x + range_) * inv_step_;
    const auto i = static_cast<std::size_t>(s);
    const double t = s - static_cast<double>(i);
    const double y0 = y_[i], y1 = y_[i + 1], m0 = dy_[i] * step_, m1 = dy_[i + 1] * step_;
    const double t2 = t * t, t3 = t2 * t;
    *y = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * m1;
    *dy = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * m1) *
          inv_step_;
  }

 private:
  TireParams p_;
  MagicFormulaCurve curve_;
  double range_, step_, inv_step_;
  std::vector<double> y_, dy_;
};

}  // namespace velbench::vehicle
