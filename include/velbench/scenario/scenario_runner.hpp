// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs one scenario on the simulated two-wheel bench in lockstep time (read -> update -> write
// every period), with the chosen axle controller and the safety monitor, and summarises it.
//
// Usage:
//   loop::BenchSetup setup = loop::BenchSetup::FromConfig(loop::LoadBenchConfig(path));
//   ScenarioSpec spec = FindScenario("torque-inversion")->make(setup);
//   TimeSeries series;
//   RunSummary s = RunScenario(setup, spec, {.controller = AxleControllerKind::kLqi}, &series);

#include <cstdint>
#include <string>
#include <vector>

#include "velbench/bench/safety_monitor.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/core/progress.hpp"
#include "velbench/core/stop_token.hpp"
#include "velbench/core/time_series.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/scenario/smooth_profile.hpp"

namespace velbench::scenario {

struct ScenarioSpec {
  std::string name;
  double duration_s = 10.0;
  SmoothProfile speed_left, speed_right;  ///< w_ref per wheel, rad/s
  SmoothProfile drive_moment;             ///< M_drive,ref (total), N·m
  double event_time_s = -1.0;             ///< the event the recovery metrics refer to (< 0: none)
  double noise_amplitude_rad_s = 0.0;     ///< uniform noise added to each measured speed
  /// Start of the 1 s window the last second's error oscillation is compared with (stability
  /// verdict); < 0: one second after the event (or 1 s without an event).
  double stability_reference_s = -1.0;
};

struct RunOptions {
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  std::uint64_t seed = 1;
  int record_every = 10;                   ///< steps between recorded rows (10: 1 kHz at 10 kHz); 0: no recording
  const core::StopFlag* stop = nullptr;    ///< checked every step; the run ends early when set
  core::ProgressSink* progress = nullptr;  ///< Monte Carlo studies report draws done
};

using core::TimeSeries;

struct RunSummary {
  std::string scenario;
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  std::uint64_t seed = 0;
  std::int64_t steps = 0;
  double duration_s = 0.0;
  // Speed error e = w_M - w_ref of the loading machines (true speed), both wheels.
  double peak_error_rad_s = 0.0;
  double peak_error_after_event_rad_s = 0.0;
  double recovery_time_s = -1.0;             ///< after the event, until |e - e_end| < 0.1 rad/s for good
  double offset_before_event_rad_s = 0.0;    ///< mean e (left wheel) over 0.5 s before the event
  double offset_end_rad_s = 0.0;             ///< mean e (left wheel) over the last 0.5 s
  double rms_error_rad_s = 0.0;              ///< RMS of e over the run, both wheels
  double rms_error_after_event_rad_s = 0.0;  ///< RMS of e from the event to the end
  // Controller effort.
  double max_machine_moment_nm = 0.0;  ///< max |M_M| (after the drive lag)
  double max_command_nm = 0.0;         ///< max |u| applied
  bool saturated = false;              ///< a machine command reached the machine moment limit
  double rms_machine_moment_nm = 0.0;
  double machine_moment_std_end_nm = 0.0;  ///< std of M_M (left) over the last 1 s: noise effort
  double drive_moment_error_end_nm = 0.0;  ///< mean (M_drive,ref - M_sum) over the last 0.5 s
  // Stability: std of e over the reference window (default [event + 1, event + 2] s) against
  // the last 1 s.
  double oscillation_early_rad_s = 0.0;
  double oscillation_late_rad_s = 0.0;
  bool stable = true;
  bool tripped = false;
  bench::TripReason trip_reason = bench::TripReason::kNone;
  double trip_time_s = -1.0;
  double wall_s = 0.0;
  bool interrupted = false;  ///< stopped early on request: metrics cover the simulated part
};

RunSummary RunScenario(const loop::BenchSetup& setup, const ScenarioSpec& spec, const RunOptions& options,
                       TimeSeries* series = nullptr);

}  // namespace velbench::scenario
