// SPDX-License-Identifier: Apache-2.0
// velbenchd's run, put together from the library: the bench and vehicle of the configuration
// (daemon/daemon_run.hpp), the car's CAN bus (daemon/car_can_link.hpp), BenchCore in an RtLoop,
// the LCM publisher; then the run's summary on LCM and stdout.
#include "daemon_runner.hpp"
#include "loop_allocations.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "velbench/app/summary_json.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/daemon/bench_core.hpp"
#include "velbench/daemon/car_can_link.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/rt/rt_loop.hpp"
#include "velbench/telemetry/snapshot_messages.hpp"

namespace velbench::app {
namespace {

rt::RtLoopOptions LoopOptions(const DaemonRunOptions& o) {
  const daemon::DaemonConfig& c = o.config;
  rt::RtLoopOptions lo;
  lo.period_s = c.realtime.period_s;
  lo.priority = o.sim_clock ? 0 : c.realtime.priority;
  lo.cpu = o.sim_clock ? -1 : c.realtime.cpu;
  lo.lock_memory = c.realtime.lock_memory;
  lo.overrun = c.realtime.catch_up ? rt::RtLoopOptions::Overrun::kCatchUp : rt::RtLoopOptions::Overrun::kSkip;
  lo.max_catch_up = c.realtime.max_catch_up;
  lo.clock = o.sim_clock ? rt::RtLoopOptions::Clock::kSimulated : rt::RtLoopOptions::Clock::kRealTime;
  lo.max_steps = o.duration_s > 0.0 ? std::llround(o.duration_s / c.realtime.period_s) : 0;
  return lo;
}

// One period of the daemon, on the loop thread, without allocating: the car's frames in,
// BenchCore, the telemetry at its rates, the torque command to the car.
class DaemonStep {
 public:
  DaemonStep(const DaemonRunOptions& o, daemon::BenchCore& core, daemon::CarCanLink& link, rt::LcmPublisher& publisher,
             const daemon::DaemonBench& bench)
      : o_(o),
        core_(core),
        link_(link),
        publisher_(publisher),
        ratio_(bench.vehicle.driveline.total_ratio()),
        machine_limit_nm_(bench.setup.limits.machine_moment_nm) {
    const double h = o.config.realtime.period_s;
    auto every = [h](double hz) { return std::max<long long>(1, std::llround(1.0 / (hz * h))); };
    state_every_ = every(o.config.state_rate_hz);
    stats_every_ = every(o.config.stats_rate_hz);
    torque_every_ = every(o.config.torque_command_rate_hz);
  }

  bool operator()(const rt::StepInfo& info) {
    if (info.step == 0) MarkLoopThread();  // from here on every allocation on this thread counts
    if (!link_.Receive(info.t_s)) {
      input_ended_ = true;
      end_reason_ = link_.input_end_reason();
      if (!core_.stop_requested()) core_.RequestSafeStop();
    }
    const daemon::CarInputs in = link_.Inputs();
    if (o_.stop != nullptr && o_.stop->requested() && !core_.stop_requested()) {
      end_reason_ = "stopped (signal)";
      core_.RequestSafeStop();
    }
    core_.Step(in);
    Publish(info.step);
    if (info.step % torque_every_ == 0) link_.SendTorque(core_.state().torque_command_nm / ratio_);  // motor shaft
    // A stop (signal, end of input) ends the run once the machines have ramped down.
    return !(core_.stop_requested() && core_.ramped_down());
  }

  void set_loop(const rt::RtLoop& loop) { loop_ = &loop; }
  const char* end_reason() const { return end_reason_; }
  void set_end_reason(const char* reason) { end_reason_ = reason; }
  bool input_ended() const { return input_ended_; }

 private:
  void Publish(std::int64_t step) {
    const std::int64_t utime = telemetry::Microseconds(core_.snapshot().t_s);
    if (step % state_every_ == 0) {
      publisher_.Post(telemetry::ToBenchState(core_.snapshot()));
      publisher_.Post(telemetry::ToEnergyState(core_.snapshot()));
      publisher_.Post(daemon::ControllerStatusMessage(core_, utime, machine_limit_nm_));
      publisher_.Post(link_.CanInputsMessage(utime, core_.state().watchdog_tripped));
    }
    if (step % stats_every_ == 0 && loop_ != nullptr) {
      publisher_.Post(rt::MakeLoopStats(utime, loop_->Stats(), publisher_.dropped()));
    }
  }

  const DaemonRunOptions& o_;
  daemon::BenchCore& core_;
  daemon::CarCanLink& link_;
  rt::LcmPublisher& publisher_;
  double ratio_, machine_limit_nm_;
  long long state_every_ = 1, stats_every_ = 1, torque_every_ = 1;
  const rt::RtLoop* loop_ = nullptr;
  const char* end_reason_ = "duration reached";  // no std::string in the loop: it could allocate
  bool input_ended_ = false;
};

// What the summary reports, gathered after the loop.
struct RunOutcome {
  telemetry::RunSummary summary;
  rt::LoopStatistics stats;
  rt::LcmPublisherStats lcm;
  bool faulted = false;
};

// The run summary and the final bench status on LCM; stops the publisher.
RunOutcome PublishSummary(const daemon::BenchCore& core, const daemon::CarCanLink& link, const DaemonStep& step,
                          const rt::RtLoop& loop, rt::LcmPublisher& publisher) {
  RunOutcome out;
  out.stats = loop.Stats();
  out.faulted = core.faulted();
  telemetry::RunSummary& sum = out.summary;
  sum.utime = telemetry::Microseconds(core.snapshot().t_s);
  sum.duration_s = core.snapshot().t_s;
  sum.steps = out.stats.steps;
  sum.overruns = out.stats.overruns;
  sum.exit_reason.Set(daemon::ExitReasonText(core, step.end_reason()));
  sum.energy_j = core.snapshot().energy_j;
  sum.speed_rmse_rad_s = {core.SpeedRmse(0), core.SpeedRmse(1)};
  sum.drive_moment_rmse_nm = core.MomentRmse();
  sum.latency = rt::ToLatencies(out.stats);
  sum.lcm_dropped = publisher.dropped();
  publisher.Post(sum);
  telemetry::BenchStatus st;
  st.utime = sum.utime;
  st.state = out.faulted ? velbench::bench_status_t::TRIPPED
             : core.stop_requested() && !step.input_ended() && std::string(step.end_reason()) != "duration reached"
                 ? velbench::bench_status_t::STOPPED
                 : velbench::bench_status_t::FINISHED;
  st.message.Set(sum.exit_reason.view());
  st.malformed_frames = link.malformed();
  st.overruns = out.stats.overruns;
  publisher.Post(st);
  publisher.Stop();
  out.lcm = publisher.Stats();
  return out;
}

void PrintJsonSummary(const DaemonRunOptions& o, const daemon::BenchCore& core, const daemon::CarCanLink& link,
                      const RunOutcome& out, const std::vector<std::string>& warnings) {
  const telemetry::RunSummary& sum = out.summary;
  const auto& L = sum.latency;
  const nlohmann::json j = {
      {"exit_reason", std::string(sum.exit_reason.view())},
      {"clock", o.sim_clock ? "sim" : "real"},
      {"duration_s", core.snapshot().t_s},
      {"steps", out.stats.steps},
      {"overruns", out.stats.overruns},
      {"skipped", out.stats.skipped},
      {"wakeup_us",
       {{"p50", L.wakeup_p50_us}, {"p99", L.wakeup_p99_us}, {"p999", L.wakeup_p999_us}, {"max", L.wakeup_max_us}}},
      {"compute_us",
       {{"p50", L.compute_p50_us}, {"p99", L.compute_p99_us}, {"p999", L.compute_p999_us}, {"max", L.compute_max_us}}},
      {"can",
       {{"frames", link.frames()},
        {"malformed", link.malformed()},
        {"out_of_range", link.out_of_range()},
        {"torque_commands_sent", link.torque_commands_sent()},
        {"watchdog_tripped", core.state().watchdog_tripped}}},
      {"lcm", {{"published", out.lcm.published}, {"dropped", out.lcm.dropped}, {"errors", out.lcm.errors}}},
      {"tracking",
       {{"speed_rmse_rad_s", {sum.speed_rmse_rad_s[0], sum.speed_rmse_rad_s[1]}},
        {"drive_moment_rmse_nm", sum.drive_moment_rmse_nm}}},
      {"energy_j", core.snapshot().energy_j},
      {"distance_m", core.state().distance_m},
      {"tripped", core.snapshot().tripped},
      {"loop_allocations", LoopAllocations()},
      {"trip_reason", daemon::TripReasonText(core)},
      {"warnings", warnings}};
  std::printf("%s\n", SummaryJsonText(j).c_str());
}

void PrintHumanSummary(const DaemonRunOptions& o, const daemon::BenchCore& core, const daemon::CarCanLink& link,
                       const RunOutcome& out) {
  const telemetry::RunSummary& sum = out.summary;
  const auto& L = sum.latency;
  const loop::BenchSnapshot& s = core.snapshot();
  std::printf("velbenchd: %s after %.3f s (%s clock), %lld steps, %lld overruns\n",
              std::string(sum.exit_reason.view()).c_str(), s.t_s, o.sim_clock ? "simulated" : "real",
              static_cast<long long>(out.stats.steps), static_cast<long long>(out.stats.overruns));
  if (!o.sim_clock) {
    std::printf("  wake-up latency     p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n", L.wakeup_p50_us,
                L.wakeup_p99_us, L.wakeup_p999_us, L.wakeup_max_us);
  }
  std::printf("  compute per step    p50 %.2f us, p99 %.2f us, max %.1f us; %lld heap allocations in the loop\n",
              L.compute_p50_us, L.compute_p99_us, L.compute_max_us, LoopAllocations());
  std::printf("  CAN                 %lld frames in, %lld malformed, %lld out of range; %lld torque commands out%s\n",
              link.frames(), link.malformed(), link.out_of_range(), link.torque_commands_sent(),
              core.state().watchdog_tripped ? "; WATCHDOG TRIPPED" : "");
  std::printf("  LCM                 %lld messages published, %lld dropped, %lld errors (%s)\n",
              static_cast<long long>(out.lcm.published), static_cast<long long>(out.lcm.dropped),
              static_cast<long long>(out.lcm.errors), o.config.lcm_url.c_str());
  std::printf(
      "  tracking            wheel speed RMSE FL %.4f, FR %.4f rad/s; drive moment RMSE %.3f N·m (motor level)\n",
      sum.speed_rmse_rad_s[0], sum.speed_rmse_rad_s[1], sum.drive_moment_rmse_nm);
  std::printf("  vehicle             %.1f m, energy %.4f kWh, SOC %.4f\n", core.state().distance_m, s.energy_j / 3.6e6,
              s.soc);
  if (s.tripped) std::printf("  safe state          %s\n", daemon::TripReasonText(core));
}

rt::LcmPublisherOptions PublisherOptions(const DaemonRunOptions& o) {
  rt::LcmPublisherOptions po;
  po.url = o.config.lcm_url;
  po.channel_prefix = o.config.channel_prefix;
  po.log_path = o.lcm_log;
  return po;
}

}  // namespace

int RunDaemon(const DaemonRunOptions& o) {
  const daemon::DaemonConfig& c = o.config;
  // --- Start-up: everything that can fail fails here, with its reason, before the loop runs.
  const daemon::DaemonBench bench = daemon::LoadDaemonBench(c);
  daemon::CarCanLink link(io::LoadDbc(c.dbc),
                          {.url = c.can_url, .lockstep = o.sim_clock, .idle_timeout_s = o.sim_idle_timeout_s});
  // The loop's CPU is the loop's: every other thread (CAN in and out, LCM, this one) is kept off it
  // by the affinity they inherit from here; the loop thread then pins itself to it.
  if (!o.sim_clock && c.realtime.cpu >= 0 && !rt::KeepOtherThreadsOffCpu(c.realtime.cpu)) {
    std::fprintf(stderr, "velbenchd: warning: cannot keep the I/O threads off CPU %d\n", c.realtime.cpu);
  }
  rt::LcmPublisher publisher(PublisherOptions(o));
  daemon::BenchCore core(
      bench.setup, bench.vehicle,
      {.controller = c.controller, .vehicle_step_s = c.vehicle_step_s, .input_timeout_s = c.input_timeout_s});
  link.Start();

  // --- The loop. DaemonStep runs on the loop thread without allocating.
  DaemonStep step(o, core, link, publisher, bench);
  rt::RtLoop loop(LoopOptions(o), [&step](const rt::StepInfo& info) { return step(info); });
  step.set_loop(loop);
  {
    telemetry::BenchStatus st;
    st.state = velbench::bench_status_t::RUNNING;
    publisher.Post(st);
  }
  loop.Start();
  for (const std::string& w : loop.warnings()) std::fprintf(stderr, "velbenchd: warning: %s\n", w.c_str());
  loop.Join();
  link.Stop();

  // --- Summary.
  if (loop.exit_reason() == rt::ExitReason::kMaxSteps) step.set_end_reason("duration reached");
  const RunOutcome out = PublishSummary(core, link, step, loop, publisher);
  if (o.json) {
    PrintJsonSummary(o, core, link, out, loop.warnings());
  } else {
    PrintHumanSummary(o, core, link, out);
  }
  return out.faulted ? core::kExitSafetyTrip : core::kExitOk;  // a requested stop ramps down too, but is no fault
}

}  // namespace velbench::app
