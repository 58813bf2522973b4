// SPDX-License-Identifier: Apache-2.0
// `velbench drive-sim`: the loading-machine drives of the two-wheel bench in their own process
// (issue 16): the simulated bench (drive lag, three-mass plants, differential, dead times,
// encoder) behind the UDP process image of docs/drive-protocol.md, stepped once per command
// frame, with its own watchdog. The moment the watchdog trips, stderr says so:
//   drive-sim: watchdog: no command for 20.1 ms, machines torque-free
// At the end (SIGINT/SIGTERM or --duration) a summary: cycles, connects, lost and malformed
// frames, the watchdog trips with their times, and whether the machines are torque-free.
#include "velbench/drive_sim_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "velbench/app/summary_json.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/core/monotonic_clock.hpp"
#include "velbench/drive/drive_sim_server.hpp"
#include "velbench/drive/process_image.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_setup.hpp"

namespace velbench::app {
namespace {

struct Served {
  double wall_s = 0.0;
  bool interrupted = false;
};

bool Stopped(const DriveSimOptions& o) { return o.stop != nullptr && o.stop->requested(); }

// Serves until a stop request or the duration; says on stderr when the watchdog trips or clears.
Served Serve(const DriveSimOptions& o, drive::DriveSimServer& drives) {
  const double start = core::MonotonicSeconds();
  Served r;
  bool latched = false;
  for (;;) {
    if (Stopped(o)) {
      r.interrupted = true;
      break;
    }
    const double elapsed = core::MonotonicSeconds() - start;
    if (o.duration_s > 0.0 && elapsed >= o.duration_s) break;
    const double wait = o.duration_s > 0.0 ? std::min(0.05, o.duration_s - elapsed) : 0.05;
    const drive::DriveSimEvent e = drives.Serve(wait);
    if (e.watchdog_tripped) {
      std::fprintf(stderr, "drive-sim: watchdog: no command for %.1f ms, machines torque-free\n", e.silence_s * 1e3);
      std::fflush(stderr);
    }
    if (latched && !drives.stats().watchdog_latched) std::fprintf(stderr, "drive-sim: fault reset: watchdog cleared\n");
    latched = drives.stats().watchdog_latched;
  }
  r.wall_s = core::MonotonicSeconds() - start;
  return r;
}

nlohmann::json SummaryJson(const DriveSimOptions& o, const std::string& bench, double step_s,
                           const drive::DriveSimServer& drives, const Served& r) {
  const drive::DriveSimStats& s = drives.stats();
  nlohmann::json trips = nlohmann::json::array();
  for (int i = 0; i < std::min(s.watchdog_trips, drive::DriveSimStats::kTripTimes); ++i) {
    const auto k = static_cast<std::size_t>(i);
    trips.push_back({{"t_s", s.trip_time_s[k]}, {"silence_s", s.trip_silence_s[k]}});
  }
  nlohmann::json malformed = nlohmann::json::object();
  for (int i = 1; i < static_cast<int>(drive::DecodeError::kCount); ++i) {
    const auto e = static_cast<drive::DecodeError>(i);
    malformed[drive::ToKey(e)] = s.decode.of(e);
  }
  return {{"command", "drive-sim"},
          {"listen", o.listen},
          {"peer", o.peer},
          {"bench", bench},
          {"watchdog_s", o.watchdog_s},
          {"frames", s.frames},
          {"cycles", s.cycles},
          {"simulated_s", static_cast<double>(s.cycles) * step_s},
          {"connects", s.connects},
          {"keepalives", s.keepalives},
          {"commands_lost", s.seq_gaps},
          {"malformed", s.malformed},
          {"malformed_by_reason", malformed},
          {"send_failures", s.send_failures},
          {"watchdog_trips", s.watchdog_trips},
          {"trips", trips},
          {"watchdog_latched", s.watchdog_latched},
          {"torque_free", !s.enabled},
          {"wall_s", r.wall_s},
          {"interrupted", r.interrupted}};
}

void PrintSummary(const DriveSimOptions& o, double step_s, const drive::DriveSimServer& drives, const Served& r) {
  const drive::DriveSimStats& s = drives.stats();
  std::printf(
      "drive-sim: %lld cycles (%.3f s simulated) in %.2f s wall%s; %lld connects, %lld keepalives, %lld command "
      "frames lost, %lld malformed\n",
      s.cycles, static_cast<double>(s.cycles) * step_s, r.wall_s, r.interrupted ? ", INTERRUPTED" : "", s.connects,
      s.keepalives, s.seq_gaps, s.malformed);
  std::printf("  watchdog %.1f ms: %d trip%s", o.watchdog_s * 1e3, s.watchdog_trips, s.watchdog_trips == 1 ? "" : "s");
  for (int i = 0; i < std::min(s.watchdog_trips, drive::DriveSimStats::kTripTimes); ++i) {
    const auto k = static_cast<std::size_t>(i);
    std::printf("%s at %.3f s (no command for %.1f ms)", i == 0 ? ":" : ",", s.trip_time_s[k],
                s.trip_silence_s[k] * 1e3);
  }
  std::printf("\n  machines %s\n", s.watchdog_latched ? "torque-free (watchdog latched until a fault reset)"
                                   : s.enabled        ? "enabled"
                                                      : "torque-free (not enabled)");
}

}  // namespace

int RunDriveSim(const DriveSimOptions& o) {
  if (!(o.watchdog_s > 0.0)) throw std::invalid_argument("drive-sim: --watchdog must be > 0 s");
  try {  // a bad address is bad input; a port in use is found when the server binds
    drive::ParseEndpoint(o.listen, "listen");
    drive::ParseEndpoint(o.peer, "peer");
  } catch (const drive::DriveLinkError& e) {
    throw std::invalid_argument(std::string("drive-sim: ") + e.what());
  }
  const std::string bench = o.bench.empty() ? loop::DefaultBenchConfigPath() : o.bench;
  const loop::BenchSetup setup = loop::BenchSetup::FromConfig(loop::LoadBenchConfig(bench));
  drive::DriveSimServer drives(setup.bench, {.listen = o.listen, .peer = o.peer, .watchdog_s = o.watchdog_s});
  std::fprintf(stderr, "drive-sim: drives on %s for the controller at %s (bench %s, step %.0f us, watchdog %.1f ms)\n",
               o.listen.c_str(), o.peer.c_str(), bench.c_str(), setup.step_s * 1e6, o.watchdog_s * 1e3);
  const Served r = Serve(o, drives);
  if (o.json) {
    std::cout << SummaryJsonText(SummaryJson(o, bench, setup.step_s, drives, r)) << "\n";
  } else {
    PrintSummary(o, setup.step_s, drives, r);
  }
  return r.interrupted ? core::kExitInterrupted : core::kExitOk;
}

CLI::App* AddDriveSimCommand(CLI::App& app, DriveSimOptions& o) {
  CLI::App* cmd = app.add_subcommand("drive-sim",
                                     "Run the bench's loading-machine drives (simulated) behind the UDP process image");
  cmd->add_option("--listen", o.listen, "HOST:PORT the drives receive on (default 127.0.0.1:6002)");
  cmd->add_option("--peer", o.peer, "HOST:PORT of the controller (default 127.0.0.1:6001)");
  cmd->add_option("--bench", o.bench, "bench configuration (default config/bench/default.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--watchdog", o.watchdog_s, "seconds without a command frame before torque-free (default 0.02)");
  cmd->add_option("--duration", o.duration_s, "stop after this many seconds (default: at SIGINT/SIGTERM)");
  cmd->add_flag("--json", o.json, "print the summary as JSON");
  return cmd;
}

}  // namespace velbench::app
