// Level-2 replay on the VEL bench (issue 5, in progress): determinism and the basic agreement
// between bench and street. The dissertation's Level-2 figures (ch5 §8) are not asserted yet:
// the current numbers are in the issue notes.
#include "velbench/replay/vel_replay.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "velbench/io/bench_config.hpp"
#include "velbench/io/vehicle_config.hpp"

namespace velbench::replay {
namespace {

VelReplayResult RunShort() {
  const auto setup = scenario::BenchSetup::FromConfig(io::LoadBenchConfig(std::string(VELBENCH_SOURCE_DIR) + "/config/bench/default.yaml"));
  const auto vehicle = io::LoadVehicleConfig(std::string(VELBENCH_SOURCE_DIR) + "/config/vehicles/a_class_research_ev.yaml");
  const auto cycle = io::LoadDriveCycle("wltc_class3b").Truncated(120.0, "wltc3b_120s");
  return RunVelReplay(setup, vehicle, cycle, {});
}

TEST(VelReplay, RerunsAreBitIdentical) {
  const VelReplayResult a = RunShort(), b = RunShort();
  ASSERT_EQ(a.series.values.size(), b.series.values.size());
  EXPECT_EQ(0, std::memcmp(a.series.values.data(), b.series.values.data(), a.series.values.size() * sizeof(double)));
  EXPECT_EQ(a.bench_energy_j, b.bench_energy_j);
}

TEST(VelReplay, BenchFollowsTheStreetReferences) {
  const VelReplayResult r = RunShort();
  EXPECT_FALSE(r.tripped);
  EXPECT_EQ(r.steps, 1200000);
  EXPECT_GT(r.wheel_speed_fl.pearson, 0.9999);
  EXPECT_LT(r.wheel_speed_fl.rmse, 0.2);
  EXPECT_GT(r.drive_moment.pearson, 0.99);
  EXPECT_LT(std::abs(r.energy_diff_pct), 2.0);
}

TEST(VelReplay, ComparePearsonAndRmse) {
  const SignalMetrics m = Compare({1, 2, 3, 4}, {1.5, 2.5, 3.5, 4.5});
  EXPECT_NEAR(m.pearson, 1.0, 1e-12);
  EXPECT_NEAR(m.rmse, 0.5, 1e-12);
  EXPECT_THROW(Compare({1, 2}, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::replay
