// SPDX-License-Identifier: Apache-2.0
#pragma once
// The pieces of a bench-daemon run that are neither its I/O (daemon/car_can_link.hpp, the LCM
// publisher) nor its loop (daemon/bench_core.hpp): the bench and vehicle a configuration names,
// checked against the loop's period; the controller-status message of a period; and the texts
// with which a run's trip and end are reported. velbenchd (apps/velbenchd) is built from them and
// so is any other front end of the daemon's core.
//
// Usage:
//   const DaemonBench bench = LoadDaemonBench(config);        // throws, naming the file and key
//   BenchCore core(bench.setup, bench.vehicle, {...});
//   publisher.Post(ControllerStatusMessage(core, utime, bench.setup.limits.machine_moment_nm));
//   std::puts(ExitReasonText(core, "duration reached"));      // "safe state: CAN watchdog" after a trip

#include <cstdint>

#include "velbench/daemon/bench_core.hpp"
#include "velbench/daemon/daemon_config.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/telemetry/messages.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::daemon {

struct DaemonBench {
  loop::BenchSetup setup;
  vehicle::VehicleParams vehicle;
};

/// The bench (config.bench_config) and vehicle (config.vehicle) of a daemon configuration.
/// Throws io::ConfigError for a bad file, std::runtime_error when realtime.period_s is not the
/// bench's step_s (the loop's period is the bench's step).
DaemonBench LoadDaemonBench(const DaemonConfig& config);

/// The controller_status message of the period just stepped: the controller (its registry LCM
/// code), its integrators and observers, whether each machine moment is at
/// `machine_moment_limit_nm`, the trip.
telemetry::ControllerStatus ControllerStatusMessage(const BenchCore& core, std::int64_t utime,
                                                    double machine_moment_limit_nm);

/// What tripped the bench: "CAN watchdog", or the safety monitor's reason ("none" untripped).
const char* TripReasonText(const BenchCore& core);

/// How a run ended: after a fault "safe state: CAN watchdog" or "safe state: safety trip", else
/// `end_reason` (the duration, the operator's stop, the end of the input).
const char* ExitReasonText(const BenchCore& core, const char* end_reason);

}  // namespace velbench::daemon
