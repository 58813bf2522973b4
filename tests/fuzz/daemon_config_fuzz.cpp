// SPDX-License-Identifier: Apache-2.0
// Fuzz target: the bench daemon's configuration (daemon::LoadDaemonConfig, `velbenchd --config
// FILE.yaml`), then the bench and vehicle it names (daemon::LoadDaemonBench), as velbenchd loads
// them before it opens anything. Nothing here opens a socket: the URLs are only read as text.
//
// The input is written to <tmp>/velbench-fuzz-<pid>-daemon/daemon/, next to links bench/, can/,
// vehicles/ and maneuvers/ to the source tree's config/ folders, so that the shipped file's
// relative paths (`bench: ../bench/default.yaml`) resolve as they do in config/daemon/. Only files
// under config/ are loaded as bench or vehicle (a fuzzed absolute path is checked to exist, no more).
//
// Errors are io::ConfigError (file:line: key: ...) and LoadDaemonBench's documented
// std::runtime_error for a realtime.period_s that is not the bench's step_s.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "velbench/daemon/daemon_config.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/io/config_reader.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& ConfigDir() {
  static const fs::path dir = fs::canonical(fs::path(VELBENCH_SOURCE_DIR) / "config");
  return dir;
}

// The scratch tree (once per process, removed at exit); TMPDIR points InputFile into it.
void MakeScratchTree() {
  static const bool made = [] {
    // Once, before InputFile's first call; the fuzzer runs one input at a time on one thread.
    const char* tmp = std::getenv("TMPDIR");  // NOLINT(concurrency-mt-unsafe)
    static const fs::path root = fs::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") /
                                 ("velbench-fuzz-" + std::to_string(::getpid()) + "-daemon");
    fs::create_directories(root / "daemon");
    for (const char* sub : {"bench", "can", "vehicles", "maneuvers"}) {
      std::error_code ec;
      fs::create_directory_symlink(ConfigDir() / sub, root / sub, ec);
    }
    ::setenv("TMPDIR", (root / "daemon").c_str(), 1);  // NOLINT(concurrency-mt-unsafe)
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(root, ec);  // the links, not what they point to
    });
    return true;
  }();
  (void)made;
}

bool UnderConfigDir(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  if (ec) return false;
  const auto [end, _] = std::mismatch(ConfigDir().begin(), ConfigDir().end(), p.begin(), p.end());
  return end == ConfigDir().end();
}

void CheckPromises(const velbench::daemon::DaemonConfig& c) {
  using velbench::fuzz::Require;
  const auto& rt = c.realtime;
  Require(rt.period_s >= 1e-6 && rt.period_s <= 1e-2, "realtime.period_s in [1e-6, 1e-2]");
  Require(rt.priority >= 0 && rt.priority <= 99 && rt.cpu >= -1 && rt.max_catch_up >= 0, "realtime integers in range");
  for (const double hz : {c.torque_command_rate_hz, c.state_rate_hz, c.stats_rate_hz, c.status_rate_hz}) {
    Require(hz > 0.0 && hz * rt.period_s <= 1.0 + 1e-9, "every rate positive and not faster than the loop");
  }
  Require(c.status_rate_hz >= 10.0, "status heartbeat >= 10 Hz");
  Require(c.input_timeout_s > 0.0 && c.vehicle_step_s > 0.0, "positive CAN timeout and vehicle step");
  Require(fs::is_regular_file(c.bench_config) && fs::is_regular_file(c.dbc), "bench and DBC files exist");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  MakeScratchTree();
  const std::string path = velbench::fuzz::InputFile(data, size, "daemon.yaml");
  try {
    const velbench::daemon::DaemonConfig c = velbench::daemon::LoadDaemonConfig(path);
    CheckPromises(c);
    const bool vehicle_shipped = c.vehicle.find('/') == std::string::npos;
    if (UnderConfigDir(c.bench_config) && (vehicle_shipped || UnderConfigDir(c.vehicle))) {
      (void)velbench::daemon::LoadDaemonBench(c);
    }
  } catch (const velbench::io::ConfigError&) {
    // the located error a user sees
  } catch (const std::runtime_error& e) {
    if (typeid(e) != typeid(std::runtime_error) ||
        std::string(e.what()).find(": realtime.period_s (") == std::string::npos)
      throw;  // anything but the documented period mismatch is a finding
  }
  return 0;
}
