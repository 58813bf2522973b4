// SPDX-License-Identifier: Apache-2.0
// Fuzz target: one operator command, the bytes as the payload of an LCM message on
// VELBENCH_COMMAND (daemon::ParseCommandMessage, then for a START daemon::PrepareStart through a
// real ManeuverFactory: the daemon's default configuration, the simulated bench). What
// CommandListener::OnMessage does, without LCM. Checked: malformed means request id -1 unless
// the message read, no maneuver and the reason; a known command keeps its code; a START is
// prepared (finite duration >= 0, the request id) or invalid with a reason, never both.
//
// The harness never writes files: a START's log_path is cleared before PrepareStart (Prepare
// would create the log). A maneuver that names a file is read (read only): the loaders refuse
// what is not a regular file (devices, FIFOs); regular files over 1 MiB are not prepared (the
// fuzzer would spend its time reading them).

#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>
#include <system_error>

#include "fuzz_support.hpp"
#include "velbench/bench/simulated_bench.hpp"
#include "velbench/daemon/command_listener.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/daemon/maneuver.hpp"
#include "velbench/io/config_path.hpp"

namespace {

namespace vd = velbench::daemon;
using velbench::fuzz::Require;

struct Rig {
  vd::DaemonConfig config = vd::LoadDaemonConfig(velbench::io::ConfigPath("daemon/default.yaml"));
  vd::DaemonBench bench = vd::LoadDaemonBench(config);
  velbench::bench::SimulatedTwoWheelBench hardware{bench.setup.bench};
  vd::ManeuverFactory factory{bench, hardware, config};
};

const vd::ManeuverFactory& Factory() {
  static Rig* rig = new Rig;  // built once per process, never destroyed (libFuzzer exits)
  return rig->factory;
}

bool TooLargeToRead(const std::string& maneuver) {
  std::error_code ec;
  const auto status = std::filesystem::status(maneuver, ec);
  return !ec && std::filesystem::is_regular_file(status) && std::filesystem::file_size(maneuver, ec) > (1u << 20);
}

void CheckStart(vd::ParsedCommand& parsed) {
  vd::CommandItem& item = parsed.item;
  parsed.start.log_path.clear();  // never create files (see above)
  if (TooLargeToRead(parsed.start.maneuver)) return;
  const std::string why = vd::PrepareStart(Factory(), parsed.start, item);
  const std::unique_ptr<vd::Maneuver> maneuver(item.maneuver);
  Require(why.empty() == (maneuver != nullptr) && item.invalid == (maneuver == nullptr),
          "a START is prepared or invalid, never both");
  if (!maneuver) {
    Require(!item.reason.view().empty(), "an invalid START has a reason");
    return;
  }
  Require(std::isfinite(maneuver->duration_s) && maneuver->duration_s >= 0.0,
          "a prepared maneuver's duration is finite and >= 0");
  Require(maneuver->request_id == item.request_id && maneuver->core != nullptr && maneuver->log_path.empty(),
          "a prepared maneuver has the request id, its core, no log");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > INT_MAX) return 0;  // LCM's data_size as OnMessage passes it
  vd::ParsedCommand parsed = vd::ParseCommandMessage(data, static_cast<int>(size));
  vd::CommandItem& item = parsed.item;
  Require(item.maneuver == nullptr && !item.invalid, "parsing prepares nothing");
  if (item.malformed) {
    Require(std::string_view(item.reason.view()).starts_with("malformed: "), "a malformed command says so");
    Require(item.request_id == -1 || !vd::OperatorCommandFromCode(item.code),
            "a message that did not read has request id -1");
    return 0;
  }
  Require(static_cast<int>(item.command) == item.code, "a known command keeps its code");
  if (item.command == vd::OperatorCommand::kStart) CheckStart(parsed);
  return 0;
}
