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
// otherwise silently take its default.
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

#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"

namespace velbench::io {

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
  int frames_used = 0;           ///< frames of the message decoded
  int short_frames = 0;          ///< frames of the message shorter than the signal: malformed, skipped
  double first_frame_s = 0.0;    ///< first decoded frame, s after the log's first frame
  double last_frame_s = 0.0;     ///< last decoded frame, likewise
  int samples_before_log = 0;    ///< maneuver samples before first_frame_s (they get its value)
  int samples_after_log = 0;     ///< maneuver samples after last_frame_s (they hold its value)
};

/// Replaces the maneuver's pedal by `signal` of `message` decoded from `log`. Log times count
/// from the log's first frame (of any id) and are compared with the maneuver's t_s as they are;
/// each sample takes the last frame at or before its time (zero-order hold; before the first
/// frame, that frame's value). The signal's unit must be "%", its values 0..100; they are stored
/// as 0..1. Throws ManeuverFileError if the message or signal is not in the DBC, or no frame of
/// the message in the log can be decoded; the maneuver is unchanged then.
CandumpPedalStats ApplyCandumpPedal(Maneuver& maneuver, const CandumpReadResult& log, const DbcDatabase& dbc,
                                    const std::string& message, const std::string& signal);

}  // namespace velbench::io
