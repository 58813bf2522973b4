// SPDX-License-Identifier: Apache-2.0
// The C++ design against python-control on the same matrices (golden file made by
// scripts/crosscheck_design.py; the command that regenerates it is in that script's docstring).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "velbench/control/design.hpp"

namespace velbench::control {
namespace {

nlohmann::json LoadGolden() {
  std::ifstream in(testing::SourcePath("tests/golden/design_python_control.json"));
  EXPECT_TRUE(in.good()) << "golden file missing";
  return nlohmann::json::parse(in);
}

PlantModel ModelFrom(const nlohmann::json& g) {
  PlantModel m;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) m.A(r, c) = g["A"][r][c].get<double>();
  for (int i = 0; i < 5; ++i) {
    m.B1(i) = g["B1"][i].get<double>();
    m.C(i) = g["C"][i].get<double>();
  }
  return m;
}

void ExpectRelative(const Eigen::MatrixXd& got, const nlohmann::json& want, double rel, const char* what) {
  ASSERT_EQ(static_cast<std::size_t>(got.size()), want.size()) << what;
  for (Eigen::Index i = 0; i < got.size(); ++i) {
    const double w = want[static_cast<std::size_t>(i)].get<double>();
    EXPECT_NEAR(got.data()[i], w, rel * std::abs(w)) << what << "[" << i << "]";
  }
}

TEST(DesignCrossCheck, GoldenUsesTheDefaultPlantMatrices) {
  const nlohmann::json g = LoadGolden();
  const PlantModel golden = ModelFrom(g);
  const PlantModel ours = testing::DefaultModel();
  EXPECT_LT((golden.A - ours.A).norm(), 1e-12 * ours.A.norm());
  EXPECT_LT((golden.B1 - ours.B1).norm(), 1e-15);
}

TEST(DesignCrossCheck, MatchesPythonControlTo1e6) {
  const nlohmann::json g = LoadGolden();
  const PlantModel m = ModelFrom(g);
  LqWeights lqw;
  LqiWeights lqiw;
  for (int i = 0; i < 5; ++i) lqw.Q_diag(i) = g["weights"]["LQ"]["Q_diag"][i].get<double>();
  for (int i = 0; i < 6; ++i) lqiw.Q_diag(i) = g["weights"]["LQI"]["Q_diag"][i].get<double>();
  lqw.R = g["weights"]["LQ"]["R"].get<double>();
  lqiw.R = g["weights"]["LQI"]["R"].get<double>();

  const LqDesign lq = DesignLq(m, lqw);
  ExpectRelative(lq.K, g["LQ"]["K"], 1e-6, "K_LQ");
  ExpectRelative(lq.L, g["LQ"]["L"], 1e-6, "L_LQ");
  EXPECT_NEAR(lq.F, g["LQ"]["F"].get<double>(), 1e-6 * lq.F);

  const LqiDesign lqi = DesignLqi(m, lqiw);
  Eigen::MatrixXd k(1, 6);
  k << lqi.K_x, lqi.K_xi;
  ExpectRelative(k, g["LQI"]["K"], 1e-6, "K_LQI");
  ExpectRelative(lqi.L, g["LQI"]["L"], 1e-6, "L_LQI");
  EXPECT_NEAR(lqi.F, g["LQI"]["F"].get<double>(), 1e-6 * lqi.F);
}

}  // namespace
}  // namespace velbench::control
