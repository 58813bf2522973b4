// SPDX-License-Identifier: Apache-2.0
// Differential friction, two-wheel coupling, moment loop, safety monitor, profiles.
#include <gtest/gtest.h>

#include <cmath>

#include "velbench/bench/differential.hpp"
#include "velbench/bench/safety_monitor.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/control/moment_controller.hpp"
#include "velbench/scenario/smooth_profile.hpp"

namespace velbench {
namespace {

// eq. 4.1: Coulomb part (M_F0 iD + k_M |M|) sgn(dw) + viscous k_dw dw; zero at equal speeds.
TEST(DifferentialFriction, FollowsEq41WithSmoothSign) {
  const bench::DifferentialParams p;
  EXPECT_EQ(bench::DifferentialFriction(p, 0.0, 800.0), 0.0);
  const double far = bench::DifferentialFriction(p, 2.0, 800.0);  // tanh(40) = 1
  EXPECT_NEAR(far, 0.5 * 2.5 + 0.06 * 800.0 + 0.06 * 2.0, 1e-9);
  EXPECT_NEAR(bench::DifferentialFriction(p, -2.0, -800.0), -far, 1e-12);  // odd in dw, even in M
  // Smooth through zero: slope (M_F0 iD + k_M |M|) / eps + k_dw.
  const double slope =
      (bench::DifferentialFriction(p, 1e-6, 800.0) - bench::DifferentialFriction(p, -1e-6, 800.0)) / 2e-6;
  EXPECT_NEAR(slope, (1.25 + 48.0) / 0.05 + 0.06, 1e-3);
}

// The friction brakes the faster side and drives the slower one, and leaves the sum of the
// machine loads unchanged (it only moves moment across the differential).
TEST(TwoWheelBench, FrictionTransfersMomentFromFasterToSlowerSide) {
  bench::TwoWheelParams p;
  bench::TwoWheelBench bench(p);
  // Spin the left side faster by driving its machine harder for a while.
  for (int k = 0; k < 2000; ++k) bench.Step({200.0, 100.0}, 0.0);
  const double w_left = bench.side(bench::kLeft).wheel().omega_side_shaft_rad_s();
  const double w_right = bench.side(bench::kRight).wheel().omega_side_shaft_rad_s();
  ASSERT_GT(w_left, w_right);
  EXPECT_GT(bench.friction_moment_nm(), 0.0);  // left enters eq. 4.3 with +M_F: braked
}

TEST(TwoWheelBench, SymmetricDriveGivesNoFrictionAndEqualSides) {
  bench::TwoWheelBench bench(bench::TwoWheelParams{});
  for (int k = 0; k < 5000; ++k) bench.Step({-300.0, -300.0}, 1000.0);
  EXPECT_EQ(bench.friction_moment_nm(), 0.0);
  EXPECT_EQ(bench.side(bench::kLeft).wheel().state(), bench.side(bench::kRight).wheel().state());
  // A driving moment accelerates the side shafts (M_Sx = -M_drive/2 in eq. 4.3's sign).
  EXPECT_GT(bench.side(bench::kLeft).wheel().omega_side_shaft_rad_s(), 0.0);
}

// eq. 4.30 against a plant that loses 10 % and 15 N·m: the integral removes the steady error.
TEST(MomentController, ZeroSteadyStateErrorForConstantReference) {
  control::MomentController moment({0.2, 8.0, 2100.0}, 1e-4);
  double m_sum = 0.0;
  for (int k = 0; k < 50000; ++k) {  // 5 s
    const double cmd = moment.Update(600.0, m_sum);
    m_sum += (0.9 * cmd - 15.0 - m_sum) * (1e-4 / 0.02);  // 20 ms lag
  }
  EXPECT_NEAR(m_sum, 600.0, 1e-6);
}

// Saturated for 2 s with a reference the powertrain cannot reach: no windup, so the command
// leaves the limit as soon as the reference comes back into range.
TEST(MomentController, NoWindupUnderSaturation) {
  const double h = 1e-4;
  control::MomentController moment({0.2, 8.0, 2100.0}, h);
  double m_sum = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double cmd = moment.Update(3000.0, m_sum);
    EXPECT_LE(cmd, 2100.0);
    m_sum += (cmd - m_sum) * (h / 0.02);
  }
  const double integral_at_limit = moment.integral_nms();
  EXPECT_LT(integral_at_limit * 8.0, 2100.0 + 1.0);  // frozen where the output reached the limit
  int steps_at_limit = 0;
  for (int k = 0; k < 20000; ++k) {
    const double cmd = moment.Update(1000.0, m_sum);
    if (cmd >= 2100.0) ++steps_at_limit;
    m_sum += (cmd - m_sum) * (h / 0.02);
  }
  EXPECT_EQ(steps_at_limit, 0);
  EXPECT_NEAR(m_sum, 1000.0, 1e-3);
}

TEST(SafetyMonitor, TripsInThePeriodOfDetectionAndRampsToZero) {
  bench::SafetyParams p;
  p.ramp_nm_per_s = 10000.0;  // 1 N·m per 100 us step
  bench::SafetyMonitor monitor(p, 1e-4);
  bench::AxleCommands cmd;
  cmd.machine_moment_nm = {500.0, -400.0};
  cmd.drive_moment_nm = 300.0;
  bench::AxleSignals ok{{50.0, 50.0}, {50.0, 50.0}};
  for (int k = 0; k < 10; ++k) EXPECT_EQ(monitor.Apply(cmd, ok, k).machine_moment_nm[0], 500.0);
  bench::AxleSignals diverged{{50.0, 50.0}, {50.0, 80.0}};  // right wheel 30 rad/s off
  bench::AxleCommands wild = cmd;
  wild.machine_moment_nm = {2000.0, 2000.0};
  const bench::AxleCommands first = monitor.Apply(wild, diverged, 10);
  EXPECT_TRUE(monitor.tripped());
  EXPECT_EQ(monitor.reason(), bench::TripReason::kDivergence);
  EXPECT_EQ(monitor.trip_step(), 10);
  EXPECT_EQ(monitor.tripped_side(), 1);
  EXPECT_DOUBLE_EQ(first.machine_moment_nm[0], 499.0);  // already ramping from the last healthy command
  EXPECT_DOUBLE_EQ(first.machine_moment_nm[1], -399.0);
  EXPECT_DOUBLE_EQ(first.drive_moment_nm, 299.0);
  bench::AxleCommands last = first;
  for (int k = 11; k < 1000; ++k) last = monitor.Apply(wild, ok, k);  // latched, whatever comes
  EXPECT_EQ(last.machine_moment_nm[0], 0.0);
  EXPECT_EQ(last.machine_moment_nm[1], 0.0);
  EXPECT_EQ(last.drive_moment_nm, 0.0);
}

TEST(SafetyMonitor, OverspeedNonFiniteAndSaturationTrip) {
  bench::SafetyParams p;
  {
    bench::SafetyMonitor m(p, 1e-4);
    m.Apply({}, {{0.0, 0.0}, {229.0, 0.0}}, 0);
    EXPECT_EQ(m.reason(), bench::TripReason::kDivergence);  // 229 rad/s: below overspeed, far off the reference
  }
  {
    bench::SafetyMonitor m(p, 1e-4);
    m.Apply({}, {{231.0, 0.0}, {231.0, 0.0}}, 0);  // on its reference, but too fast
    EXPECT_EQ(m.reason(), bench::TripReason::kOverspeed);
  }
  {
    bench::SafetyMonitor m(p, 1e-4);
    bench::AxleCommands c;
    c.machine_moment_nm = {NAN, 0.0};
    const auto out = m.Apply(c, {}, 0);
    EXPECT_EQ(m.reason(), bench::TripReason::kNonFinite);
    EXPECT_TRUE(std::isfinite(out.machine_moment_nm[0]));
  }
  {
    bench::SafetyMonitor m(p, 1e-4);
    bench::AxleCommands c;
    c.machine_moment_nm = {2500.0, 0.0};
    int k = 0;
    while (!m.tripped() && k < 100000) m.Apply(c, {}, k++);
    EXPECT_EQ(m.reason(), bench::TripReason::kSaturation);
    EXPECT_NEAR(k * 1e-4, 0.5, 2e-4);
  }
}

TEST(SmoothProfile, TransitionsAreSmoothAndReachTheirLevels) {
  scenario::SmoothProfile p(0.0);
  p.To(0.5, 0.4, 104.7).To(4.0, 0.0, 50.0);
  EXPECT_EQ(p(0.4), 0.0);
  EXPECT_NEAR(p(0.7), 104.7 / 2.0, 1e-9);  // symmetric transition
  EXPECT_EQ(p(1.0), 104.7);
  EXPECT_EQ(p(3.999), 104.7);
  EXPECT_EQ(p(4.0), 50.0);  // a step
  // Zero slope at both ends of a transition (raised-cosine acceleration).
  EXPECT_NEAR((p(0.5 + 1e-6) - p(0.5)) / 1e-6, 0.0, 1e-3);
  EXPECT_NEAR((p(0.9) - p(0.9 - 1e-6)) / 1e-6, 0.0, 1e-3);
  EXPECT_THROW(p.To(3.0, 1.0, 0.0), std::invalid_argument);  // overlaps the previous one
}

}  // namespace
}  // namespace velbench
