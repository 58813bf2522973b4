// SPDX-License-Identifier: Apache-2.0
// The C++ design reproduces the published chapter-4 gains (ch4a §4.2, §4.3, Table 4.4).
#include "velbench/control/design.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "test_support.hpp"
#include "velbench/control/care.hpp"
#include "velbench/control/loop_analysis.hpp"
#include "velbench/control/pole_placement.hpp"

namespace velbench::control {
namespace {

void ExpectWithinPercent(const Eigen::MatrixXd& got, const std::vector<double>& want, double pct) {
  ASSERT_EQ(got.size(), static_cast<Eigen::Index>(want.size()));
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got.data()[i], want[i], std::abs(want[i]) * pct / 100.0) << "entry " << i;
  }
}

// eq. 4.19: K_LQ = [250.75, -1211.20, 12.07, 612.79, 14.07], F = 277 (4.3.2.1), within 1 %.
TEST(Design, LqReproducesPublishedGains) {
  DesignSummary s;
  const LqDesign lq = DesignLq(testing::DefaultModel(), LqWeights{}, &s);
  ExpectWithinPercent(lq.K, {250.75, -1211.20, 12.07, 612.79, 14.07}, 1.0);
  EXPECT_NEAR(lq.F, 277.0, 2.77);
  EXPECT_LT(s.care_relative_residual, 1e-12);
  EXPECT_LT(s.observer_pole_error, 1e-9);
}

// eq. 4.22: K_LQI = [256.1, -1602.7, 13.1, 328.9, 51.3, 2582], F = 320.5 (4.3.2.2), within 1 %.
TEST(Design, LqiReproducesPublishedGains) {
  const LqiDesign lqi = DesignLqi(testing::DefaultModel(), LqiWeights{});
  Eigen::MatrixXd k(1, 6);
  k << lqi.K_x, lqi.K_xi;
  ExpectWithinPercent(k, {256.1, -1602.7, 13.1, 328.9, 51.3, 2582.0}, 1.0);
  EXPECT_NEAR(lqi.F, 320.5, 3.205);
  EXPECT_NEAR(lqi.K_xi, std::sqrt(1e10 / 1500.0), 1e-6);  // K_xi = sqrt(q_xi / R), ch4a §4.3
}

// Observer gains of eq. 4.19/4.22: placement at the state-feedback poles. The two tiny entries
// (printed 0.01 / -0.08 / -0.04) are quoted to one significant digit, so they are compared absolutely.
TEST(Design, ObserverGainsMatchPublished) {
  const auto model = testing::DefaultModel();
  const LqDesign lq = DesignLq(model, LqWeights{});
  const LqiDesign lqi = DesignLqi(model, LqiWeights{});
  const std::vector<double> l_lq = {401.65, 0.01, 97.35, -0.08, 3.38};
  const std::vector<double> l_lqi = {410.29, 0.01, 105.91, -0.04, 12.31};
  for (int i : {0, 2, 4}) {
    EXPECT_NEAR(lq.L(i), l_lq[static_cast<std::size_t>(i)], 0.01 * std::abs(l_lq[static_cast<std::size_t>(i)]));
    EXPECT_NEAR(lqi.L(i), l_lqi[static_cast<std::size_t>(i)], 0.01 * std::abs(l_lqi[static_cast<std::size_t>(i)]));
  }
  for (int i : {1, 3}) {
    EXPECT_NEAR(lq.L(i), l_lq[static_cast<std::size_t>(i)], 0.005);
    EXPECT_NEAR(lqi.L(i), l_lqi[static_cast<std::size_t>(i)], 0.005);
  }
}

// Table 4.4, LQ: -16.4 +- j41.9, -62.9 +- j1300, -331 (state feedback and observer alike).
TEST(Design, LqClosedLoopPolesMatchTable44) {
  const auto model = testing::DefaultModel();
  const std::vector<std::complex<double>> table = {
      {-16.4, 41.9}, {-16.4, -41.9}, {-62.9, 1300.0}, {-62.9, -1300.0}, {-331.0, 0.0}};
  for (const LqDesign& lq : {DesignLq(model, LqWeights{}), PublishedLq()}) {
    EXPECT_TRUE(testing::ContainsPoles(SortedEigenvalues(model.A - model.B1 * lq.K), table, 0.005));
    EXPECT_TRUE(testing::ContainsPoles(SortedEigenvalues(model.A - lq.L * model.C), table, 0.005));
    const Eigen::VectorXcd all = DelayFreeClosedLoopPoles(model, LoopController::Lq(lq, model));
    EXPECT_EQ(all.size(), 10);  // 5 controller + 5 observer poles (ch4a §4.5)
    EXPECT_TRUE(testing::ContainsPoles(all, table, 0.005));
  }
}

// Table 4.4, LQI (-9.49; -16.1 +- j41.6; -62.9 +- j1300; -330 and observer -15 +- j45.1, -342)
// and PI (-9.53; -15.6 +- j37.2; -71.7 +- j1300; -320).
TEST(Design, LqiAndPiClosedLoopPolesMatchTable44) {
  const auto model = testing::DefaultModel();
  const Eigen::VectorXcd lqi =
      DelayFreeClosedLoopPoles(model, LoopController::Lqi(DesignLqi(model, LqiWeights{}), model));
  EXPECT_EQ(lqi.size(), 11);
  EXPECT_TRUE(testing::ContainsPoles(
      lqi, {{-9.49, 0}, {-16.1, 41.6}, {-62.9, 1300}, {-330, 0}, {-15.0, 45.1}, {-342, 0}}, 0.01));
  const Eigen::VectorXcd pi = DelayFreeClosedLoopPoles(model, LoopController::Pi(PiGains{}));
  EXPECT_EQ(pi.size(), 6);
  EXPECT_TRUE(testing::ContainsPoles(pi, {{-9.53, 0}, {-15.6, 37.2}, {-71.7, 1300}, {-320, 0}}, 0.01));
}

// eq. 4.15: F gives unit DC gain from w_ref to y.
TEST(Design, PrecompensatorGivesUnitDcGain) {
  const auto m = testing::DefaultModel();
  const LqDesign lq = DesignLq(m, LqWeights{});
  const Matrix5d closed = m.A - m.B1 * lq.K;
  const double dc = (m.C * (-closed).fullPivLu().solve(m.B1))(0, 0) * lq.F;
  EXPECT_NEAR(dc, 1.0, 1e-12);
}

TEST(Care, SolvesScalarProblemExactly) {
  // a = 1, b = 1, q = 3, r = 1: p^2 - 2p - 3 = 0 -> p = 3.
  const Eigen::MatrixXd p = SolveCare(Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                      Eigen::MatrixXd::Constant(1, 1, 3.0), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_NEAR(p(0, 0), 3.0, 1e-14);
}

TEST(PolePlacement, PlacesDesiredPolesAndRejectsBadInput) {
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, -2, -3;
  const Eigen::VectorXd b = Eigen::Vector2d(0, 1);
  Eigen::VectorXcd poles(2);
  poles << std::complex<double>(-5, 2), std::complex<double>(-5, -2);
  const Eigen::RowVectorXd k = PlaceSingleInput(a, b, poles);
  EXPECT_TRUE(testing::ContainsPoles(SortedEigenvalues(a - b * k), {{-5, 2}, {-5, -2}}, 1e-12));
  Eigen::VectorXcd bad(2);
  bad << -1.0, -5.0;  // -1 is an eigenvalue of a
  EXPECT_THROW(PlaceSingleInput(a, b, bad), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::control
