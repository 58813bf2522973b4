// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/speed_controllers.hpp"
#include "velbench/control/axle_controller.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace velbench::control {
namespace {

TEST(PiSpeedController, ProportionalAndIntegralParts) {
  PiSpeedController pi(PiGains{260.0, 2050.0}, 1e-4);
  EXPECT_DOUBLE_EQ(pi.Update(1.0, 0.0), 260.0);  // integral still zero at the first step
  EXPECT_NEAR(pi.Update(1.0, 0.0), 260.0 + 2050.0 * 1e-4, 1e-12);
}

TEST(PiSpeedController, HoldsIntegralWhileSaturated) {
  PiSpeedController pi(PiGains{260.0, 2050.0}, 1e-4, MomentLimit{100.0});
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(pi.Update(10.0, 0.0), 100.0);
  // No windup: as soon as the error reverses, the output leaves the limit.
  EXPECT_LT(pi.Update(0.0, 0.5), 0.0);
}

TEST(ControllerKind, ParsesNamesCaseInsensitively) {
  EXPECT_EQ(ParseControllerKind("lqi"), ControllerKind::kLqi);
  EXPECT_EQ(ParseControllerKind("PI"), ControllerKind::kPi);
  EXPECT_THROW(ParseControllerKind("MPC"), std::invalid_argument);
}

// The ZOH observer converges to the true state of the plant it models.
TEST(LqSpeedController, ObserverTracksModelState) {
  const PlantModel m = testing::DefaultModel();
  LqSpeedController lq(m, PublishedLq(), 1e-4);
  Vector5d x = Vector5d::Zero();
  x(0) = 5.0;  // initial speed the observer does not know
  const double h = 1e-4;
  for (int k = 0; k < 10000; ++k) {
    const double u = lq.Update(5.0, x(0));
    for (int i = 0; i < 100; ++i) x += (m.A * x + m.B1 * u) * (h / 100);  // fine Euler substeps
  }
  EXPECT_NEAR(lq.estimate()(0), x(0), 1e-3);
  EXPECT_NEAR(x(0), 5.0, 0.05);  // and the loop settles at the reference (unit DC gain via F)
}

}  // namespace
}  // namespace velbench::control

namespace velbench::control {
namespace {

TEST(AxleControllerKind, ParsesLqiStar) {
  EXPECT_EQ(ParseAxleControllerKind("LQI*"), AxleControllerKind::kLqiStar);
  EXPECT_EQ(ParseAxleControllerKind("lqi*"), AxleControllerKind::kLqiStar);
  EXPECT_EQ(ParseAxleControllerKind("lq"), AxleControllerKind::kLq);
  EXPECT_THROW(ParseAxleControllerKind("LQ*"), std::invalid_argument);
  EXPECT_THROW(ParseAxleControllerKind("*"), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::control
