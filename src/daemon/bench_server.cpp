// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/bench_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "velbench/bench_status_t.hpp"
#include "velbench/core/friction_brake.hpp"
#include "velbench/telemetry/snapshot_messages.hpp"

namespace velbench::daemon {
namespace {

long long Every(double hz, double period_s) { return std::max<long long>(1, std::llround(1.0 / (hz * period_s))); }

using ManeuverLog = telemetry::BenchStatus::ManeuverLog;

}  // namespace

BenchServer::BenchServer(const BenchServerOptions& o, const DaemonBench& bench, bench::BenchHardware& hardware,
                         CarCanLink& link, rt::LcmPublisher& publisher, CommandListener* commands,
                         const core::StopFlag* stop)
    : o_(o),
      hardware_(hardware),
      link_(link),
      publisher_(publisher),
      commands_(commands),
      stop_(stop),
      ratio_(bench.vehicle.driveline.total_ratio()),
      machine_limit_nm_(bench.setup.limits.machine_moment_nm),
      state_{Every(o.state_rate_hz, o.period_s)},
      stats_{Every(o.stats_rate_hz, o.period_s)},
      torque_{Every(o.torque_command_rate_hz, o.period_s)},
      heartbeat_{Every(o.heartbeat_rate_hz, o.period_s)},
      waits_{Every(o.heartbeat_rate_hz, kLockstepWait_s)} {
  status_.lifecycle = static_cast<std::int8_t>(Lifecycle::kInactive);
  status_.state = velbench::bench_status_t::IDLE;
  status_.heartbeat_period_s = static_cast<double>(heartbeat_.every) * o.period_s;
}

void BenchServer::StartNow(std::unique_ptr<Maneuver> m) { pending_start_ = m.release(); }

bool BenchServer::Step(const rt::StepInfo& info) {
  step_ = info.step;
  now_s_ = info.t_s;
  // StartNow's maneuver begins on the loop thread: the drives are enabled right before their first
  // cyclic period (not before the loop's set-up, e.g. mlockall, which would starve their watchdog).
  if (pending_start_ != nullptr) {
    Begin(pending_start_);
    pending_start_ = nullptr;
  }
  TakeCommands();
  if (stop_ != nullptr && stop_->requested() && !signal_handled_) OnSignal();
  if (maneuver_ != nullptr) {
    StepManeuver();
  } else {
    IdlePeriod();
  }
  Publish(info.step);
  return !ShuttingDown();
}

std::unique_ptr<Maneuver> BenchServer::TakeEnded() {
  Maneuver* m = nullptr;
  return ended_.TryPop(m) ? std::unique_ptr<Maneuver>(m) : nullptr;
}

bool BenchServer::ShuttingDown() const { return shutdown_ && maneuver_ == nullptr; }

// --- Commands ---------------------------------------------------------------------------------

void BenchServer::TakeCommands() {
  if (commands_ == nullptr) return;
  // A member, not a local: a CommandItem is 100 bytes of zeroed fields, every period otherwise.
  while (commands_->TryTake(taken_)) Apply(taken_);
}

void BenchServer::Apply(const CommandItem& item) {
  if (item.malformed || item.invalid) {
    malformed_ += item.malformed ? 1 : 0;
    Ack(item, false, item.reason.data);
    if (item.maneuver != nullptr) Retire(item.maneuver);
    return;
  }
  CommandVerdict v = Admit(lifecycle(), item.command);
  // The hardware must take part: enable the drives for a START, reconnect a faulted backend on RESET.
  // A maneuver starts from a bench at rest: its virtual vehicle starts at standstill.
  if (v.accepted && item.command == OperatorCommand::kStart && !AtRest()) {
    const auto rad_s = [this](int i) {
      return static_cast<int>(std::lround(std::clamp(idle_measurements_.side[i].hub_speed_rad_s, -9999.0, 9999.0)));
    };
    std::snprintf(reason_.data(), reason_.size(), "START while the wheels turn (%d, %d rad/s): wait for standstill",
                  rad_s(0), rad_s(1));
    v = {false, reason_.data()};
  }
  if (v.accepted && item.command == OperatorCommand::kStart && hardware_.state() != bench::HardwareState::kActive &&
      !hardware_.Activate()) {
    v = {false, "START: the hardware cannot be activated (RESET, or see the daemon's output)"};
    LatchHardwareError();  // an enable that failed (kError): FAULT with its reason, RESET recovers
  }
  if (v.accepted && item.command == OperatorCommand::kReset && hardware_.state() == bench::HardwareState::kError &&
      !hardware_.Configure()) {
    v = {false, "RESET: the hardware cannot be configured again (the drives do not answer)"};
    status_.trip_reason.Set(hardware_.error());  // still FAULT, with the reconnect's reason
  }
  if (!v.accepted) {
    Ack(item, false, v.reason);
    if (item.maneuver != nullptr) Retire(item.maneuver);
    return;
  }
  switch (item.command) {
    case OperatorCommand::kStatus:
      break;
    case OperatorCommand::kStart:
      Begin(item.maneuver);
      break;
    case OperatorCommand::kStop:
      stopped_by_operator_ = true;
      end_reason_ = "stopped (operator)";
      maneuver_->core->RequestSafeStop();
      break;
    case OperatorCommand::kEstop:
      SetLifecycle(Lifecycle::kEstop);
      status_.trip_reason.Set("operator E-stop");
      if (maneuver_ != nullptr) {
        maneuver_->core->EmergencyStop();
        if (!summary_taken_) end_reason_ = "E-stop (operator)";
      }
      break;
    case OperatorCommand::kReset:
      SetLifecycle(Lifecycle::kInactive);
      break;
    case OperatorCommand::kShutdown:
      shutdown_ = true;
      break;
  }
  Ack(item, true, v.reason);
}

void BenchServer::Ack(const CommandItem& item, bool accepted, const char* reason) {
  (accepted ? accepted_ : rejected_) += 1;
  telemetry::CommandAck a;
  a.utime = telemetry::Microseconds(now_s_);
  a.request_id = item.request_id;
  a.command = item.code;
  a.accepted = accepted;
  a.reason.Set(reason);
  a.lifecycle = static_cast<std::int8_t>(lifecycle());
  a.maneuver_index = maneuver_ != nullptr ? maneuver_->index : status_.maneuver_index;
  publisher_.Post(a);
  status_changed_ = true;
}

void BenchServer::OnSignal() {
  signal_handled_ = true;
  shutdown_ = true;
  if (maneuver_ == nullptr) return;
  stopped_by_operator_ = true;
  if (!maneuver_->core->stop_requested()) end_reason_ = "stopped (signal)";
  maneuver_->core->RequestSafeStop();
}

// --- Maneuvers --------------------------------------------------------------------------------

bool BenchServer::AtRest() const {
  for (const bench::SideMeasurement& side : idle_measurements_.side) {
    if (!(std::abs(side.hub_speed_rad_s) <= kRestSpeed_rad_s)) return false;
  }
  return true;
}

void BenchServer::Begin(Maneuver* m) {
  m->accepted = true;
  m->index = maneuvers_run_.load(std::memory_order_relaxed) + 1;
  maneuvers_run_.store(m->index, std::memory_order_relaxed);
  maneuver_ = m;
  length_steps_ = std::llround(m->duration_s / o_.period_s);
  state_.Restart();
  torque_.Restart();
  summary_taken_ = stopped_by_operator_ = false;
  end_reason_ = "";
  link_.RestartManeuver();
  can_at_start_ = {link_.frames(), link_.malformed(), link_.out_of_range(), link_.torque_commands_sent()};
  loop_at_start_ = loop_ != nullptr ? loop_->Stats() : rt::LoopStatistics{};
  if (hardware_.state() == bench::HardwareState::kInactive) hardware_.Activate();
  SetLifecycle(Lifecycle::kActive);
  status_.state = velbench::bench_status_t::RUNNING;
  status_.message.Set("");
  status_.maneuver.Set(m->name);
  status_.maneuver_index = m->index;
  status_.maneuver_duration_s = m->duration_s;
  status_.maneuver_time_s = status_.progress = 0.0;
  status_.maneuver_log_token = m->log_token;
  PostStatus(m->log_token > 0 ? ManeuverLog::kOpen : ManeuverLog::kKeep);
}

void BenchServer::StepManeuver() {
  BenchCore& core = *maneuver_->core;
  // The maneuver's time is its own periods: with --clock sim a period may wait for the sender.
  const double t_m = static_cast<double>(core.state().steps) * o_.period_s;
  // The operator's STOP or E-stop ramps down without waiting for the car (its timing is the
  // operator's, not the inputs'); everything else stays in lockstep with the car's time.
  const bool operator_ramp = core.emergency_stopped() || stopped_by_operator_;
  const double max_wait_s = !o_.sim_clock   ? std::numeric_limits<double>::infinity()
                            : operator_ramp ? 0.0
                                            : kLockstepWait_s;
  const CarCanLink::InputState in = link_.Receive(t_m, max_wait_s);
  stepped_ = false;
  waiting_ = in == CarCanLink::InputState::kWaiting && !operator_ramp;
  if (waiting_) {  // commands and the status go on; this maneuver period comes again
    hardware_.KeepAlive();
    return;
  }
  if (in == CarCanLink::InputState::kEnded) {
    maneuver_->outcome.input_ended = true;
    if (!summary_taken_ && !core.stop_requested()) end_reason_ = link_.input_end_reason();
    if (!core.stop_requested()) core.RequestSafeStop();
  }
  core.Step(link_.Inputs());
  stepped_ = true;
  CheckManeuverEnd();
}

void BenchServer::CheckManeuverEnd() {
  BenchCore& core = *maneuver_->core;
  if (!summary_taken_ && length_steps_ > 0 && core.state().steps >= length_steps_) {
    TakeSummary("duration reached");
    core.RequestSafeStop();
  }
  // A trip the operator did not ask for latches FAULT at once; the ramp-down runs on.
  if (core.faulted() && lifecycle() == Lifecycle::kActive) {
    SetLifecycle(Lifecycle::kFault);
    status_.trip_reason.Set(TripReasonText(core));
    status_changed_ = true;
  }
  if (core.tripped() && core.ramped_down()) EndManeuver();
}

void BenchServer::TakeSummary(const char* end_reason) {
  const BenchCore& core = *maneuver_->core;
  ManeuverOutcome& out = maneuver_->outcome;
  if (loop_ != nullptr) {
    // The counts are this maneuver's (since Begin, at the loop's statistics refresh); the latency
    // summaries stay the loop's since the daemon started (no histograms per maneuver).
    out.loop = loop_->Stats();
    out.loop.steps -= loop_at_start_.steps;
    out.loop.overruns -= loop_at_start_.overruns;
    out.loop.skipped -= loop_at_start_.skipped;
  }
  telemetry::RunSummary& sum = out.summary;
  const loop::BenchSnapshot& s = core.snapshot();
  sum.utime = telemetry::Microseconds(s.t_s);
  sum.duration_s = s.t_s;
  sum.steps = core.state().steps;
  sum.overruns = out.loop.overruns;
  sum.exit_reason.Set(ExitReasonText(core, end_reason));
  sum.energy_j = s.energy_j;
  sum.speed_rmse_rad_s = {core.SpeedRmse(0), core.SpeedRmse(1)};
  sum.drive_moment_rmse_nm = core.MomentRmse();
  sum.latency = rt::ToLatencies(out.loop);
  sum.lcm_dropped = publisher_.dropped();
  // This maneuver's CAN traffic (the link counts since the daemon started).
  out.can_frames = link_.frames() - can_at_start_[0];
  out.can_malformed = link_.malformed() - can_at_start_[1];
  out.can_out_of_range = link_.out_of_range() - can_at_start_[2];
  out.torque_commands_sent = link_.torque_commands_sent() - can_at_start_[3];
  out.distance_m = core.state().distance_m;
  out.soc = s.soc;
  out.tripped = s.tripped;
  out.watchdog_tripped = core.state().watchdog_tripped;
  out.trip_reason = TripReasonText(core);
  out.faulted = core.faulted();
  if (summary_hook_ != nullptr) summary_hook_(summary_context_, *maneuver_);
  summary_taken_ = true;
}

void BenchServer::EndManeuver() {
  if (!summary_taken_) TakeSummary(*end_reason_ != '\0' ? end_reason_ : "stopped");
  Maneuver& m = *maneuver_;
  ManeuverOutcome& out = m.outcome;
  out.run_state = out.faulted            ? velbench::bench_status_t::TRIPPED
                  : stopped_by_operator_ ? velbench::bench_status_t::STOPPED
                                         : velbench::bench_status_t::FINISHED;
  // The last period's state, whatever the rate: a log or subscriber ends on the machines at zero.
  if ((m.core->state().steps - 1) % state_.every != 0) PublishState(*m.core);
  publisher_.Post(out.summary);
  if (out.faulted && lifecycle() == Lifecycle::kActive) status_.trip_reason.Set(out.trip_reason);
  SetLifecycle(out.faulted || lifecycle() == Lifecycle::kEstop || lifecycle() == Lifecycle::kFault
                   ? Lifecycle::kFault
                   : Lifecycle::kInactive);
  if (hardware_.state() == bench::HardwareState::kActive) hardware_.Deactivate();
  status_.state = out.run_state;
  status_.message.Set(out.summary.exit_reason.view());
  PostStatus(m.log_token > 0 ? ManeuverLog::kClose : ManeuverLog::kKeep);
  maneuver_ = nullptr;
  Retire(&m);
  if (o_.shutdown_after_first_maneuver) shutdown_ = true;
}

void BenchServer::Retire(Maneuver* m) {
  if (!ended_.TryPush(m)) {
    // The main thread has not taken 64 ended maneuvers: keep the loop free of frees and drop
    // the pointer's summary rather than block (counted as a rejected command's loss).
    ++rejected_;
  }
}

void BenchServer::IdlePeriod() {
  stepped_ = waiting_ = false;
  link_.Idle(now_s_);
  hardware_.Read(idle_measurements_);
  LatchHardwareError();
  // Torque-free: no machine moment, no drive moment. The car holds its brakes between maneuvers,
  // as its driver does (a simulated bench applies them; real drives ignore the field).
  const bench::SideMeasurement* s = idle_measurements_.side.data();
  const double w_side = 0.5 * (s[0].side_shaft_speed_rad_s + s[1].side_shaft_speed_rad_s);
  bench::BenchCommands idle;
  idle.brake_moment_nm = kHoldingBrake_nm * core::FrictionBrakeDirection(w_side);
  hardware_.Write(idle);
  if (lifecycle() == Lifecycle::kEstop) {
    SetLifecycle(Lifecycle::kFault);
    status_changed_ = true;
  }
  // Simulated time has no sender between maneuvers: let it pass at about the wall clock's pace.
  if (o_.sim_clock) std::this_thread::sleep_for(std::chrono::duration<double>(o_.period_s));
}

void BenchServer::LatchHardwareError() {
  if (hardware_.state() != bench::HardwareState::kError || lifecycle() != Lifecycle::kInactive) return;
  SetLifecycle(Lifecycle::kFault);
  status_.trip_reason.Set(hardware_.error());
  status_changed_ = true;
}

// --- Telemetry --------------------------------------------------------------------------------

void BenchServer::Publish(std::int64_t step) {
  if (maneuver_ != nullptr && stepped_) {
    const BenchCore& core = *maneuver_->core;
    const std::int64_t k = core.state().steps - 1;  // the maneuver's period just run
    if (state_.Due(k)) PublishState(core);
    if (torque_.Due(k)) link_.SendTorque(core.state().torque_command_nm / ratio_);  // motor shaft
  }
  if (stats_.Due(step) && loop_ != nullptr) {
    publisher_.Post(rt::MakeLoopStats(telemetry::Microseconds(now_s_), loop_->Stats(), publisher_.dropped()));
  }
  // A lockstep wait returns once per heartbeat period of wall time: a heartbeat each time.
  if (heartbeat_.Due(step) || status_changed_ || static_cast<std::int8_t>(lifecycle()) != status_.lifecycle ||
      (waiting_ && waits_.Due(waits_count_++))) {
    PostStatus();
  }
}

void BenchServer::PublishState(const BenchCore& core) {
  const std::int64_t utime = telemetry::Microseconds(core.snapshot().t_s);
  publisher_.Post(telemetry::ToBenchState(core.snapshot()));
  publisher_.Post(telemetry::ToEnergyState(core.snapshot()));
  publisher_.Post(ControllerStatusMessage(core, utime, machine_limit_nm_));
  publisher_.Post(link_.CanInputsMessage(utime, core.state().watchdog_tripped));
}

void BenchServer::PostStatus(ManeuverLog log) {
  if (maneuver_ != nullptr) {
    const double t = maneuver_->core->snapshot().t_s;
    status_.maneuver_time_s = t;
    status_.progress = maneuver_->duration_s > 0.0 ? std::min(1.0, t / maneuver_->duration_s) : 0.0;
  }
  status_.utime = telemetry::Microseconds(now_s_);
  status_.lifecycle = static_cast<std::int8_t>(lifecycle());
  status_.malformed_frames = link_.malformed();
  status_.overruns = loop_ != nullptr ? loop_->Stats().overruns : 0;
  status_.commands_accepted = accepted_;
  status_.commands_rejected = rejected_;
  status_.commands_malformed = malformed_;
  status_.maneuver_log = log;
  publisher_.Post(status_);
  status_.maneuver_log = ManeuverLog::kKeep;
  status_changed_ = false;
}

}  // namespace velbench::daemon
