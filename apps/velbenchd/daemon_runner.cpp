// SPDX-License-Identifier: Apache-2.0
// velbenchd's run, put together from the library: the bench and vehicle of the configuration
// (daemon/daemon_run.hpp), the hardware, the car's CAN bus (daemon/car_can_link.hpp), the operator's
// commands (daemon/command_listener.hpp), daemon::BenchServer in an RtLoop, the LCM publisher;
// the summary of every maneuver on stdout as it ends.
#include "daemon_runner.hpp"
#include "loop_allocations.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "velbench/app/summary_json.hpp"
#include "velbench/control/controller_registry.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/daemon/bench_server.hpp"
#include "velbench/daemon/car_can_link.hpp"
#include "velbench/daemon/command_listener.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/daemon/maneuver.hpp"
#include "velbench/drive/hardware_url.hpp"
#include "velbench/drive/udp_drive_bench.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/rt/rt_loop.hpp"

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
  return lo;
}

daemon::BenchServerOptions ServerOptions(const DaemonRunOptions& o) {
  const daemon::DaemonConfig& c = o.config;
  return {.sim_clock = o.sim_clock,
          .period_s = c.realtime.period_s,
          .state_rate_hz = c.state_rate_hz,
          .stats_rate_hz = c.stats_rate_hz,
          .torque_command_rate_hz = c.torque_command_rate_hz,
          .heartbeat_rate_hz = c.status_rate_hz,
          .shutdown_after_first_maneuver = o.auto_start};
}

rt::LcmPublisherOptions PublisherOptions(const DaemonRunOptions& o) {
  rt::LcmPublisherOptions po;
  po.url = o.config.lcm_url;
  po.channel_prefix = o.config.channel_prefix;
  po.log_path = o.lcm_log;
  return po;
}

// The logs an I/O error ended early (a full disk, a file-size limit), as JSON.
nlohmann::json IncompleteLogsJson(const rt::LcmPublisherStats& lcm) {
  nlohmann::json j = nlohmann::json::array();
  for (const rt::LogFailure& f : lcm.failed_logs) {
    j.push_back({{"log", "lcm_log"},
                 {"path", f.path},
                 {"records", f.events},
                 {"last_t_s", static_cast<double>(f.last_utime_us) * 1e-6},
                 {"error", f.error}});
  }
  return j;
}

// The drives' link as each maneuver's summary was taken (on the loop thread: UdpDriveBench::stats()
// is the loop thread's), by maneuver index; the main thread reads a maneuver's slot after
// TakeEnded handed it over (at most kEndedCapacity ended and one running: no slot is reused early).
struct DriveSnapshots {
  struct Slot {
    drive::UdpDriveStats stats;
    bench::HardwareState state = bench::HardwareState::kUnconfigured;
    std::array<char, 512> error{};
  };
  const drive::UdpDriveBench* udp = nullptr;  // null: not the UDP backend, no snapshots
  std::array<Slot, daemon::BenchServer::kEndedCapacity + 2> slots{};

  static void Take(void* context, const daemon::Maneuver& m) {  // BenchServer::SummaryHook
    auto& self = *static_cast<DriveSnapshots*>(context);
    Slot& slot = self.slots[static_cast<std::size_t>(m.index) % self.slots.size()];
    slot.stats = self.udp->stats();
    slot.state = self.udp->state();
    std::snprintf(slot.error.data(), slot.error.size(), "%s", self.udp->error().c_str());
  }
  const Slot* Of(const daemon::Maneuver& m) const {
    return udp == nullptr ? nullptr : &slots[static_cast<std::size_t>(m.index) % slots.size()];
  }
};

// One maneuver's summary as JSON (the same fields for a batch run as before the lifecycle).
void PrintJsonSummary(const DaemonRunOptions& o, const daemon::Maneuver& m, const rt::LcmPublisherStats& lcm,
                      const std::vector<std::string>& warnings, const nlohmann::json& drives) {
  const daemon::ManeuverOutcome& out = m.outcome;
  const telemetry::RunSummary& sum = out.summary;
  const auto& L = sum.latency;
  nlohmann::json j = {{"exit_reason", std::string(sum.exit_reason.view())},
                      {"clock", o.sim_clock ? "sim" : "real"},
                      {"duration_s", sum.duration_s},
                      {"steps", sum.steps},
                      {"overruns", out.loop.overruns},  // this maneuver's (and skipped, steps: BenchServer)
                      {"skipped", out.loop.skipped},
                      {"wakeup_us",
                       {{"p50", L.wakeup_p50_us},
                        {"p99", L.wakeup_p99_us},
                        {"p999", L.wakeup_p999_us},
                        {"max", L.wakeup_max_us},
                        {"since", "daemon start"}}},
                      {"compute_us",
                       {{"p50", L.compute_p50_us},
                        {"p99", L.compute_p99_us},
                        {"p999", L.compute_p999_us},
                        {"max", L.compute_max_us},
                        {"since", "daemon start"}}},
                      {"can",
                       {{"frames", out.can_frames},
                        {"malformed", out.can_malformed},
                        {"out_of_range", out.can_out_of_range},
                        {"torque_commands_sent", out.torque_commands_sent},
                        {"watchdog_tripped", out.watchdog_tripped}}},
                      {"lcm", {{"published", lcm.published}, {"dropped", lcm.dropped}, {"errors", lcm.errors}}},
                      {"tracking",
                       {{"speed_rmse_rad_s", {sum.speed_rmse_rad_s[0], sum.speed_rmse_rad_s[1]}},
                        {"drive_moment_rmse_nm", sum.drive_moment_rmse_nm}}},
                      {"energy_j", sum.energy_j},
                      {"distance_m", out.distance_m},
                      {"tripped", out.tripped},
                      {"loop_allocations", LoopAllocations()},
                      {"trip_reason", out.trip_reason},
                      {"warnings", warnings},
                      {"incomplete_logs", IncompleteLogsJson(lcm)}};
  // A server's maneuver is not the whole loop: its periods (a lockstep wait repeats one). Not in
  // a batch run's summary, whose fields stay those of the golden runs (tests/golden/summaries).
  if (!o.auto_start) j["loop_steps"] = out.loop.steps;
  if (!drives.is_null()) j["drives"] = drives;  // the UDP backend's link, counts since the daemon started
  std::printf("%s\n", SummaryJsonText(j).c_str());
  std::fflush(stdout);
}

void PrintHumanSummary(const DaemonRunOptions& o, const daemon::Maneuver& m, const rt::LcmPublisherStats& lcm) {
  const daemon::ManeuverOutcome& out = m.outcome;
  const telemetry::RunSummary& sum = out.summary;
  const auto& L = sum.latency;
  std::printf("velbenchd: maneuver %d (%s, %s): %s after %.3f s (%s clock), %lld steps, %lld overruns\n", m.index,
              m.name.c_str(), control::FindController(m.controller).name, std::string(sum.exit_reason.view()).c_str(),
              sum.duration_s, o.sim_clock ? "simulated" : "real", static_cast<long long>(sum.steps),
              static_cast<long long>(out.loop.overruns));
  if (!o.sim_clock) {
    std::printf(
        "  wake-up latency     p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us (since the daemon started)\n",
        L.wakeup_p50_us, L.wakeup_p99_us, L.wakeup_p999_us, L.wakeup_max_us);
  }
  std::printf(
      "  compute per step    p50 %.2f us, p99 %.2f us, max %.1f us (since the daemon started); %lld heap allocations "
      "in the loop\n",
      L.compute_p50_us, L.compute_p99_us, L.compute_max_us, LoopAllocations());
  std::printf("  CAN                 %lld frames in, %lld malformed, %lld out of range; %lld torque commands out%s\n",
              out.can_frames, out.can_malformed, out.can_out_of_range, out.torque_commands_sent,
              out.watchdog_tripped ? "; WATCHDOG TRIPPED" : "");
  std::printf("  LCM                 %lld messages published, %lld dropped, %lld errors (%s)\n",
              static_cast<long long>(lcm.published), static_cast<long long>(lcm.dropped),
              static_cast<long long>(lcm.errors), o.config.lcm_url.c_str());
  std::printf(
      "  tracking            wheel speed RMSE FL %.4f, FR %.4f rad/s; drive moment RMSE %.3f N·m (motor level)\n",
      sum.speed_rmse_rad_s[0], sum.speed_rmse_rad_s[1], sum.drive_moment_rmse_nm);
  std::printf("  vehicle             %.1f m, energy %.4f kWh, SOC %.4f\n", out.distance_m, sum.energy_j / 3.6e6,
              out.soc);
  if (out.faulted) std::printf("  safe state          %s\n", out.trip_reason);
  if (!m.log_path.empty()) std::printf("  log                 %s\n", m.log_path.c_str());
  for (const rt::LogFailure& f : lcm.failed_logs) {
    std::printf("  LOG INCOMPLETE      %s: %lld complete events, the last at t = %.3f s (%s)\n", f.path.c_str(),
                static_cast<long long>(f.events), static_cast<double>(f.last_utime_us) * 1e-6, f.error.c_str());
  }
  std::fflush(stdout);
}

// The drives' link's counts (since the daemon started) as JSON.
nlohmann::json DriveStatsJson(const DaemonRunOptions& o, const drive::UdpDriveStats& d, bench::HardwareState state,
                              const char* error) {
  return {{"url", o.config.hardware_url},
          {"frames_sent", d.frames_sent},
          {"replies_received", d.replies_received},
          {"keepalives_sent", d.keepalives_sent},
          {"keepalive_replies", d.keepalive_replies},
          {"missed_cycles", d.missed_cycles},
          {"stale_cycles", d.stale_cycles},
          {"max_consecutive_missed", d.max_consecutive_missed},
          {"malformed", d.malformed},
          {"round_trip_us", {{"p50", d.rtt_p50_us}, {"p99", d.rtt_p99_us}, {"max", d.rtt_max_us}}},
          {"state", bench::ToString(state)},
          {"error", error},
          {"counts_since", "daemon start"}};
}

// The drives' link over the run, as JSON (null unless the UDP backend; after the loop has ended).
nlohmann::json DriveStatsJson(const DaemonRunOptions& o, const bench::BenchHardware& hw) {
  const auto* udp = dynamic_cast<const drive::UdpDriveBench*>(&hw);
  if (udp == nullptr) return nullptr;
  return DriveStatsJson(o, udp->stats(), hw.state(), hw.error().c_str());
}

// Prints the summaries of the maneuvers that have ended; true if one of them faulted.
// `drives`: the drives' link (DriveStatsJson) for the JSON summaries of a batch run (after its
// loop), null for none; a server's JSON summaries take the link's counts at each summary from
// `snapshots`.
bool PrintEnded(const DaemonRunOptions& o, daemon::BenchServer& server, const rt::LcmPublisher& publisher,
                const std::vector<std::string>& warnings, const nlohmann::json& drives,
                const DriveSnapshots& snapshots) {
  bool faulted = false;
  for (auto m = server.TakeEnded(); m != nullptr; m = server.TakeEnded()) {
    if (!m->accepted) continue;  // a START the loop rejected: destroyed here, off the loop thread
    faulted = faulted || m->outcome.faulted;
    const rt::LcmPublisherStats lcm = publisher.Stats();
    if (!o.json) {
      PrintHumanSummary(o, *m, lcm);
    } else if (const DriveSnapshots::Slot* d = snapshots.Of(*m); d != nullptr && !o.auto_start) {
      PrintJsonSummary(o, *m, lcm, warnings, DriveStatsJson(o, d->stats, d->state, d->error.data()));
    } else {
      PrintJsonSummary(o, *m, lcm, warnings, drives);
    }
  }
  return faulted;
}

void PrintDriveStats(const nlohmann::json& d) {
  std::printf(
      "velbenchd: drives (%s): %lld frames out, %lld replies, %lld missed cycles (at most %d in a row), "
      "%lld malformed; round trip p50 %lld us, p99 %lld us, max %lld us%s%s\n",
      d["url"].get<std::string>().c_str(), d["frames_sent"].get<long long>(), d["replies_received"].get<long long>(),
      d["missed_cycles"].get<long long>(), d["max_consecutive_missed"].get<int>(), d["malformed"].get<long long>(),
      d["round_trip_us"]["p50"].get<long long>(), d["round_trip_us"]["p99"].get<long long>(),
      d["round_trip_us"]["max"].get<long long>(), d["error"].get<std::string>().empty() ? "" : "; ",
      d["error"].get<std::string>().c_str());
}

// The configured hardware, connected and checked (throws naming the backend's reason).
std::unique_ptr<bench::BenchHardware> OpenHardware(const DaemonRunOptions& o, const daemon::DaemonBench& bench) {
  std::unique_ptr<bench::BenchHardware> hw =
      drive::OpenBenchHardware(o.config.hardware_url, bench.setup.bench, o.sim_clock);
  if (!hw->Configure()) throw std::runtime_error("hardware '" + o.config.hardware_url + "': " + hw->error());
  return hw;
}

}  // namespace

int RunDaemon(const DaemonRunOptions& o) {
  const daemon::DaemonConfig& c = o.config;
  // --- Start-up: everything that can fail fails here, with its reason, before the loop runs.
  const daemon::DaemonBench bench = daemon::LoadDaemonBench(c);
  daemon::CarCanLink link(io::LoadDbc(c.dbc),
                          {.url = c.can_url, .lockstep = o.sim_clock, .idle_timeout_s = o.sim_idle_timeout_s});
  // The loop's CPU is the loop's: every other thread (CAN in and out, LCM, commands, this one) is
  // kept off it by the affinity they inherit from here; the loop thread then pins itself to it.
  if (!o.sim_clock && c.realtime.cpu >= 0 && !rt::KeepOtherThreadsOffCpu(c.realtime.cpu)) {
    std::fprintf(stderr, "velbenchd: warning: cannot keep the I/O threads off CPU %d\n", c.realtime.cpu);
  }
  rt::LcmPublisher publisher(PublisherOptions(o));
  const std::unique_ptr<bench::BenchHardware> hardware = OpenHardware(o, bench);
  const daemon::ManeuverFactory factory(bench, *hardware, c);
  daemon::CommandListener listener({.url = c.lcm_url, .channel_prefix = c.channel_prefix}, &factory, &publisher);
  daemon::BenchServer server(ServerOptions(o), bench, *hardware, link, publisher, &listener, o.stop);
  if (o.auto_start) {
    daemon::StartRequest first;
    first.maneuver = o.maneuver;
    first.duration_s = o.duration_s;
    server.StartNow(factory.Prepare(first));
  } else {
    std::fprintf(stderr, "velbenchd: INACTIVE, waiting for commands on %s (velbench bench start ...)\n",
                 listener.channel().c_str());
  }
  link.Start();
  listener.Start();

  // --- The loop. BenchServer::Step runs on the loop thread without allocating.
  rt::RtLoop loop(LoopOptions(o), [&server](const rt::StepInfo& info) {
    if (info.step == 0) MarkLoopThread();  // from here on every allocation on this thread counts
    return server.Step(info);
  });
  server.set_loop(loop);
  DriveSnapshots snapshots;
  snapshots.udp = dynamic_cast<const drive::UdpDriveBench*>(hardware.get());
  if (snapshots.udp != nullptr) server.set_summary_hook(&DriveSnapshots::Take, &snapshots);
  loop.Start();
  for (const std::string& w : loop.warnings()) std::fprintf(stderr, "velbenchd: warning: %s\n", w.c_str());
  bool faulted = false;
  while (!o.auto_start && loop.running()) {  // a server: each maneuver's summary as it ends
    faulted = PrintEnded(o, server, publisher, loop.warnings(), nullptr, snapshots) || faulted;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  loop.Join();
  listener.Stop();
  link.Stop();
  publisher.Stop();
  const nlohmann::json drives = DriveStatsJson(o, *hardware);
  faulted = PrintEnded(o, server, publisher, loop.warnings(), drives, snapshots) || faulted;
  if (!o.json && !drives.is_null()) PrintDriveStats(drives);
  // A batch run that ended in the safe state exits 4, one whose log an I/O error ended early 7
  // (after the loop ran on to its end). A server that was shut down exits 0 (its maneuvers'
  // summaries named such logs; 7 would make systemd's Restart=on-failure restart it).
  const std::vector<rt::LogFailure> failed = publisher.Stats().failed_logs;
  for (const rt::LogFailure& f : failed) std::fprintf(stderr, "velbenchd: LOG INCOMPLETE: %s\n", f.error.c_str());
  if (!o.auto_start) return core::kExitOk;
  if (faulted) return core::kExitSafetyTrip;
  return failed.empty() ? core::kExitOk : core::kExitLogIncomplete;
}

}  // namespace velbench::app
