// SPDX-License-Identifier: Apache-2.0
#pragma once
// A maneuver of the bench daemon: one closed-loop run from START to its end, with its own
// BenchCore (fresh controller, virtual vehicle, energy meter), its summary and, if asked, its own
// LCM log. The car (or `velbench ecu-sim`) drives it; the daemon takes its length from the named
// drive cycle or maneuver file (the maneuver ends there, the status reports the progress).
//
// A maneuver is prepared off the loop thread (ManeuverFactory::Prepare allocates: the BenchCore,
// the cycle), handed to the loop by pointer, and handed back for its summary and destruction
// (daemon/bench_server.hpp): the loop thread never allocates or frees one.
//
// Usage:
//   ManeuverFactory factory(bench, hardware, config);
//   std::unique_ptr<Maneuver> m = factory.Prepare({.maneuver = "wltc_class1"});  // throws ManeuverError

#include <memory>
#include <stdexcept>
#include <string>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/daemon/bench_core.hpp"
#include "velbench/daemon/daemon_config.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/rt/rt_loop.hpp"
#include "velbench/telemetry/messages.hpp"

namespace velbench::daemon {

/// The longest START duration_s accepted (11.6 days); NaN, infinite and longer are rejected.
inline constexpr double kMaxManeuverDurationS = 1.0e6;

/// What START asks for (bench_command_t's fields).
struct StartRequest {
  std::string maneuver;     ///< a shipped cycle, a cycle or maneuver file; empty: none (until STOP or duration)
  std::string controller;   ///< a registry name; empty: the configuration's
  std::string log_path;     ///< empty: no log of its own
  double duration_s = 0.0;  ///< > 0: ends after this long (<= kMaxManeuverDurationS); 0: the maneuver's length
};

/// The request cannot be run (unknown controller, unreadable cycle, log not writable).
class ManeuverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a maneuver ended: what its summary reports (filled by the loop thread).
struct ManeuverOutcome {
  telemetry::RunSummary summary;  ///< as published on VELBENCH_SUMMARY
  std::int8_t run_state = 0;      ///< bench_status_t FINISHED, STOPPED or TRIPPED
  bool faulted = false;           ///< a trip, the watchdog, a drive fault or the E-stop
  rt::LoopStatistics loop;        ///< the loop's counters when it ended
  long long can_frames = 0, can_malformed = 0, can_out_of_range = 0, torque_commands_sent = 0;
  bool input_ended = false;
  // The closed loop when the summary was taken (a maneuver that ends at its length ramps the
  // machines down after it; the figures are those of its length).
  double distance_m = 0.0, soc = 0.0;
  bool tripped = false, watchdog_tripped = false;
  const char* trip_reason = "none";  ///< TripReasonText, static
};

struct Maneuver {
  std::string name;  ///< the cycle's name, the file, or "manual"
  std::string log_path;
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  double duration_s = 0.0;  ///< 0: none (until STOP or the end of the input)
  std::int64_t request_id = -1;
  std::int64_t log_token = 0;  ///< rt::LcmPublisher::PrepareManeuverLog's token (0: no log)
  int index = 0;               ///< 1, 2, ... since the daemon started (set when accepted)
  std::unique_ptr<BenchCore> core;
  ManeuverOutcome outcome;
  bool accepted = false;  ///< false: a START the loop rejected (no summary)
};

class ManeuverFactory {
 public:
  /// `bench` and `hardware` must outlive the factory and every maneuver it makes.
  ManeuverFactory(const DaemonBench& bench, bench::BenchHardware& hardware, const DaemonConfig& config);
  /// Throws ManeuverError with the reason (names the controller choices, the cycle's error).
  std::unique_ptr<Maneuver> Prepare(const StartRequest& request) const;

 private:
  const DaemonBench& bench_;
  bench::BenchHardware& hardware_;
  BenchCoreOptions core_options_;
};

}  // namespace velbench::daemon
