// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a maneuver CSV file (io::LoadManeuverCsv, `velbench replay --maneuver FILE.csv`).
// Errors are io::ManeuverFileError; a maneuver read is checked against the format's promises
// (io/maneuver_file.hpp: sizes, finite values within the physical limits, increasing time).

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "velbench/io/maneuver_file.hpp"

namespace {

using velbench::fuzz::Require;
namespace io = velbench::io;

bool Within(const std::vector<double>& v, double lo, double hi) {
  for (const double x : v) {
    if (!(std::isfinite(x) && x >= lo && x <= hi)) return false;
  }
  return true;
}

void CheckManeuver(const io::Maneuver& m, const io::ManeuverReadOptions& options) {
  const std::size_t n = m.t_s.size();
  Require(n >= 2, "at least two rows");
  Require(m.omega_ref_fl_rad_s.size() == n && m.omega_ref_fr_rad_s.size() == n && m.brake_moment_nm.size() == n &&
              m.slope_rad.size() == n,
          "one wheel speed, brake moment and slope per sample");
  Require(m.has_drive_moment || m.has_pedal, "a drive moment or a pedal");
  Require(m.drive_moment_ref_nm.size() == (m.has_drive_moment ? n : 0), "drive moment sized by has_drive_moment");
  Require(m.pedal.size() == (m.has_pedal ? n : 0), "pedal sized by has_pedal");
  Require(m.speed_m_s.size() == (m.has_speed ? n : 0), "speed sized by has_speed");
  Require(Within(m.t_s, -io::kManeuverMaxAbsTime_s, io::kManeuverMaxAbsTime_s), "finite time within its limit");
  for (std::size_t i = 1; i < n; ++i) {
    Require(m.t_s[i] > m.t_s[i - 1], "strictly increasing time");
    Require(m.t_s[i] - m.t_s[i - 1] <= options.max_gap_s, "steps <= max_gap_s");
  }
  const double w = io::kManeuverMaxWheelSpeed_rad_s;
  Require(Within(m.omega_ref_fl_rad_s, -w, w) && Within(m.omega_ref_fr_rad_s, -w, w), "wheel speeds within limits");
  Require(Within(m.drive_moment_ref_nm, -io::kManeuverMaxMoment_nm, io::kManeuverMaxMoment_nm),
          "drive moment within limits");
  Require(Within(m.brake_moment_nm, 0.0, io::kManeuverMaxMoment_nm), "brake moment 0..limit");
  Require(Within(m.pedal, 0.0, 1.0), "pedal 0..1");
  const double slope = std::atan(io::kManeuverMaxSlope_pct / 100.0);
  Require(Within(m.slope_rad, -slope, slope), "slope within limits");
  Require(Within(m.speed_m_s, -io::kManeuverMaxSpeed_m_s, io::kManeuverMaxSpeed_m_s), "speed within limits");
  Require(std::isfinite(m.duration_s()) && m.duration_s() > 0.0, "finite positive duration");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = velbench::fuzz::InputFile(data, size, "maneuver.csv");
  try {
    const io::ManeuverReadOptions options;
    CheckManeuver(io::LoadManeuverCsv(path, options), options);
  } catch (const io::ManeuverFileError&) {
    // the located error a user sees
  }
  return 0;
}
