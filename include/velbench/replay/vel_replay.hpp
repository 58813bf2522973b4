// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replay on the simulated VEL bench (dissertation ch. 5 §3-§4, spec ch5 §2.8): the closed loop
// (loop/bench_loop.hpp) on the simulated two-wheel bench with LQI* follows BenchReferences (level 1: a maneuver file,
// level 2: the street model in forward mode) at 10 kHz with its dead times and encoder: the speed loops drive the
// loading machines to the wheel-speed references, the moment loop sets the powertrain moment M*_drive so that the hub
// moments (plus the known brake moment) follow M_drive,ref. The energy model then runs on the bench's quantities
// (M*_drive x side-shaft speed, the same loss chain and battery as the street model), and bench and street are
// compared: Pearson and RMSE at `compare_rate_hz`, energy difference in %.
//
// Outputs: `result.series` at `record_rate_hz` (the CSV columns, docs/replay.md), and the same
// samples to an optional ReplayRecorder as they happen (the LCM log). A stop request ends the run
// after the current step; everything up to it is in the result.
//
// Usage:
//   BenchReferences refs = StreetReferences(vehicle, cycle, 1e-3, nullptr);
//   VelReplayResult r = RunVelReplay(setup, vehicle, refs, {});
//   r.drive_moment.pearson, r.energy_diff_pct

#include <array>
#include <string>
#include <vector>

#include "velbench/core/progress.hpp"
#include "velbench/core/stop_token.hpp"
#include "velbench/core/time_series.hpp"
#include "velbench/replay/bench_references.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/loop/bench_snapshot.hpp"
#include "velbench/vehicle/result_checks.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::replay {

/// Receives the closed loop's snapshot at `record_rate_hz` as the replay runs (the LCM log).
class ReplayRecorder {
 public:
  virtual ~ReplayRecorder() = default;
  virtual void Record(const loop::BenchSnapshot& snapshot) = 0;
};

struct VelReplayOptions {
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  double compare_rate_hz = 100.0;  ///< samples for the metrics
  double record_rate_hz = 100.0;   ///< samples for the series and the recorder
  const core::StopFlag* stop = nullptr;
  core::ProgressSink* progress = nullptr;
  ReplayRecorder* recorder = nullptr;
};

struct SignalMetrics {
  double pearson = 0.0, rmse = 0.0;
  long long samples = 0;
};

struct VelReplayResult {
  std::string name, vehicle;
  int level = 2;
  long long steps = 0;  ///< bench steps
  double duration_s = 0.0, wall_s = 0.0;
  SignalMetrics wheel_speed_fl, wheel_speed_fr;  ///< hub speed vs reference, rad/s
  SignalMetrics drive_moment;                    ///< motor level: M*_drive / i vs M_drive,ref / i, N·m
  SignalMetrics mech_power;                      ///< powertrain power, W
  double drive_moment_peak_nm = 0.0;             ///< largest |M_drive,ref| / i (motor level)
  /// street_energy_j: the street model's battery energy (level 2, whole run) or the references'
  /// energy booked through the same chain as the bench's (level 1, or a run stopped early).
  double street_energy_j = 0.0, bench_energy_j = 0.0, energy_diff_pct = 0.0;
  double reference_chain_energy_j = 0.0;  ///< the references through the bench's chain
  double final_soc_street = 0.0, final_soc_bench = 0.0;
  vehicle::StreetEnergy bench_energy;           ///< the bench's booking (battery, wheel, losses)
  vehicle::EnergyMeterStats bench_meter_stats;  ///< its SOC, voltage and current extremes
  bool tripped = false;
  std::string trip_reason;
  bool interrupted = false;
  core::TimeSeries series;  ///< at record_rate_hz
};

VelReplayResult RunVelReplay(const loop::BenchSetup& setup, const vehicle::VehicleParams& vehicle,
                             const BenchReferences& references, const VelReplayOptions& options);

/// The validity checks of vehicle/result_checks.hpp on the bench's energy booking, and every
/// figure of the result finite.
vehicle::ResultCheck CheckReplayResult(const VelReplayResult& r);

/// Pearson correlation and RMSE of two equally long series.
SignalMetrics Compare(const std::vector<double>& a, const std::vector<double>& b);

/// The CSV columns of VelReplayResult::series, in order.
const std::vector<std::string>& ReplaySeriesColumns();

}  // namespace velbench::replay
