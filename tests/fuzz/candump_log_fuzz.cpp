// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a candump log (io::ReadCandumpLog, `velbench replay --pedal-log FILE.log`, the
// log: CAN bus), then io::ApplyCandumpPedal with the shipped DBC (config/can/velbench.dbc,
// VCU_Pedal.AccelPedal) onto the shipped maneuver (config/maneuvers/example_launch.csv), as the
// replay does. ReadCandumpLog throws io::CandumpError only for an unreadable file; the pedal's
// errors are io::ManeuverFileError. Checked (io/candump_log.hpp, io/maneuver_file.hpp): frames
// within classic CAN, the malformed lines counted and the first ones kept with their line, the
// pedal 0..1 with one value per sample, the stats consistent, every frame read written back by
// FormatCandumpLine.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/maneuver_file.hpp"

namespace {

using velbench::fuzz::Require;
namespace io = velbench::io;

void CheckLog(const io::CandumpReadResult& log) {
  for (const io::CanFrame& f : log.frames) {
    Require(f.len <= 8, "classic frames only (len <= 8)");
    Require(f.id <= (f.extended ? 0x1FFFFFFFu : 0x7FFu), "11-bit or 29-bit id");
    Require(std::isfinite(f.time_s) && f.time_s >= 0.0, "finite frame time >= 0");
    (void)io::FormatCandumpLine(f, "can0");  // a frame read can be written back (no exception)
  }
  Require(log.malformed_lines >= 0 && log.fd_frames >= 0 && log.other_interface_frames >= 0, "counts >= 0");
  Require(log.malformed.size() ==
              std::min<std::size_t>(static_cast<std::size_t>(log.malformed_lines), io::kCandumpReportedMalformed),
          "the first kCandumpReportedMalformed malformed lines kept");
  int previous = 0;
  for (const io::CandumpMalformedLine& m : log.malformed) {
    Require(m.line > previous && !m.reason.empty(), "malformed lines in order, each with a reason");
    previous = m.line;
  }
  const io::CandumpTimeReversal& r = log.time_reversal;
  Require(r.line == 0 || (r.previous_line < r.line && r.time_s < r.previous_time_s), "a reversal goes backwards");
}

void CheckPedal(const io::Maneuver& before, const io::Maneuver& m, const io::CandumpPedalStats& stats) {
  Require(m.has_pedal && m.pedal.size() == m.t_s.size() && m.t_s == before.t_s, "one pedal value per sample");
  for (const double p : m.pedal) Require(std::isfinite(p) && p >= 0.0 && p <= 1.0, "pedal 0..1");
  Require(stats.frames_used > 0 && stats.first_frame_s <= stats.last_frame_s, "frames used, in time order");
  Require(stats.samples_before_log >= 0 && stats.samples_after_log >= 0 &&
              static_cast<std::size_t>(stats.samples_before_log) + static_cast<std::size_t>(stats.samples_after_log) <=
                  m.t_s.size(),
          "samples outside the log counted once");
  Require(std::isfinite(stats.covered_from_s) && std::isfinite(stats.covered_to_s) &&
              stats.covered_from_s <= stats.covered_to_s,
          "a finite covered range");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const io::DbcDatabase dbc = io::LoadDbc(VELBENCH_SOURCE_DIR "/config/can/velbench.dbc");
  static const io::Maneuver maneuver = io::LoadManeuverCsv(VELBENCH_SOURCE_DIR "/config/maneuvers/example_launch.csv");
  const std::string path = velbench::fuzz::InputFile(data, size, "pedal.log");
  const io::CandumpReadResult log = io::ReadCandumpLog(path);  // the file is readable: no error
  CheckLog(log);
  io::Maneuver m = maneuver;
  try {
    const io::CandumpPedalStats stats = io::ApplyCandumpPedal(m, log, dbc, "VCU_Pedal", "AccelPedal");
    CheckPedal(maneuver, m, stats);
  } catch (const io::ManeuverFileError&) {
    Require(m.pedal == maneuver.pedal, "the maneuver is unchanged after an error");
  }
  return 0;
}
