// SPDX-License-Identifier: Apache-2.0
#include "daemon_runner.hpp"
#include "loop_allocations.hpp"

#include <sched.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

#include "velbench/core/exit_codes.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/can/can_bus.hpp"
#include "velbench/can/can_receiver.hpp"
#include "velbench/can/can_sender.hpp"
#include "velbench/controller_status_t.hpp"
#include "velbench/daemon/bench_core.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/rt/rt_loop.hpp"
#include "velbench/app/summary_json.hpp"

namespace velbench::app {
namespace {

constexpr double kNever = daemon::CarInputs::kNever;

// The signals the daemon reads, in mailbox order (config/can/vehicle.dbc).
enum Signal { kPedal, kBrakePressure, kTorqueReq, kTorqueAct, kMotorSpeed, kVehicleSpeed, kSignalCount };
const std::vector<can::SignalName> kSignals = {{"VCU_Pedal", "AccelPedalPos"},  {"VCU_Pedal", "BrakePressure"},
                                               {"VCU_Motor", "MotorTorqueReq"}, {"VCU_Motor", "MotorTorqueAct"},
                                               {"VCU_Motor", "MotorSpeed"},     {"VCU_Vehicle", "VehicleSpeed"}};

std::int64_t Micros(double t_s) { return std::llround(t_s * 1e6); }

// Lockstep input: frames wait here until the loop's simulated time reaches their stamp. On a UDP
// bus the stamp is the next SIM_Clock frame's time (the sender sends a tick's frames, then the
// clock); from a log it is the frame's own time. Fixed capacity, no allocation.
class LockstepInput {
 public:
  LockstepInput(can::CanBus& bus, const io::DbcMessage* clock, const io::DbcSignal* clock_time,
                const io::DbcSignal* clock_end, bool from_log, double idle_timeout_s)
      : bus_(bus),
        clock_(clock),
        clock_time_(clock_time),
        clock_end_(clock_end),
        from_log_(from_log),
        idle_timeout_s_(idle_timeout_s) {}

  /// Reads until the sender's time reaches t_s (or the input ends); then hands every frame due
  /// by t_s to `apply(frame, stamp)`. False when the input has ended before t_s.
  template <class Apply>
  bool AdvanceTo(double t_s, Apply&& apply) {
    auto last_frame_wall = std::chrono::steady_clock::now();
    while (sender_time_s_ < t_s && !ended_) {
      std::array<can::TimedFrame, 64> rx;
      const int n = bus_.Receive(rx.data(), static_cast<int>(rx.size()), 0.2);
      if (n == 0) {
        if (bus_.at_end()) ended_ = true;
        const double idle = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame_wall).count();
        if (idle > idle_timeout_s_) {
          ended_ = true;
          idle_ = true;
        }
        continue;
      }
      last_frame_wall = std::chrono::steady_clock::now();
      for (int i = 0; i < n; ++i) Take(rx[static_cast<std::size_t>(i)]);
    }
    while (count_ > 0 && ring_[head_].time_s <= t_s + 1e-9) {
      apply(ring_[head_].frame, ring_[head_].time_s);
      head_ = (head_ + 1) % ring_.size();
      --count_;
    }
    return sender_time_s_ >= t_s || !ended_;
  }
  bool idle_timeout() const { return idle_; }
  bool end_of_maneuver() const { return end_flag_; }
  long long overflowed() const { return overflowed_; }

 private:
  void Take(const can::TimedFrame& f) {
    const bool is_clock = clock_ != nullptr && (f.frame.can_id & CAN_EFF_MASK) == clock_->id;
    if (from_log_) {
      Push(f.frame, f.time_s);
      sender_time_s_ = f.time_s;
      return;
    }
    if (!is_clock) {
      if (unstamped_count_ < unstamped_.size()) {
        unstamped_[unstamped_count_++] = f.frame;
      } else {
        ++overflowed_;
      }
      return;
    }
    const double t = clock_time_->Decode(f.frame.data, f.frame.len) * 1e-6;
    if (!std::isfinite(t)) return;
    for (std::size_t i = 0; i < unstamped_count_; ++i) Push(unstamped_[i], t);
    unstamped_count_ = 0;
    sender_time_s_ = t;
    if (clock_end_ != nullptr && clock_end_->Decode(f.frame.data, f.frame.len) > 0.5) {
      end_flag_ = true;
      ended_ = true;
    }
  }
  void Push(const can_frame& frame, double t) {
    if (count_ == ring_.size()) {
      ++overflowed_;
      return;
    }
    ring_[(head_ + count_) % ring_.size()] = {frame, t};
    ++count_;
  }

  can::CanBus& bus_;
  const io::DbcMessage* clock_;
  const io::DbcSignal* clock_time_;
  const io::DbcSignal* clock_end_;
  bool from_log_;
  double idle_timeout_s_;
  double sender_time_s_ = -1.0;
  bool ended_ = false, idle_ = false, end_flag_ = false;
  std::array<can::TimedFrame, 1024> ring_{};
  std::size_t head_ = 0, count_ = 0;
  std::array<can_frame, 256> unstamped_{};
  std::size_t unstamped_count_ = 0;
  long long overflowed_ = 0;
};

const io::DbcMessage& RequireMessage(const io::DbcDatabase& db, const std::string& name) {
  const io::DbcMessage* m = db.FindMessage(name);
  if (m == nullptr) throw std::runtime_error(db.source + ": the daemon needs message " + name);
  return *m;
}
const io::DbcSignal& RequireSignal(const io::DbcDatabase& db, const io::DbcMessage& m, const std::string& name) {
  const io::DbcSignal* s = m.FindSignal(name);
  if (s == nullptr) throw std::runtime_error(db.source + ": message " + m.name + " has no signal " + name);
  return *s;
}

std::int8_t ControllerCode(control::AxleControllerKind k) {
  switch (k) {
    case control::AxleControllerKind::kPi:
      return velbench::controller_status_t::PI;
    case control::AxleControllerKind::kLq:
      return velbench::controller_status_t::LQ;
    case control::AxleControllerKind::kLqi:
      return velbench::controller_status_t::LQI;
    case control::AxleControllerKind::kLqiStar:
      return velbench::controller_status_t::LQI_STAR;
  }
  return 0;
}

}  // namespace

int RunDaemon(const DaemonRunOptions& o) {
  const daemon::DaemonConfig& c = o.config;
  // --- Start-up: everything that can fail fails here, with its reason, before the loop runs.
  const auto setup = loop::BenchSetup::FromConfig(loop::LoadBenchConfig(c.bench_config));
  if (std::abs(setup.step_s - c.realtime.period_s) > 1e-12) {
    throw std::runtime_error(c.source_file + ": realtime.period_s (" + std::to_string(c.realtime.period_s) +
                             ") differs from the bench's step_s (" + std::to_string(setup.step_s) + ")");
  }
  const vehicle::VehicleParams vehicle = vehicle::LoadVehicle(c.vehicle);
  const double ratio = vehicle.driveline.total_ratio();
  const io::DbcDatabase dbc = io::LoadDbc(c.dbc);
  can::SignalMailbox mailbox(dbc, kSignals);
  const io::DbcMessage& torque_msg = RequireMessage(dbc, "BENCH_TorqueCmd");
  const io::DbcSignal& torque_sig = RequireSignal(dbc, torque_msg, "DriveTorqueCmd");
  const io::DbcSignal* counter_sig = torque_msg.FindSignal("Counter");
  const io::DbcMessage* clock_msg = dbc.FindMessage("SIM_Clock");
  const io::DbcSignal* clock_time = clock_msg != nullptr ? clock_msg->FindSignal("SimTimeUs") : nullptr;
  const io::DbcSignal* clock_end = clock_msg != nullptr ? clock_msg->FindSignal("EndOfManeuver") : nullptr;
  const bool log_bus = c.can_url.rfind("log:", 0) == 0;
  if (o.sim_clock && !log_bus && clock_time == nullptr) {
    throw std::runtime_error(c.dbc + ": --clock sim on a live bus needs the SIM_Clock message with SimTimeUs");
  }
  std::unique_ptr<can::CanBus> bus = can::OpenCanBus(c.can_url);
  // The loop's CPU is the loop's: every other thread (CAN in and out, LCM, this one) is kept off it
  // by the affinity they inherit from here; the loop thread then pins itself to it.
  if (!o.sim_clock && c.realtime.cpu >= 0) {
    cpu_set_t others;
    CPU_ZERO(&others);
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    for (int i = 0; i < n; ++i) {
      if (i != c.realtime.cpu) CPU_SET(i, &others);
    }
    if (CPU_COUNT(&others) > 0 && sched_setaffinity(0, sizeof others, &others) != 0) {
      std::fprintf(stderr, "velbenchd: warning: cannot keep the I/O threads off CPU %d\n", c.realtime.cpu);
    }
  }
  rt::LcmPublisherOptions po;
  po.url = c.lcm_url;
  po.channel_prefix = c.channel_prefix;
  po.log_path = o.lcm_log;
  rt::LcmPublisher publisher(po);

  daemon::BenchCore core(
      setup, vehicle,
      {.controller = c.controller, .vehicle_step_s = c.vehicle_step_s, .input_timeout_s = c.input_timeout_s});
  const double h = c.realtime.period_s;
  auto every = [h](double hz) { return std::max<long long>(1, std::llround(1.0 / (hz * h))); };
  const long long state_every = every(c.state_rate_hz), stats_every = every(c.stats_rate_hz);
  const long long torque_every = every(c.torque_command_rate_hz);
  const long long max_steps = o.duration_s > 0.0 ? std::llround(o.duration_s / h) : 0;

  std::optional<can::CanReceiver> receiver;
  can::CanSender sender(*bus);
  std::optional<LockstepInput> lockstep;
  if (o.sim_clock) {
    lockstep.emplace(*bus, clock_msg, clock_time, clock_end, log_bus, o.sim_idle_timeout_s);
  } else {
    receiver.emplace(*bus);
  }

  rt::RtLoopOptions lo;
  lo.period_s = h;
  lo.priority = o.sim_clock ? 0 : c.realtime.priority;
  lo.cpu = o.sim_clock ? -1 : c.realtime.cpu;
  lo.lock_memory = c.realtime.lock_memory;
  lo.overrun = c.realtime.catch_up ? rt::RtLoopOptions::Overrun::kCatchUp : rt::RtLoopOptions::Overrun::kSkip;
  lo.max_catch_up = c.realtime.max_catch_up;
  lo.clock = o.sim_clock ? rt::RtLoopOptions::Clock::kSimulated : rt::RtLoopOptions::Clock::kRealTime;
  lo.max_steps = max_steps;

  // --- The loop. Everything below runs on the loop thread without allocating.
  const double t0_mono = can::MonotonicSeconds();
  long long frames = 0, torque_sent = 0, posted_dropped_at_start = 0;
  std::uint8_t counter = 0;
  const char* end_reason = "duration reached";  // no std::string in the loop: it could allocate
  bool input_ended = false;
  rt::RtLoop* loop_ptr = nullptr;
  can_frame torque_frame{};
  torque_frame.can_id = torque_msg.id | (torque_msg.extended ? CAN_EFF_FLAG : 0u);
  torque_frame.len = static_cast<std::uint8_t>(torque_msg.dlc);

  auto step = [&](const rt::StepInfo& info) -> bool {
    if (info.step == 0) MarkLoopThread();  // from here on every allocation on this thread counts
    // Inputs: in lockstep the frames due by this step, in real time what arrived.
    double now = 0.0;
    auto apply = [&](const can_frame& f, double stamp) {
      mailbox.Update(f, stamp);
      ++frames;
    };
    if (lockstep) {
      now = info.t_s;
      if (!lockstep->AdvanceTo(info.t_s, apply)) {
        input_ended = true;
        end_reason = lockstep->end_of_maneuver() ? "end of maneuver (SIM_Clock)"
                     : lockstep->idle_timeout()  ? "CAN input ended (no frames)"
                                                 : "end of the CAN log";
        if (!core.stop_requested()) core.RequestSafeStop();
      }
    } else {
      now = can::MonotonicSeconds() - t0_mono;
      std::array<can::TimedFrame, 64> rx;
      for (int n = receiver->Drain(rx.data(), 64); n > 0; n = receiver->Drain(rx.data(), 64)) {
        for (int i = 0; i < n; ++i)
          apply(rx[static_cast<std::size_t>(i)].frame, rx[static_cast<std::size_t>(i)].time_s - t0_mono);
      }
    }
    auto age = [&](int s) {
      return mailbox[static_cast<std::size_t>(s)].valid || mailbox[static_cast<std::size_t>(s)].clamped
                 ? now - mailbox[static_cast<std::size_t>(s)].time_s
                 : kNever;
    };
    daemon::CarInputs in;
    in.accel_pedal_pct = mailbox[kPedal].value;
    in.brake_pressure_bar = mailbox[kBrakePressure].value;
    in.motor_torque_req_nm = mailbox[kTorqueReq].value;
    in.pedal_age_s = age(kPedal);
    in.brake_age_s = age(kBrakePressure);
    in.torque_req_age_s = age(kTorqueReq);
    if (o.stop != nullptr && o.stop->requested() && !core.stop_requested()) {
      end_reason = "stopped (signal)";
      core.RequestSafeStop();
    }
    core.Step(in);
    const daemon::BenchCoreState& s = core.state();
    const std::int64_t utime = Micros(s.t_s);

    if (info.step % state_every == 0) {
      telemetry::BenchState b;
      b.utime = utime;
      b.step = s.step;
      b.omega_ref_rad_s = s.omega_ref_rad_s;
      b.omega_hub_rad_s = s.omega_hub_rad_s;
      b.omega_machine_rad_s = s.omega_machine_rad_s;
      b.machine_moment_nm = s.machine_moment_nm;
      b.hub_moment_nm = s.hub_moment_nm;
      b.drive_moment_ref_nm = s.drive_moment_ref_nm;
      b.drive_moment_nm = s.drive_moment_nm;
      b.brake_moment_nm = s.brake_moment_nm;
      b.vehicle_speed_m_s = s.vehicle_speed_m_s;
      b.pedal = s.pedal;
      publisher.Post(b);
      telemetry::EnergyState e;
      e.utime = utime;
      e.soc = s.soc;
      e.battery_voltage_v = s.battery_voltage_v;
      e.battery_current_a = s.battery_current_a;
      e.battery_power_w = s.battery_power_w;
      e.energy_j = s.energy_j;
      e.mech_power_w = s.mech_power_w;
      e.distance_m = s.distance_m;
      publisher.Post(e);
      telemetry::ControllerStatus cs;
      cs.utime = utime;
      cs.controller = ControllerCode(core.controller().kind());
      for (int i = 0; i < 2; ++i) {
        cs.integrator_state[static_cast<std::size_t>(i)] = core.controller().speed_controller(i).integrator_state();
        cs.observer_speed_rad_s[static_cast<std::size_t>(i)] =
            core.controller().speed_controller(i).observed_machine_speed_rad_s();
        cs.saturated[static_cast<std::size_t>(i)] =
            std::abs(s.machine_moment_nm[static_cast<std::size_t>(i)]) >= setup.limits.machine_moment_nm;
      }
      cs.moment_integral_nms = core.controller().moment_integral_nms();
      cs.tripped = s.tripped;
      cs.trip_reason.Set(s.watchdog_tripped ? "CAN watchdog" : bench::ToString(s.trip_reason));
      publisher.Post(cs);
      telemetry::CanInputs ci;
      ci.utime = utime;
      ci.accel_pedal_pct = mailbox[kPedal].value;
      ci.brake_pressure_bar = mailbox[kBrakePressure].value;
      ci.motor_torque_req_nm = mailbox[kTorqueReq].value;
      ci.motor_torque_act_nm = mailbox[kTorqueAct].value;
      ci.motor_speed_rpm = mailbox[kMotorSpeed].value;
      ci.vehicle_speed_kmh = mailbox[kVehicleSpeed].value;
      for (int i = 0; i < kSignalCount; ++i) ci.age_s[static_cast<std::size_t>(i)] = age(i);
      ci.frames = frames;
      ci.malformed = mailbox.malformed() + bus->malformed();
      ci.out_of_range = mailbox.out_of_range() + mailbox.nan_count();
      ci.watchdog_tripped = s.watchdog_tripped;
      publisher.Post(ci);
    }
    if (info.step % stats_every == 0 && loop_ptr != nullptr) {
      publisher.Post(rt::MakeLoopStats(utime, loop_ptr->Stats(), publisher.dropped() - posted_dropped_at_start));
    }
    if (info.step % torque_every == 0) {
      torque_sig.Encode(s.torque_command_nm / ratio, torque_frame.data);  // at the motor shaft (DBC)
      if (counter_sig != nullptr) counter_sig->Encode(counter, torque_frame.data);
      counter = static_cast<std::uint8_t>((counter + 1) & 0x0F);
      sender.Post(torque_frame);  // the send system call runs on the sender thread
      ++torque_sent;
    }
    // A stop (signal, end of input) ends the run once the machines have ramped down.
    return !(core.stop_requested() && core.ramped_down());
  };

  rt::RtLoop loop(lo, step);
  loop_ptr = &loop;
  {
    telemetry::BenchStatus st;
    st.state = velbench::bench_status_t::RUNNING;
    publisher.Post(st);
  }
  loop.Start();
  for (const std::string& w : loop.warnings()) std::fprintf(stderr, "velbenchd: warning: %s\n", w.c_str());
  loop.Join();
  if (receiver) receiver->Stop();
  sender.Stop();

  // --- Summary.
  const daemon::BenchCoreState& s = core.state();
  const rt::LoopStatistics stats = loop.Stats();
  if (loop.exit_reason() == rt::ExitReason::kMaxSteps) end_reason = "duration reached";
  const bool tripped_by_fault = core.faulted();
  telemetry::RunSummary sum;
  sum.utime = Micros(s.t_s);
  sum.duration_s = s.t_s;
  sum.steps = stats.steps;
  sum.overruns = stats.overruns;
  sum.exit_reason.Set(tripped_by_fault ? (s.watchdog_tripped ? "safe state: CAN watchdog" : "safe state: safety trip")
                                       : end_reason);
  sum.energy_j = s.energy_j;
  sum.speed_rmse_rad_s = {core.SpeedRmse(0), core.SpeedRmse(1)};
  sum.drive_moment_rmse_nm = core.MomentRmse();
  sum.latency = rt::ToLatencies(stats);
  sum.lcm_dropped = publisher.dropped();
  publisher.Post(sum);
  telemetry::BenchStatus st;
  st.utime = sum.utime;
  st.state = tripped_by_fault ? velbench::bench_status_t::TRIPPED
             : core.stop_requested() && !input_ended && std::string(end_reason) != "duration reached"
                 ? velbench::bench_status_t::STOPPED
                 : velbench::bench_status_t::FINISHED;
  st.message.Set(sum.exit_reason.view());
  st.malformed_frames = mailbox.malformed() + bus->malformed();
  st.overruns = stats.overruns;
  publisher.Post(st);
  publisher.Stop();
  const rt::LcmPublisherStats ps = publisher.Stats();

  const auto& L = sum.latency;
  if (o.json) {
    nlohmann::json j = {
        {"exit_reason", std::string(sum.exit_reason.view())},
        {"clock", o.sim_clock ? "sim" : "real"},
        {"duration_s", s.t_s},
        {"steps", stats.steps},
        {"overruns", stats.overruns},
        {"skipped", stats.skipped},
        {"wakeup_us",
         {{"p50", L.wakeup_p50_us}, {"p99", L.wakeup_p99_us}, {"p999", L.wakeup_p999_us}, {"max", L.wakeup_max_us}}},
        {"compute_us",
         {{"p50", L.compute_p50_us},
          {"p99", L.compute_p99_us},
          {"p999", L.compute_p999_us},
          {"max", L.compute_max_us}}},
        {"can",
         {{"frames", frames},
          {"malformed", mailbox.malformed() + bus->malformed()},
          {"out_of_range", mailbox.out_of_range() + mailbox.nan_count()},
          {"torque_commands_sent", torque_sent},
          {"watchdog_tripped", s.watchdog_tripped}}},
        {"lcm", {{"published", ps.published}, {"dropped", ps.dropped}, {"errors", ps.errors}}},
        {"tracking",
         {{"speed_rmse_rad_s", {sum.speed_rmse_rad_s[0], sum.speed_rmse_rad_s[1]}},
          {"drive_moment_rmse_nm", sum.drive_moment_rmse_nm}}},
        {"energy_j", s.energy_j},
        {"distance_m", s.distance_m},
        {"tripped", s.tripped},
        {"loop_allocations", LoopAllocations()},
        {"trip_reason", s.watchdog_tripped ? "CAN watchdog" : bench::ToString(s.trip_reason)},
        {"warnings", loop.warnings()}};
    std::printf("%s\n", SummaryJsonText(j).c_str());
  } else {
    std::printf("velbenchd: %s after %.3f s (%s clock), %lld steps, %lld overruns\n",
                std::string(sum.exit_reason.view()).c_str(), s.t_s, o.sim_clock ? "simulated" : "real",
                static_cast<long long>(stats.steps), static_cast<long long>(stats.overruns));
    if (!o.sim_clock) {
      std::printf("  wake-up latency     p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n", L.wakeup_p50_us,
                  L.wakeup_p99_us, L.wakeup_p999_us, L.wakeup_max_us);
    }
    std::printf("  compute per step    p50 %.2f us, p99 %.2f us, max %.1f us; %lld heap allocations in the loop\n",
                L.compute_p50_us, L.compute_p99_us, L.compute_max_us, LoopAllocations());
    std::printf("  CAN                 %lld frames in, %lld malformed, %lld out of range; %lld torque commands out%s\n",
                frames, mailbox.malformed() + bus->malformed(), mailbox.out_of_range() + mailbox.nan_count(),
                torque_sent, s.watchdog_tripped ? "; WATCHDOG TRIPPED" : "");
    std::printf("  LCM                 %lld messages published, %lld dropped, %lld errors (%s)\n",
                static_cast<long long>(ps.published), static_cast<long long>(ps.dropped),
                static_cast<long long>(ps.errors), c.lcm_url.c_str());
    std::printf(
        "  tracking            wheel speed RMSE FL %.4f, FR %.4f rad/s; drive moment RMSE %.3f N·m (motor level)\n",
        sum.speed_rmse_rad_s[0], sum.speed_rmse_rad_s[1], sum.drive_moment_rmse_nm);
    std::printf("  vehicle             %.1f m, energy %.4f kWh, SOC %.4f\n", s.distance_m, s.energy_j / 3.6e6, s.soc);
    if (s.tripped)
      std::printf("  safe state          %s\n", s.watchdog_tripped ? "CAN watchdog" : bench::ToString(s.trip_reason));
  }
  return tripped_by_fault ? core::kExitSafetyTrip : core::kExitOk;  // a requested stop ramps down too, but is no fault
}

}  // namespace velbench::app
