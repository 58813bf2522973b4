// SPDX-License-Identifier: Apache-2.0
#pragma once
// Small helpers shared by the tests.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <complex>
#include <string>

#include "velbench/bench/three_mass_plant.hpp"
#include "velbench/control/design.hpp"

namespace velbench::testing {

inline control::PlantModel DefaultModel(double J_W = 0.1243) {
  bench::ThreeMassParams p;
  p.J_W_kgm2 = J_W;
  return control::PlantModel::FromPlant(bench::ThreeMassPlant<double>::FromTable(p));
}

/// Every expected pole has a computed pole within `rel` (relative to |expected|, or absolute
/// `rel` for a pole at the origin).
inline ::testing::AssertionResult ContainsPoles(const Eigen::VectorXcd& got,
                                                const std::vector<std::complex<double>>& want, double rel) {
  for (const auto& w : want) {
    double best = 1e300;
    for (Eigen::Index i = 0; i < got.size(); ++i) best = std::min(best, std::abs(got(i) - w));
    const double tol = rel * std::max(std::abs(w), 1.0);
    if (best > tol) {
      return ::testing::AssertionFailure() << "no pole near (" << w.real() << ", " << w.imag() << "): nearest is "
                                           << best << " away (tol " << tol << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

inline std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

}  // namespace velbench::testing
