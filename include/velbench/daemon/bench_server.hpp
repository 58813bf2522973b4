// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench daemon as a server for a shift (docs/daemon.md "Lifecycle"): every period of its
// 10 kHz loop it takes the operator's commands (daemon/command_listener.hpp), applies the
// lifecycle (daemon/bench_lifecycle.hpp), runs the active maneuver's closed loop (BenchCore) or
// keeps the machines torque-free, publishes the telemetry at its rates and the status on every
// change and as a heartbeat, and hands each ended maneuver to the main thread for its summary.
//
//   INACTIVE: hardware Read/Write with zero commands (the drives' link stays alive), no maneuver
//   ACTIVE:   the maneuver's BenchCore; its end (length, --duration, the end of the lockstep
//             input) or STOP ramps the machines down -> summary -> INACTIVE
//   FAULT:    a trip (the safety monitor, the CAN watchdog, a drive fault) ramps down -> summary;
//             latched until RESET (a faulted hardware backend is configured again on RESET).
//             A hardware backend in kError while INACTIVE (a drive link fault between
//             maneuvers, an enable that failed at START) latches FAULT too, its error() the trip
//             reason.
//   ESTOP:    the ramp at once, from any state -> FAULT once the machines are at zero
//
// Period k's order: commands, then the state's work, then the status. A command's ack goes out
// in the period that decided it. Loop thread only (Step), except TakeEnded (main thread).
// No allocation, lock or system call in Step beyond the hardware backend's and the CAN link's
// (with --clock sim and no maneuver, Step sleeps one period: simulated time has no sender then;
// with a maneuver, a period waits for the sender's time at most kLockstepWait_s and is repeated,
// so that commands are taken, the heartbeat goes on and the drives get KeepAlive while the car is
// not there).
//
// Usage:
//   BenchServer server(options, bench, hardware, link, publisher, &listener, &stop_flag);
//   server.StartNow(factory.Prepare({...}));      // batch: a maneuver from the first period
//   RtLoop loop(o, [&](const rt::StepInfo& i) { return server.Step(i); });
//   main thread: while (auto m = server.TakeEnded()) PrintSummary(*m);

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/core/spsc_queue.hpp"
#include "velbench/core/stop_token.hpp"
#include "velbench/daemon/bench_lifecycle.hpp"
#include "velbench/daemon/car_can_link.hpp"
#include "velbench/daemon/command_listener.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/daemon/maneuver.hpp"
#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/rt/rt_loop.hpp"

namespace velbench::daemon {

struct BenchServerOptions {
  bool sim_clock = false;
  double period_s = 1e-4;
  double state_rate_hz = 1000.0, stats_rate_hz = 10.0, torque_command_rate_hz = 100.0;
  double heartbeat_rate_hz = 20.0;  ///< bench_status_t besides every change
  /// Batch: shut down once the first maneuver has ended (and the machines are at zero).
  bool shutdown_after_first_maneuver = false;
};

class BenchServer {
 public:
  static constexpr std::size_t kEndedCapacity = 64;
  /// START is refused while a hub turns faster (a maneuver's virtual vehicle starts at rest).
  static constexpr double kRestSpeed_rad_s = 0.5;
  /// Between maneuvers the car holds its friction brakes with this moment (axle sum, N*m).
  static constexpr double kHoldingBrake_nm = 1000.0;
  /// --clock sim: a maneuver period waits for the car at most this long (wall) before it is
  /// repeated: half of drive-sim's default 20 ms watchdog, so KeepAlive comes in time.
  static constexpr double kLockstepWait_s = 0.01;

  /// The hardware configured and active (torque-free until a maneuver writes commands).
  BenchServer(const BenchServerOptions& options, const DaemonBench& bench, bench::BenchHardware& hardware,
              CarCanLink& link, rt::LcmPublisher& publisher, CommandListener* commands, const core::StopFlag* stop);

  /// Before the loop runs: `m` is ACTIVE from the first period (batch runs, --auto-start); it
  /// begins (and the hardware is activated) in that period, on the loop thread.
  void StartNow(std::unique_ptr<Maneuver> m);
  /// One period; false when the daemon shuts down (SHUTDOWN, a signal, a batch run's end).
  bool Step(const rt::StepInfo& info);
  void set_loop(const rt::RtLoop& loop) { loop_ = &loop; }
  /// Loop thread, as each maneuver's summary is taken (before TakeEnded hands the maneuver to the
  /// main thread): e.g. a copy of the hardware backend's own counters into a slot of `context`
  /// by m.index. Must not allocate, lock or block. Set before the loop runs.
  using SummaryHook = void (*)(void* context, const Maneuver& m);
  void set_summary_hook(SummaryHook hook, void* context) {
    summary_hook_ = hook;
    summary_context_ = context;
  }

  /// Main thread: the next ended maneuver (outcome filled) or a rejected START's (accepted false).
  std::unique_ptr<Maneuver> TakeEnded();
  /// Any thread.
  Lifecycle lifecycle() const { return lifecycle_.load(std::memory_order_relaxed); }
  int maneuvers_run() const { return maneuvers_run_.load(std::memory_order_relaxed); }
  long long commands_malformed() const { return malformed_; }  ///< loop thread, or after the loop

 private:
  void TakeCommands();
  void Apply(const CommandItem& item);
  void Begin(Maneuver* m);
  void StepManeuver();
  void CheckManeuverEnd();
  void TakeSummary(const char* end_reason);
  void EndManeuver();
  void IdlePeriod();
  void OnSignal();
  void Publish(std::int64_t step);
  void PublishState(const BenchCore& core);  // bench state, energy, controller, CAN inputs
  void PostStatus(telemetry::BenchStatus::ManeuverLog log = telemetry::BenchStatus::ManeuverLog::kKeep);
  void Ack(const CommandItem& item, bool accepted, const char* reason);
  void Retire(Maneuver* m);
  void SetLifecycle(Lifecycle s) { lifecycle_.store(s, std::memory_order_relaxed); }
  bool ShuttingDown() const;
  bool AtRest() const;        // both hubs below kRestSpeed_rad_s at the last idle period
  void LatchHardwareError();  // INACTIVE with the hardware in kError -> FAULT, its error the reason

  BenchServerOptions o_;
  bench::BenchHardware& hardware_;
  CarCanLink& link_;
  rt::LcmPublisher& publisher_;
  CommandListener* commands_;
  const core::StopFlag* stop_;
  const rt::RtLoop* loop_ = nullptr;
  rt::LoopStatistics loop_at_start_;  // the loop's counts at the maneuver's Begin
  SummaryHook summary_hook_ = nullptr;
  void* summary_context_ = nullptr;
  /// Due at periods 0, every, 2 every, ... of a count that goes up by one per call (k % every == 0
  /// without the division in every period).
  struct Schedule {
    long long every, next = 0;
    bool Due(long long k) {
      if (k < next) return false;
      next = k + every;
      return true;
    }
    void Restart() { next = 0; }
  };

  double ratio_, machine_limit_nm_;
  Schedule state_, stats_, torque_, heartbeat_;  // state messages, loop stats, torque to the car, status
  Schedule waits_;                               // a status every so many lockstep waits
  long long waits_count_ = 0;
  long long length_steps_ = 0;  // the maneuver's length in periods (0: none)

  std::atomic<Lifecycle> lifecycle_{Lifecycle::kInactive};
  std::atomic<int> maneuvers_run_{0};
  Maneuver* pending_start_ = nullptr;  // StartNow's, until the first period
  Maneuver* maneuver_ = nullptr;       // the running one (ACTIVE, or ramping down into FAULT/INACTIVE)
  std::int64_t step_ = 0;
  bool stepped_ = false, waiting_ = false;  // this period: the maneuver ran / waits for its sender
  double now_s_ = 0.0;
  const char* end_reason_ = "";
  bool summary_taken_ = false, stopped_by_operator_ = false, shutdown_ = false, signal_handled_ = false;
  telemetry::BenchStatus status_;  // the last published, for "on change"
  bool status_changed_ = true;
  long long accepted_ = 0, rejected_ = 0, malformed_ = 0;
  bench::BenchMeasurements idle_measurements_;
  CommandItem taken_;  // the command being applied
  std::array<long long, 4> can_at_start_{};
  std::array<char, 64> reason_{};  // a formatted ack reason (no allocation)  // link frames, malformed, out of range,
                                   // torque sent at START
  core::SpscQueue<Maneuver*, kEndedCapacity> ended_;
};

}  // namespace velbench::daemon
