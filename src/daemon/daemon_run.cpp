// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/daemon_run.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "velbench/control/controller_registry.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::daemon {

DaemonBench LoadDaemonBench(const DaemonConfig& c) {
  DaemonBench b{loop::BenchSetup::FromConfig(loop::LoadBenchConfig(c.bench_config)), {}};
  if (std::abs(b.setup.step_s - c.realtime.period_s) > 1e-12) {
    throw std::runtime_error(c.source_file + ": realtime.period_s (" + std::to_string(c.realtime.period_s) +
                             ") differs from the bench's step_s (" + std::to_string(b.setup.step_s) + ")");
  }
  b.vehicle = vehicle::LoadVehicle(c.vehicle);
  return b;
}

telemetry::ControllerStatus ControllerStatusMessage(const BenchCore& core, std::int64_t utime,
                                                    double machine_moment_limit_nm) {
  const loop::BenchSnapshot& s = core.snapshot();
  telemetry::ControllerStatus cs;
  cs.utime = utime;
  cs.controller = control::FindController(core.controller().kind()).lcm_code;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& speed = core.controller().speed_controller(static_cast<int>(i));
    cs.integrator_state[i] = speed.integrator_state();
    cs.observer_speed_rad_s[i] = speed.observed_machine_speed_rad_s();
    cs.saturated[i] = std::abs(s.command.machine_moment_nm[i]) >= machine_moment_limit_nm;
  }
  cs.moment_integral_nms = core.controller().moment_integral_nms();
  cs.tripped = s.tripped;
  cs.trip_reason.Set(TripReasonText(core));
  return cs;
}

const char* TripReasonText(const BenchCore& core) {
  if (core.emergency_stopped() && !core.tripped_before_estop()) return "operator E-stop";
  return core.state().watchdog_tripped ? "CAN watchdog" : bench::ToString(core.snapshot().trip_reason);
}

const char* ExitReasonText(const BenchCore& core, const char* end_reason) {
  if (!core.faulted()) return end_reason;
  if (core.emergency_stopped() && !core.tripped_before_estop()) return "safe state: operator E-stop";
  if (core.state().watchdog_tripped) return "safe state: CAN watchdog";
  return core.snapshot().trip_reason == bench::TripReason::kDriveFault ? "safe state: drive fault"
                                                                       : "safe state: safety trip";
}

}  // namespace velbench::daemon
