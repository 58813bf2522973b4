// SPDX-License-Identifier: Apache-2.0
// The bench daemon's lifecycle rules (issue 16): which command each state accepts, and why not.
#include "velbench/daemon/bench_lifecycle.hpp"

#include <gtest/gtest.h>

#include <string>

namespace velbench::daemon {
namespace {

constexpr Lifecycle kAll[] = {Lifecycle::kUnconfigured, Lifecycle::kInactive, Lifecycle::kActive, Lifecycle::kFault,
                              Lifecycle::kEstop};

TEST(BenchLifecycle, EstopAndStatusAreAlwaysAccepted) {
  for (Lifecycle s : kAll) {
    EXPECT_TRUE(Admit(s, OperatorCommand::kEstop).accepted) << ToString(s);
    EXPECT_TRUE(Admit(s, OperatorCommand::kStatus).accepted) << ToString(s);
  }
}

TEST(BenchLifecycle, StartOnlyFromInactive) {
  for (Lifecycle s : kAll) {
    const CommandVerdict v = Admit(s, OperatorCommand::kStart);
    EXPECT_EQ(v.accepted, s == Lifecycle::kInactive) << ToString(s);
  }
  const CommandVerdict v = Admit(Lifecycle::kActive, OperatorCommand::kStart);
  EXPECT_NE(std::string(v.reason).find("START while ACTIVE"), std::string::npos) << v.reason;
  EXPECT_NE(std::string(Admit(Lifecycle::kFault, OperatorCommand::kStart).reason).find("RESET"), std::string::npos);
}

TEST(BenchLifecycle, ResetOnlyInFaultStopOnlyWhenActive) {
  for (Lifecycle s : kAll) {
    EXPECT_EQ(Admit(s, OperatorCommand::kReset).accepted, s == Lifecycle::kFault) << ToString(s);
    EXPECT_EQ(Admit(s, OperatorCommand::kStop).accepted, s == Lifecycle::kActive) << ToString(s);
  }
  EXPECT_NE(std::string(Admit(Lifecycle::kInactive, OperatorCommand::kReset).reason).find("not in FAULT"),
            std::string::npos);
}

TEST(BenchLifecycle, ShutdownNotWhileTheMachinesMayCarryTorque) {
  for (Lifecycle s : kAll) {
    EXPECT_EQ(Admit(s, OperatorCommand::kShutdown).accepted, s != Lifecycle::kActive && s != Lifecycle::kEstop)
        << ToString(s);
  }
}

TEST(BenchLifecycle, CommandCodesAndNamesRoundTrip) {
  for (int code = 0; code <= 5; ++code) {
    const auto c = OperatorCommandFromCode(code);
    ASSERT_TRUE(c.has_value()) << code;
    EXPECT_EQ(static_cast<int>(*c), code);
    EXPECT_EQ(OperatorCommandFromName(ToString(*c)), c);
  }
  EXPECT_EQ(OperatorCommandFromName("estop"), OperatorCommand::kEstop);
  EXPECT_FALSE(OperatorCommandFromCode(6).has_value());
  EXPECT_FALSE(OperatorCommandFromCode(-1).has_value());
  EXPECT_FALSE(OperatorCommandFromName("launch").has_value());
  EXPECT_STREQ(ToString(Lifecycle::kFault), "FAULT");
}

}  // namespace
}  // namespace velbench::daemon
