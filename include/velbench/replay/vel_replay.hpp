#pragma once
// Replay of a drive cycle on the simulated VEL bench, model level 2 (dissertation ch. 5 §3-§4,
// spec ch5 §2.8): the street model in forward mode (driver model, physical powertrain) produces
// the references — driven-wheel speed, powertrain moment M_drive,ref, friction-brake moment — and
// the two-wheel bench with LQI* follows them at 10 kHz with its dead times and encoder: the speed
// loops drive the loading machines to the wheel-speed reference, the moment loop sets the
// powertrain moment so that the hub moments (plus the known brake moment) follow M_drive,ref.
// The energy model then runs on the bench's quantities (powertrain moment x side-shaft speed),
// and bench and street are compared (Pearson, RMSE at the comparison rate; energy difference).
//
// Usage:
//   VelReplayResult r = RunVelReplay(setup, vehicle, cycle, {});
//   r.metrics.drive_moment.pearson, r.energy.diff_pct

#include <string>

#include "velbench/core/progress.hpp"
#include "velbench/core/stop_token.hpp"
#include "velbench/core/time_series.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/scenario/scenario_runner.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::replay {

struct VelReplayOptions {
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  double street_step_s = 1e-3;     ///< street model step; references are interpolated to the bench step
  double compare_rate_hz = 100.0;  ///< samples for the metrics and the CSV
  const core::StopFlag* stop = nullptr;
  core::ProgressSink* progress = nullptr;
};

struct SignalMetrics {
  double pearson = 0.0, rmse = 0.0;
  long long samples = 0;
};

struct VelReplayResult {
  std::string cycle, vehicle;
  long long steps = 0;       ///< bench steps
  double duration_s = 0.0, wall_s = 0.0, street_wall_s = 0.0;
  SignalMetrics wheel_speed_fl, wheel_speed_fr;  ///< hub speed vs street driven-wheel speed, rad/s
  SignalMetrics drive_moment;  ///< motor-level moment: bench (hub + brake) / i vs street, N·m
  SignalMetrics mech_power;    ///< powertrain power, W
  double street_energy_j = 0.0, bench_energy_j = 0.0, energy_diff_pct = 0.0;
  bool tripped = false;
  std::string trip_reason;
  bool interrupted = false;
  core::TimeSeries series;  ///< at the comparison rate
};

VelReplayResult RunVelReplay(const scenario::BenchSetup& setup, const vehicle::VehicleParams& vehicle,
                             const io::DriveCycle& cycle, const VelReplayOptions& options);

/// Pearson correlation and RMSE of two equally long series.
SignalMetrics Compare(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace velbench::replay
