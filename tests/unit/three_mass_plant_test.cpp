// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/three_mass_plant.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "velbench/control/pole_placement.hpp"

namespace velbench::bench {
namespace {

TEST(ThreeMassParams, DerivedInertiasFollowEq43) {
  ThreeMassParams p;
  EXPECT_NEAR(p.J_T_kgm2(), 0.6243, 1e-12);     // J_M + J_S (ch4a §2.1)
  EXPECT_NEAR(p.J_Pt2W_kgm2(), 4.15162, 1e-5);  // eq. 4.3 (ch4a §2.1, 4.15162)
}

// ch. 4.3 / Fig. 4.5: 0, -2.65 +- j108, -41.2 +- j1310 (within 0.5 %), with J_W = 0.1243 (§3.3).
TEST(ThreeMassPlant, OpenLoopPolesMatchFig45) {
  const auto model = testing::DefaultModel();
  const Eigen::VectorXcd poles = control::SortedEigenvalues(model.A);
  EXPECT_LT(std::abs(poles(0)), 1e-6);
  EXPECT_TRUE(
      testing::ContainsPoles(poles, {{-2.65, 108.0}, {-2.65, -108.0}, {-41.2, 1310.0}, {-41.2, -1310.0}}, 0.005));
}

// ch4a §3.3: with the Table 4.2 value J_W = 0.464 the poles do not match the published ones.
TEST(ThreeMassPlant, TableHubInertiaGivesOtherPoles) {
  const Eigen::VectorXcd poles = control::SortedEigenvalues(testing::DefaultModel(0.464).A);
  EXPECT_TRUE(testing::ContainsPoles(poles, {{-2.01, 93.78}, {-13.52, 808.45}}, 0.002));
  EXPECT_FALSE(testing::ContainsPoles(poles, {{-41.2, 1310.0}}, 0.005));
}

TEST(ThreeMassPlant, DerivativesEqualStateSpaceForm) {
  const auto plant = ThreeMassPlant<double>::FromTable(ThreeMassParams{});
  ThreeMassPlant<double>::StateVector x;
  x << 10.0, 1e-3, 9.5, -2e-2, 9.0;
  const ThreeMassPlant<double>::InputVector u(120.0, -80.0, 3.0);
  const auto dx = plant.Derivatives(x, u);
  const ThreeMassPlant<double>::StateVector expected = plant.A() * x + plant.B() * u;
  EXPECT_LT((dx - expected).norm(), 1e-9 * expected.norm());
}

TEST(ThreeMassPlant, NumericAMatchesSpec) {  // ch4a §3.3 numeric A
  const auto a = testing::DefaultModel().A;
  EXPECT_NEAR(a(0, 1), -274627.6, 0.1);
  EXPECT_NEAR(a(2, 1), 1379324.0, 1.0);
  EXPECT_NEAR(a(4, 3), 1854.698, 1e-3);
  EXPECT_NEAR(testing::DefaultModel().B1(0), 1.601794, 1e-6);
}

}  // namespace
}  // namespace velbench::bench
