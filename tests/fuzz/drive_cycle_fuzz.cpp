// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a drive-cycle CSV file (io::LoadDriveCycleCsv, `--cycle FILE.csv`). Errors are
// io::DriveCycleError; a cycle read is checked against the format's promises (io/drive_cycle.hpp).

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "velbench/io/drive_cycle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using velbench::fuzz::Require;
  const std::string path = velbench::fuzz::InputFile(data, size, "cycle.csv");
  try {
    const velbench::io::DriveCycle c = velbench::io::LoadDriveCycleCsv(path);
    Require(c.time_s.size() >= 2 && c.time_s.size() == c.speed_mps.size(), "two or more rows, one speed per time");
    for (std::size_t i = 0; i < c.time_s.size(); ++i) {
      Require(std::isfinite(c.time_s[i]) && std::isfinite(c.speed_mps[i]) && c.speed_mps[i] >= 0.0,
              "finite time, finite speed >= 0");
      Require(i == 0 || c.time_s[i] > c.time_s[i - 1], "strictly increasing time");
    }
    for (const double s : c.slope_rad) Require(std::isfinite(s), "finite slope");
    Require(std::isfinite(c.DistanceM()), "finite distance");
    Require(std::isfinite(c.SpeedAt(0.5 * c.duration_s())) && std::isfinite(c.AccelerationAt(0.5 * c.duration_s())),
            "finite speed and acceleration inside the cycle");
  } catch (const velbench::io::DriveCycleError&) {
    // the located error a user sees
  }
  return 0;
}
