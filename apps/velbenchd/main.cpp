// SPDX-License-Identifier: Apache-2.0
// velbenchd: the VEL bench daemon (issues 6, 16; docs/daemon.md). A server for a shift: INACTIVE
// until an operator's START, then the maneuver's closed loop in a 10 kHz real-time loop (the car's
// pedal/torque from CAN, every state over LCM), FAULT on a trip until RESET; --auto-start (or
// --duration) runs one maneuver and exits.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "daemon_runner.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/io/config_path.hpp"
#include "velbench/can/can_bus.hpp"
#include "velbench/can/can_receiver.hpp"
#include "velbench/daemon/daemon_config.hpp"
#include "velbench/daemon/maneuver.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/version.hpp"

namespace {

velbench::core::StopFlag g_stop;
extern "C" void RequestStop(int) { g_stop.Request(); }

int Main(int argc, char** argv) {
  struct sigaction sa {};
  sa.sa_handler = RequestStop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A file-size limit on --lcm-log must not kill the bench mid-maneuver (SIGXFSZ's default): write(2)
  // fails with EFBIG instead, the log ends at its last complete record and the loop goes on.
  std::signal(SIGXFSZ, SIG_IGN);

  CLI::App app{"velbenchd: the VEL bench daemon (CAN in, 10 kHz bench + LQI*, LCM out)"};
  app.set_version_flag("--version", std::string("velbenchd ") + velbench::kVersion);
  std::string config = velbench::io::ConfigPath("daemon/default.yaml"), clock = "real", can_url, lcm_url, lcm_log,
              hardware_url;
  velbench::app::DaemonRunOptions o;
  app.add_option("--config", config, "daemon configuration (default " + config + ")")->check(CLI::ExistingFile);
  app.add_option("--clock", clock,
                 "real (10 kHz on the wall clock, default) or sim (lockstep with the CAN sender's time)")
      ->check(CLI::IsMember({"real", "sim"}));
  app.add_flag("--auto-start", o.auto_start,
               "batch: run one maneuver at once (the configuration's controller) and exit after it; without it "
               "the daemon waits INACTIVE for `velbench bench start`");
  app.add_option("--maneuver", o.maneuver, "--auto-start: the drive cycle or maneuver file whose length ends it");
  app.add_option(
      "--duration", o.duration_s,
      "--auto-start (implied): seconds to run (0: the maneuver's length, SIGINT/SIGTERM or the input's end)");
  app.add_option("--hardware", hardware_url,
                 "the bench's hardware, overrides hardware.url (sim, udp:listen=H:P,peer=H:P[,...])");
  app.add_option("--can", can_url,
                 "CAN transport URL, overrides can.url (socketcan:IFACE, udp:listen=..,peer=.., log:FILE)");
  app.add_option("--lcm-url", lcm_url, "LCM URL, overrides lcm.url");
  app.add_option("--lcm-log", lcm_log, "also write every published message to this LCM log");
  app.add_option("--sim-idle-timeout", o.sim_idle_timeout_s,
                 "sim clock: end after this many wall seconds without frames (5)");
  app.add_flag("--json", o.json, "print the summary as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // --help and --version: 0; a bad flag: bad input
    return status == 0 ? velbench::core::kExitOk : velbench::core::kExitBadInput;
  }
  try {
    o.config = velbench::daemon::LoadDaemonConfig(config);
    if (!can_url.empty()) o.config.can_url = can_url;
    if (!lcm_url.empty()) o.config.lcm_url = lcm_url;
    if (!hardware_url.empty()) o.config.hardware_url = hardware_url;
    if (o.duration_s > 0.0 || !o.maneuver.empty()) o.auto_start = true;
    o.lcm_log = lcm_log;
    o.sim_clock = clock == "sim";
    o.stop = &g_stop;
    return velbench::app::RunDaemon(o);
  } catch (const velbench::io::ConfigError& e) {
    std::fprintf(stderr, "velbenchd: configuration error: %s\n", e.what());
  } catch (const velbench::io::DbcError& e) {
    std::fprintf(stderr, "velbenchd: DBC error: %s\n", e.what());
  } catch (const velbench::can::CanBusError& e) {
    std::fprintf(stderr, "velbenchd: CAN error: %s\n", e.what());
  } catch (const velbench::daemon::ManeuverError& e) {
    std::fprintf(stderr, "velbenchd: maneuver error: %s\n", e.what());
  } catch (const velbench::can::SignalLookupError& e) {
    std::fprintf(stderr, "velbenchd: DBC error: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "velbenchd: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "velbenchd: error: %s\n", e.what());
    return velbench::core::kExitError;
  }
  return velbench::core::kExitBadInput;
}

}  // namespace

// Nothing escapes main: an exception that no handler above took is an internal error.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "velbenchd: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "velbenchd: internal error\n");
  }
  return velbench::core::kExitError;
}
