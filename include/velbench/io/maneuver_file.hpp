// SPDX-License-Identifier: Apache-2.0
#pragma once
// Maneuver files: a logged maneuver to replay on the bench at model level 1 (the wheel speeds
// and the drive moment or pedal are given; the bench follows them).
//
// CSV format: a header row naming the columns, then one row per sample. Columns in any order,
// names case-insensitive; lines starting with '#' and blank lines are ignored.
//   required  t_s                  time, s; strictly increasing, steps <= max_gap_s
//             omega_ref_fl_rad_s   front-left wheel speed reference, rad/s
//             omega_ref_fr_rad_s   front-right wheel speed reference, rad/s
//   and at least one of
//             drive_moment_ref_nm  total powertrain moment at the (driven) wheels, N*m
//             pedal_pct            accelerator pedal, 0..100 %
//   optional  brake_moment_nm      total friction-brake moment on the driven wheels, N*m, >= 0
//                                  (default 0)
//             slope_pct            road gradient, % (100 * rise / run; default 0)
//             speed_m_s            vehicle speed, m/s (default: none, the replay derives it from
//                                  the wheel speeds)
// Every cell must hold a finite number: an empty cell is a gap in the log, not a zero. At least
// two rows. An unknown column is an error, not ignored: a misspelt optional column would
// otherwise silently take its default. Lines end in \n, \r\n or a lone \r.
//
// Physical limits (the constants below): generous for any car, tight enough that a typo or a unit
// slip (a value x 1e100, N*mm for N*m) is an error naming the line instead of a bench run that
// trips its safety monitor:
//   |t_s| <= 1e9 s                          (31.7 years; a double still resolves 0.2 us there)
//   |omega_ref_fl/fr_rad_s| <= 1000 rad/s   (a 0.15 m wheel at 150 m/s)
//   |drive_moment_ref_nm| <= 50000 N*m      (a strong EV has < 15 kN*m at its wheels)
//   brake_moment_nm 0..50000 N*m            (a 2.5 t car braking at 2 g on 0.4 m wheels: 20 kN*m)
//   pedal_pct 0..100 %
//   |slope_pct| <= 45 %                     (24.2 degrees, as drive cycles: the steepest public
//                                           roads are about 35-37 %)
//   |speed_m_s| <= 150 m/s                  (540 km/h)
//
// Example (config/maneuvers/example_launch.csv):
//   # Example maneuver: gentle launch to 30 rad/s, hold, braked stop (10 s, 100 Hz).
//   t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm,pedal_pct,brake_moment_nm
//   0.00,0.0000,0.0000,0.00,0.0,0.00
//   ...
//   0.51,0.0002,0.0002,7.97,0.3,0.00
//
// The pedal can instead come from a CAN log of the vehicle (candump + DBC): ApplyCandumpPedal.
//
// Usage:
//   Maneuver m = LoadManeuverCsv("launch.csv");            // throws ManeuverFileError (file, line)
//   Maneuver g = LoadManeuverCsv("coarse.csv", {.max_gap_s = 5.0});
//   ApplyCandumpPedal(m, ReadCandumpLog("launch.log"), LoadDbc(ConfigPath("can/velbench.dbc")),
//                     "VCU_Pedal", "AccelPedal");

#include <stdexcept>
#include <string>
#include <vector>

#include "velbench/io/physical_limits.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"

namespace velbench::io {

inline constexpr double kManeuverMaxAbsTime_s = kMaxAbsTraceTime_s;
inline constexpr double kManeuverMaxWheelSpeed_rad_s = 1000.0;
inline constexpr double kManeuverMaxMoment_nm = 50000.0;  ///< drive (|M|) and brake moment
inline constexpr double kManeuverMaxSlope_pct = kMaxGradePct;
inline constexpr double kManeuverMaxSpeed_m_s = kMaxVehicleSpeed_m_s;

class ManeuverFileError : public std::runtime_error {
 public:
  ManeuverFileError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 0 when the problem is not on one line

 private:
  std::string file_;
  int line_;
};

struct Maneuver {
  std::string name;    ///< the file's stem
  std::string source;  ///< the file it was read from
  std::vector<double> t_s;
  std::vector<double> omega_ref_fl_rad_s;
  std::vector<double> omega_ref_fr_rad_s;
  std::vector<double> drive_moment_ref_nm;  ///< empty unless has_drive_moment
  std::vector<double> pedal;                ///< 0..1; empty unless has_pedal
  std::vector<double> brake_moment_nm;      ///< always one per sample (0 without the column)
  std::vector<double> slope_rad;            ///< atan(slope_pct / 100); always one per sample
  std::vector<double> speed_m_s;            ///< empty unless has_speed
  bool has_drive_moment = false;
  bool has_pedal = false;
  bool has_speed = false;

  double duration_s() const;  ///< last time - first time
};

struct ManeuverReadOptions {
  /// Largest step between two rows' times, s: a bigger one means samples are missing.
  double max_gap_s = 1.0;
};

/// Reads a maneuver CSV file. Throws ManeuverFileError with the file and line of the problem.
Maneuver LoadManeuverCsv(const std::string& path, const ManeuverReadOptions& options = {});

/// What ApplyCandumpPedal used.
struct CandumpPedalStats {
  int frames_used = 0;          ///< frames of the message decoded
  int short_frames = 0;         ///< frames of the message shorter than the signal: malformed, skipped
  double first_frame_s = 0.0;   ///< first decoded frame, s after the log's first frame
  double last_frame_s = 0.0;    ///< last decoded frame, likewise
  int samples_before_log = 0;   ///< maneuver samples before first_frame_s (they get its value)
  int samples_after_log = 0;    ///< maneuver samples after last_frame_s (they hold its value)
  double covered_from_s = 0.0;  ///< the part of the maneuver's t_s range the frames cover: from
  double covered_to_s = 0.0;    ///< max(first frame, first sample) to min(last frame, last sample)
  /// "" when the log covers the whole maneuver; otherwise the line a summary must show, e.g.
  /// "pedal log covers only 0.000..4.990 s of the maneuver's 0.000..10.000 s (49.9 %); 501
  /// samples after it hold its last frame's pedal".
  std::string coverage_warning;
};

/// Replaces the maneuver's pedal by `signal` of `message` decoded from `log`. Log times count
/// from the log's first frame (of any id) and are compared with the maneuver's t_s as they are;
/// each sample takes the last frame at or before its time (zero-order hold; before the first
/// frame, that frame's value). The signal's unit must be "%", its values 0..100; they are stored
/// as 0..1. Throws ManeuverFileError (the maneuver is unchanged then) if the message or signal is
/// not in the DBC; if no frame of the message in the log can be decoded; if a decoded value is
/// outside 0..100 % (the message names the log and the signal's DBC line: a flipped byte order
/// gives such values); or if the frames cover none of the maneuver's time range (all before or
/// all after it: every sample would hold one frame). A log covering only part of it is used, and
/// coverage_warning says which part.
CandumpPedalStats ApplyCandumpPedal(Maneuver& maneuver, const CandumpReadResult& log, const DbcDatabase& dbc,
                                    const std::string& message, const std::string& signal);

}  // namespace velbench::io
