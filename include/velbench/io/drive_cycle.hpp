// SPDX-License-Identifier: Apache-2.0
#pragma once
// Drive cycles: the shipped ones by name (config/cycles/*.csv) and user CSV files.
//
// CSV format: a header row naming the columns with their units, then one row per sample.
//   time:   time_s | time_min
//   speed:  speed_kmh | speed_mps | speed_mph
//   optional road: slope_pct | slope_rad | elevation_m  (elevation is turned into slope by
//           differentiating over the travelled distance)
// Rows must have strictly increasing time; speed >= 0; no NaN/inf; at least two rows.
// Lines starting with '#' and blank lines are ignored.
//
// Resampling: speed is interpolated linearly between samples (so acceleration is piecewise
// constant, equal to the slope of each interval); slope likewise. Before the first and after the
// last sample the end values hold.
//
// Usage:
//   DriveCycle c = LoadDriveCycle("wltc_class3b");          // or a path to a CSV file
//   double v = c.SpeedAt(12.3), a = c.AccelerationAt(12.3);
//   double d = c.DistanceM();                               // trapezoidal integral of speed

#include <stdexcept>
#include <string>
#include <vector>

namespace velbench::io {

class DriveCycleError : public std::runtime_error {
 public:
  DriveCycleError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 0 when the problem is not on one line

 private:
  std::string file_;
  int line_;
};

struct DriveCycle {
  std::string name;    ///< the shipped name, or the file's stem
  std::string source;  ///< the file it was read from
  std::vector<double> time_s;
  std::vector<double> speed_mps;
  std::vector<double> slope_rad;  ///< empty: level road

  double duration_s() const;
  double DistanceM() const;
  double SpeedAt(double t_s) const;
  double AccelerationAt(double t_s) const;  ///< slope of the interval containing t
  double SlopeAt(double t_s) const;         ///< 0 without a slope column
  /// The first `end_s` seconds (inclusive) as a new cycle, e.g. WLTC class 2 three-phase.
  DriveCycle Truncated(double end_s, const std::string& new_name) const;
};

/// Names of the shipped cycles: wltc_class1, wltc_class2, wltc_class2_3phase (seconds 0-1477 of
/// class 2), wltc_class3a, wltc_class3b, nedc.
std::vector<std::string> ShippedDriveCycles();

/// A shipped cycle by name, or a CSV file by path. Throws DriveCycleError with file and line.
DriveCycle LoadDriveCycle(const std::string& name_or_path);
DriveCycle LoadDriveCycleCsv(const std::string& path);

}  // namespace velbench::io
