// SPDX-License-Identifier: Apache-2.0
// A HIL-style test as a user writes it against the installed velbench: the closed loop
// (loop::BenchLoop, LQI*) over the simulated two-wheel bench follows a smooth speed ramp,
// 0 -> 20 rad/s in 0.4 s (the S-curve of ch. 4.3.4), for 15000 periods (1.5 s at 10 kHz) in
// lockstep. It tracks: the encoder's speed within 10 % of the target during the ramp and its
// overshoot, and, once the loop has settled 1 s after the start (the speed-ramp scenario
// recovers in 0.98 s), within 0.25 % of the target plus one encoder count per period (the
// speed's quantum, 2 pi / (counts_per_rev step), 0.03 rad/s on the default bench). Exit 0 when it tracks, 1
// with the figures when not.
//
//   two_wheel_tracking_test EXPECTED_CONFIG_DIR   (VELBENCH_CONFIG_DIR set to it by the ctest)
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/io/config_path.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_loop.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/scenario/smooth_profile.hpp"
#include "velbench/version.hpp"

namespace {

using velbench::loop::BenchLoop;
using velbench::loop::BenchSetup;

constexpr int kPeriods = 15000;
constexpr double kTargetSpeed_rad_s = 20.0;
constexpr double kRampDuration_s = 0.4;
constexpr double kTransientTolerance_rad_s = 0.1 * kTargetSpeed_rad_s;
constexpr double kSettled_s = 1.0;
constexpr double kSettledError = 0.0025;  // of the target

int Fail(const char* what) {
  std::fprintf(stderr, "two_wheel_tracking_test: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return Fail("usage: two_wheel_tracking_test EXPECTED_CONFIG_DIR");
  if (velbench::io::ConfigDir() != argv[1]) return Fail("the configuration does not come from the install");
  const BenchSetup setup =
      BenchSetup::FromConfig(velbench::loop::LoadBenchConfig(velbench::loop::DefaultBenchConfigPath()));
  velbench::bench::SimulatedTwoWheelBench hw(setup.bench);
  if (!hw.Configure() || !hw.Activate()) return Fail(hw.error().c_str());
  BenchLoop loop(setup, hw, {});
  const double counts_per_rev = static_cast<double>(setup.bench.left.encoder.counts_per_rev);
  const double quantum_rad_s = counts_per_rev > 0.0 ? 2.0 * std::numbers::pi / (counts_per_rev * setup.step_s) : 0.0;
  const double settled_tolerance_rad_s = kSettledError * kTargetSpeed_rad_s + quantum_rad_s;

  velbench::scenario::SmoothProfile speed;
  speed.To(0.0, kRampDuration_s, kTargetSpeed_rad_s);
  double worst_transient_rad_s = 0.0, worst_settled_rad_s = 0.0;
  for (int k = 0; k < kPeriods; ++k) {
    const double t_s = k * setup.step_s;
    velbench::loop::LoopReferences r;
    r.omega_ref_rad_s = {speed(t_s), speed(t_s)};
    r.omega_ref_slope_rad_s2 = (speed(t_s + setup.step_s) - speed(t_s)) / setup.step_s;
    const velbench::loop::BenchSnapshot& s = loop.Step(r, k == kPeriods - 1);
    if (s.tripped) return Fail("the safety monitor tripped");
    double& worst = t_s < kSettled_s ? worst_transient_rad_s : worst_settled_rad_s;
    for (const auto& side : s.measured.side) {
      worst = std::fmax(worst, std::fabs(side.encoder_speed_rad_s - r.omega_ref_rad_s[0]));
    }
  }
  std::printf(
      "velbench %s: %d periods; worst speed error %.4g rad/s before %.1f s (tolerance %.3g), %.4g after (%.3g)\n",
      velbench::kVersion, static_cast<int>(loop.steps()), worst_transient_rad_s, kSettled_s, kTransientTolerance_rad_s,
      worst_settled_rad_s, settled_tolerance_rad_s);
  return worst_transient_rad_s <= kTransientTolerance_rad_s && worst_settled_rad_s <= settled_tolerance_rad_s ? 0 : 1;
}
