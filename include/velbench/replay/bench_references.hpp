// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the simulated VEL bench follows in a replay, uniformly sampled: the reference speeds of the
// two driven wheels, the powertrain moment M_drive,ref, the friction-brake moment, and for the
// energy model the vehicle speed (and pedal and SOC for the records). Where they come from is the
// model level (dissertation ch. 5 §4, spec ch5 §4):
//
//   level 2: the street model in forward mode, with its driver model and physical powertrain
//            (ch. 2), run on a drive cycle — StreetReferences();
//   level 1: a logged or synthetic maneuver file (docs/replay.md, io/maneuver_file.hpp) —
//            ManeuverReferences(). Without a moment column the physical powertrain turns the
//            pedal into the moment: M_drive = pedal · M_max(ω_motor) · i · η_g (the same map the
//            street model's driver uses).
//
// The bench loop (RunVelReplay) does not know which level made them (spec ch5 §13: one
// drive-moment provider interface).
//
// Usage:
//   StreetSummary street;
//   BenchReferences refs = StreetReferences(vehicle, io::LoadDriveCycle("wltc_class3b"), 1e-3, nullptr, &street);
//   BenchReferences refs1 = ManeuverReferences(vehicle, io::LoadManeuver("launch.csv"), 1e-3);

#include <optional>
#include <string>
#include <vector>

#include "velbench/core/progress.hpp"
#include "velbench/core/stop_token.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/io/maneuver_file.hpp"
#include "velbench/vehicle/street_model.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::replay {

struct BenchReferences {
  std::string name;  ///< cycle or maneuver name
  int level = 2;     ///< VEL model level that made them
  double step_s = 1e-3;
  std::vector<double> omega_fl_rad_s, omega_fr_rad_s;  ///< driven-wheel reference speeds
  std::vector<double> drive_moment_nm;                 ///< M_drive,ref: powertrain moment at the wheels, total
  std::vector<double> brake_moment_nm;  ///< friction brakes on the driven wheels, total magnitude (>= 0);
                                        ///< the bench applies it to the side shafts, against their rotation
  std::vector<double> speed_m_s;        ///< vehicle speed (energy model: regeneration window)
  std::vector<double> pedal;            ///< accelerator pedal 0..1
  std::vector<double> soc;              ///< the street car's SOC; empty: computed from the references
  /// Battery energy of the street model (level 2); level 1 has none (NaN) and the replay books
  /// the references' own energy through the same loss chain and battery.
  double street_energy_j = 0.0;
  bool has_street_energy = false;
  bool interrupted = false;  ///< the street model was stopped early: the references are shorter
  double duration_s = 0.0;   ///< what the bench runs: street steps x step, or the maneuver's span

  std::size_t size() const { return omega_fl_rad_s.size(); }
};

/// Level 2 (level 3 with `motor_model`, e.g. NarxMotorModel): runs the street model forward on the
/// cycle at `step_s`. `summary` (optional) gets its
/// summary. Polls `stop`.
BenchReferences StreetReferences(const vehicle::VehicleParams& vehicle, const io::DriveCycle& cycle, double step_s,
                                 const core::StopFlag* stop, vehicle::StreetSummary* summary = nullptr,
                                 core::ProgressSink* progress = nullptr,
                                 vehicle::MotorMomentModel* motor_model = nullptr);

/// Level 1: the maneuver resampled to `step_s` (linear interpolation between its rows; the brake
/// moment and pedal likewise). Vehicle speed: the file's column, else the mean reference wheel
/// speed times r_e.
BenchReferences ManeuverReferences(const vehicle::VehicleParams& vehicle, const io::Maneuver& maneuver, double step_s);

/// Level 1 with the pedal from a vehicle CAN log (`velbench replay --level 1 --pedal-log LOG
/// --dbc DBC --pedal-signal MESSAGE.SIGNAL`, velbench.run_bench_replay(pedal_log=...)).
struct PedalLogSource {
  std::string log;                              ///< candump log
  std::string dbc;                              ///< empty: config/can/velbench.dbc
  std::string signal = "VCU_Pedal.AccelPedal";  ///< MESSAGE.SIGNAL of the pedal in the DBC
};

/// The references of a maneuver file and, with a pedal log, what the log gave.
struct ManeuverInputs {
  BenchReferences refs;
  std::optional<io::CandumpReadResult> pedal_log;    ///< set with a pedal log
  std::optional<io::CandumpPedalStats> pedal_stats;  ///< its coverage (coverage_warning: the caller reports it)
};

/// The maneuver file `maneuver_path` with its pedal replaced by the log's signal when `pedal` is
/// given (io::ApplyCandumpPedal), as ManeuverReferences at `step_s`. Throws std::invalid_argument
/// for a signal that is not MESSAGE.SIGNAL, the io errors for unreadable files.
ManeuverInputs LoadManeuverInputs(const vehicle::VehicleParams& vehicle, const std::string& maneuver_path,
                                  const PedalLogSource* pedal, double step_s);

}  // namespace velbench::replay
