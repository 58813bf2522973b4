// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/maneuver.hpp"

#include <cstdio>
#include <filesystem>

#include "velbench/control/controller_registry.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/io/maneuver_file.hpp"

namespace velbench::daemon {
namespace {

// The length of a shipped cycle, a cycle file or a maneuver file (whichever reads).
double ManeuverLength(const std::string& name_or_path, std::string& name) {
  try {
    const io::DriveCycle c = io::LoadDriveCycle(name_or_path);
    name = c.name;
    return c.duration_s();
  } catch (const io::DriveCycleError& cycle_error) {  // a file that is no cycle: try a maneuver file
    // The ack carries 63 characters: the short reason first, the cycle reader's after it.
    if (!std::filesystem::is_regular_file(name_or_path)) {
      std::string cycles;
      for (const std::string& c : io::ShippedDriveCycles()) cycles += (cycles.empty() ? "" : ", ") + c;
      throw ManeuverError("unknown maneuver '" + name_or_path +
                          "': neither a shipped cycle nor a file; the cycles: " + cycles);
    }
    try {
      const io::Maneuver m = io::LoadManeuverCsv(name_or_path);
      name = m.name;
      return m.duration_s();
    } catch (const io::ManeuverFileError& e) {
      throw ManeuverError(std::string("neither a drive cycle (") + cycle_error.what() + ") nor a maneuver file (" +
                          e.what() + ")");
    }
  }
}

// A log the daemon can write: opened for appending once (created if missing) and closed again.
void CheckWritable(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (f == nullptr) throw ManeuverError("cannot write the log '" + path + "'");
  std::fclose(f);
}

}  // namespace

ManeuverFactory::ManeuverFactory(const DaemonBench& bench, bench::BenchHardware& hardware, const DaemonConfig& config)
    : bench_(bench),
      hardware_(hardware),
      core_options_{.controller = config.controller,
                    .vehicle_step_s = config.vehicle_step_s,
                    .input_timeout_s = config.input_timeout_s} {}

std::unique_ptr<Maneuver> ManeuverFactory::Prepare(const StartRequest& r) const {
  auto m = std::make_unique<Maneuver>();
  BenchCoreOptions o = core_options_;
  if (!r.controller.empty()) {
    const control::ControllerEntry* e = control::FindControllerByName(r.controller);
    if (e == nullptr) {
      throw ManeuverError("unknown controller '" + r.controller + "' (" + control::ControllerNameList() + ")");
    }
    o.controller = e->kind;
  }
  // Also finite and bounded: the loop counts the maneuver's periods (llround) and the status
  // publishes the duration.
  if (!(r.duration_s >= 0.0 && r.duration_s <= kMaxManeuverDurationS)) {
    throw ManeuverError("duration_s must be in [0, 1e6] s");
  }
  m->name = "manual";
  if (!r.maneuver.empty()) m->duration_s = ManeuverLength(r.maneuver, m->name);
  if (r.duration_s > 0.0) m->duration_s = r.duration_s;
  if (!r.log_path.empty()) CheckWritable(r.log_path);
  m->log_path = r.log_path;
  m->controller = o.controller;
  m->core = std::make_unique<BenchCore>(bench_.setup, bench_.vehicle, hardware_, o);
  return m;
}

}  // namespace velbench::daemon
