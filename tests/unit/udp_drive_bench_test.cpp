// SPDX-License-Identifier: Apache-2.0
// drive::UdpDriveBench against drive::DriveSimServer over loopback (test-unique, kernel-chosen
// ports; every wait bounded): in lockstep with delay 0 the closed loop is bit for bit the loop over
// the in-process bench, with delay 1 it is that loop with a one-period-old measurement; missed
// cycles and a drive's fault trip the loop; the simulator's watchdog goes torque-free and latches;
// a drive that does not answer fails Configure with its address; malformed datagrams are counted;
// KeepAlive between periods feeds the watchdog without stepping the drives and changes no bit of
// the run; the URL factory. The measured round trip is printed (a figure for docs/drive-protocol.md).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

// Counting operator new (tests/unit/counting_new.hpp): Read/Write and Serve must not allocate.
#include "counting_new.hpp"
#include "velbench/core/monotonic_clock.hpp"
#include "velbench/bench/simulated_bench.hpp"
#include "velbench/drive/drive_sim_server.hpp"
#include "velbench/drive/hardware_url.hpp"
#include "velbench/drive/udp_drive_bench.hpp"
#include "velbench/io/udp_socket.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_loop.hpp"
#include "velbench/loop/bench_setup.hpp"

namespace velbench::drive {
namespace {

using loop::BenchSnapshot;
using loop::LoopReferences;

// A loopback port free a moment ago (the sockets are held together so that the ports differ).
std::pair<int, int> FreePorts() {
  int fd[2];
  int port[2];
  for (int i = 0; i < 2; ++i) {
    fd[i] = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd[i], reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ::getsockname(fd[i], reinterpret_cast<sockaddr*>(&a), &len);
    port[i] = ntohs(a.sin_port);
  }
  ::close(fd[0]);
  ::close(fd[1]);
  return {port[0], port[1]};
}

std::string Loopback(int port) { return "127.0.0.1:" + std::to_string(port); }

const loop::BenchSetup& TestSetup() {
  static const loop::BenchSetup setup =
      loop::BenchSetup::FromConfig(loop::LoadBenchConfig(loop::DefaultBenchConfigPath()));
  return setup;
}

// Speed, moment and brake references that keep every part of the loop moving.
LoopReferences Refs(long long k) {
  const double t = static_cast<double>(k) * 1e-4, w = 2.0 * std::numbers::pi * 3.0;
  LoopReferences r;
  const double omega = 20.0 + 15.0 * std::sin(w * t) + (k > 1000 ? 5.0 : 0.0);
  r.omega_ref_rad_s = {omega, 0.97 * omega};
  r.omega_ref_slope_rad_s2 = 15.0 * w * std::cos(w * t);
  r.drive_moment_ref_nm = 200.0 * std::sin(2.0 * std::numbers::pi * 5.0 * t) + (k > 1500 ? 300.0 : 0.0);
  r.brake_moment_nm = k % 700 > 500 ? 150.0 : 0.0;
  r.vehicle_speed_m_s = 0.3 * omega;
  return r;
}

// The first field in which two snapshots differ (exactly), or empty.
std::string Diff(const BenchSnapshot& a, const BenchSnapshot& b) {
  if (a.step != b.step || a.t_s != b.t_s) return "step/t";
  for (std::size_t s = 0; s < 2; ++s) {
    const bench::SideMeasurement &x = a.measured.side[s], &y = b.measured.side[s];
    const std::string side = s == 0 ? " left" : " right";
    if (x.encoder_speed_rad_s != y.encoder_speed_rad_s) return "encoder speed" + side;
    if (x.machine_speed_rad_s != y.machine_speed_rad_s) return "machine speed" + side;
    if (x.hub_speed_rad_s != y.hub_speed_rad_s) return "hub speed" + side;
    if (x.side_shaft_speed_rad_s != y.side_shaft_speed_rad_s) return "side-shaft speed" + side;
    if (x.hub_moment_nm != y.hub_moment_nm) return "hub moment" + side;
    if (x.machine_moment_nm != y.machine_moment_nm) return "machine moment" + side;
    if (x.drive_ready != y.drive_ready || x.drive_fault != y.drive_fault) return "drive ready/fault" + side;
    if (a.command.machine_moment_nm[s] != b.command.machine_moment_nm[s]) return "command machine moment" + side;
  }
  if (a.command.drive_moment_nm != b.command.drive_moment_nm) return "command drive moment";
  if (a.hub_moment_sum_nm != b.hub_moment_sum_nm || a.hub_moment_ref_nm != b.hub_moment_ref_nm) return "hub moment";
  if (a.brake_moment_nm != b.brake_moment_nm) return "brake";
  if (a.mech_power_w != b.mech_power_w) return "mech power";
  if (a.tripped != b.tripped || a.trip_reason != b.trip_reason) return "trip";
  return {};
}

// The drive simulator in a thread: stops answering after `answer_cycles` cyclic frames (-1:
// never), reports a fault on the left drive from cyclic frame `fault_at_cycle` on (-1: never).
// Serve handles a burst, so either may happen a frame or two later: stats().cycles after Stop()
// and fault_from() say when it did.
class ServerThread {
 public:
  ServerThread(const DriveSimServerOptions& o, long long answer_cycles = -1, long long fault_at_cycle = -1)
      : server_(TestSetup().bench, o), thread_([this, answer_cycles, fault_at_cycle] {
          while (!stop_.load()) {
            const long long cycles = server_.stats().cycles;
            if (answer_cycles >= 0 && cycles >= answer_cycles) {
              std::this_thread::sleep_for(std::chrono::milliseconds(1));
              continue;
            }
            if (fault_at_cycle >= 0 && cycles >= fault_at_cycle && fault_from_.load() < 0) {
              server_.InjectDriveFault(0);
              fault_from_.store(cycles);  // a burst may have taken it past fault_at_cycle
            }
            const long long before = testing::ThreadAllocations();
            server_.Serve(0.005);
            if (cycles > 10) serve_allocations_.fetch_add(testing::ThreadAllocations() - before);
          }
        }) {}
  ~ServerThread() { Stop(); }
  ServerThread(const ServerThread&) = delete;
  ServerThread& operator=(const ServerThread&) = delete;
  void Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  /// Only after Stop().
  const DriveSimServer& server() const { return server_; }
  /// The first cyclic frame answered with the fault (-1: none yet).
  long long fault_from() const { return fault_from_.load(); }
  /// Allocations in Serve after the first ten cycles.
  long long serve_allocations() const { return serve_allocations_.load(); }

 private:
  DriveSimServer server_;
  std::atomic<bool> stop_{false};
  std::atomic<long long> fault_from_{-1};
  std::atomic<long long> serve_allocations_{0};
  std::thread thread_;
};

struct Link {
  Link(bool lockstep, int delay_cycles, double watchdog_s = 5.0) {
    const auto [a, b] = FreePorts();
    bench = {.listen = Loopback(a), .peer = Loopback(b), .lockstep = lockstep, .delay_cycles = delay_cycles};
    drives = {.listen = Loopback(b), .peer = Loopback(a), .watchdog_s = watchdog_s};
  }
  UdpDriveOptions bench;
  DriveSimServerOptions drives;
};

// The in-process bench with its measurement held back one period (period 0 and 1 see t_0).
class OnePeriodOldBench final : public bench::BenchHardware {
 public:
  explicit OnePeriodOldBench(const bench::TwoWheelParams& p) : inner_(p) {}
  bool Configure() override { return inner_.Configure(); }
  bool Activate() override { return inner_.Activate(); }
  void Deactivate() override { inner_.Deactivate(); }
  bench::HardwareState state() const override { return inner_.state(); }
  const std::string& error() const override { return inner_.error(); }
  void Read(bench::BenchMeasurements& out) override {
    bench::BenchMeasurements now;
    inner_.Read(now);
    if (first_) previous_ = now;
    first_ = false;
    out = previous_;
    previous_ = now;
  }
  void Write(const bench::BenchCommands& c) override { inner_.Write(c); }

 private:
  bench::SimulatedTwoWheelBench inner_;
  bench::BenchMeasurements previous_;
  bool first_ = true;
};

void PrintRoundTrip(const char* what, const UdpDriveStats& s) {
  std::printf("[ figures  ] %s: %lld round trips, p50 %lld us, p99 %lld us, max %lld us\n", what, s.round_trips,
              static_cast<long long>(s.rtt_p50_us), static_cast<long long>(s.rtt_p99_us),
              static_cast<long long>(s.rtt_max_us));
}

constexpr long long kPeriods = 2000;

// The KeepAlives a waiting loop sends before period k (0 to 3; none before the last two periods,
// so that every keepalive reply is in before the last Read).
int KeepAlivesBefore(long long k) { return k < kPeriods - 2 && k % 97 == 0 ? static_cast<int>(k / 97 % 4) : 0; }

TEST(UdpDriveBench, LockstepDelay0IsBitForBitTheInProcessBench) {
  const Link link(true, 0);
  ServerThread drives(link.drives);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  bench::SimulatedTwoWheelBench sim(TestSetup().bench);
  sim.Configure();
  sim.Activate();
  loop::BenchLoop over_udp(TestSetup(), udp, {});
  loop::BenchLoop in_process(TestSetup(), sim, {});
  long long keepalives = 0;
  for (long long k = 0; k < kPeriods; ++k) {
    const LoopReferences r = Refs(k);
    for (int i = 0; i < KeepAlivesBefore(k); ++i, ++keepalives) udp.KeepAlive();  // the car is behind
    const BenchSnapshot& a = in_process.Step(r);
    const BenchSnapshot& b = over_udp.Step(r);
    ASSERT_EQ(Diff(a, b), "") << "period " << k;
  }
  ASSERT_GT(keepalives, 20);
  EXPECT_FALSE(over_udp.snapshot().tripped);
  EXPECT_GT(std::abs(over_udp.snapshot().measured.side[0].hub_moment_nm), 1.0);  // the loop did something
  const UdpDriveStats s = udp.stats();
  EXPECT_EQ(s.missed_cycles, 0);
  EXPECT_EQ(s.stale_cycles, 0);
  EXPECT_EQ(s.late_replies, 0);
  EXPECT_EQ(s.malformed, 0);
  // + the connect frames of Configure and Activate; the last command's reply comes after the last Read.
  EXPECT_EQ(s.frames_sent, kPeriods + 2 + keepalives);
  EXPECT_EQ(s.keepalives_sent, keepalives);
  EXPECT_EQ(s.replies_received, kPeriods + 1 + keepalives);
  EXPECT_EQ(s.keepalive_replies, keepalives);
  PrintRoundTrip("loopback lockstep", s);
  drives.Stop();
  EXPECT_EQ(drives.server().stats().cycles, kPeriods);
  EXPECT_EQ(drives.server().stats().keepalives, keepalives);
  EXPECT_EQ(drives.server().stats().seq_gaps, 0);
  EXPECT_EQ(drives.server().stats().watchdog_trips, 0);
}

TEST(UdpDriveBench, LockstepDelay1IsTheInProcessLoopWithAOnePeriodOldMeasurement) {
  const Link link(true, 1);
  ServerThread drives(link.drives);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  OnePeriodOldBench late(TestSetup().bench);
  late.Configure();
  late.Activate();
  bench::SimulatedTwoWheelBench sim(TestSetup().bench);
  sim.Configure();
  sim.Activate();
  loop::BenchLoop over_udp(TestSetup(), udp, {});
  loop::BenchLoop one_late(TestSetup(), late, {});
  loop::BenchLoop in_process(TestSetup(), sim, {});
  long long differ = 0, allocations = 0;
  for (long long k = 0; k < kPeriods; ++k) {
    const LoopReferences r = Refs(k);
    const long long before = testing::ThreadAllocations();
    for (int i = 0; i < KeepAlivesBefore(k); ++i) udp.KeepAlive();
    const BenchSnapshot& b = over_udp.Step(r);
    if (k >= 10) allocations += testing::ThreadAllocations() - before;
    ASSERT_EQ(Diff(one_late.Step(r), b), "") << "period " << k;
    if (!Diff(in_process.Step(r), b).empty()) ++differ;
  }
  EXPECT_GT(differ, kPeriods / 2) << "one period of extra dead time changes the run";
  EXPECT_EQ(udp.stats().missed_cycles, 0);
  EXPECT_EQ(allocations, 0) << "BenchLoop::Step over UdpDriveBench (Read, Write) and KeepAlive";
  EXPECT_GT(udp.stats().keepalive_replies, 20);
  drives.Stop();
  EXPECT_EQ(drives.serve_allocations(), 0) << "DriveSimServer::Serve";
}

TEST(UdpDriveBench, MissedCyclesFaultTheBenchAfterMaxMissedPlusOnePeriods) {
  Link link(true, 0);
  link.bench.max_missed_cycles = 3;
  link.bench.lockstep_timeout_s = 0.02;
  constexpr long long kAnswered = 50;
  ServerThread drives(link.drives, kAnswered);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  loop::BenchLoop loop(TestSetup(), udp, {});
  long long allocations = 0;
  // Until 5 periods past the trip, not a fixed count: a reply that came after its period's
  // timeout (a slow sanitizer build) lets the server answer a burst past kAnswered, and the trip
  // comes that much later.
  for (long long k = 0, tripped = -1; k < kAnswered + 100 && (tripped < 0 || k < tripped + 5); ++k) {
    const long long before = testing::ThreadAllocations();
    loop.Step(Refs(k));
    if (k >= 10) allocations += testing::ThreadAllocations() - before;
    if (tripped < 0 && loop.monitor().trip_step() >= 0) tripped = k;
  }
  EXPECT_EQ(allocations, 0) << "missed cycles and the fault do not allocate";
  drives.Stop();
  const long long answered = drives.server().stats().cycles;
  EXPECT_GE(answered, kAnswered);
  // Period `answered` + 1 is the first without its reply (to command `answered`); the
  // (max_missed + 1)-th such period faults.
  EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kDriveFault);
  EXPECT_EQ(loop.monitor().trip_step(), answered + 1 + link.bench.max_missed_cycles);
  EXPECT_EQ(udp.state(), bench::HardwareState::kError);
  EXPECT_NE(udp.error().find("more than 3 periods in a row without the expected reply from " + link.bench.peer),
            std::string::npos)
      << udp.error();
  EXPECT_TRUE(loop.snapshot().measured.side[1].drive_fault);
  EXPECT_EQ(udp.stats().stale_cycles, 0);
  EXPECT_GE(udp.stats().max_consecutive_missed, 4);
  // Configure again (the drive still silent): kError with the connect error.
  EXPECT_FALSE(udp.Configure());
}

// The daemon's RESET after a drive link fault (issue 17 soak): Configure again runs on the loop
// thread, so the reconnect keeps the socket (the same local port), drops the old session's
// datagrams and allocates nothing, whether it fails (no drive: the reason formatted into the
// reserved error text) or succeeds (a drive back on the same port); then the link runs again.
TEST(UdpDriveBench, AReconnectAfterALinkFaultKeepsTheSocketAndDoesNotAllocate) {
  Link link(true, 0);
  link.bench.max_missed_cycles = 3;
  link.bench.lockstep_timeout_s = 0.02;
  link.bench.connect_timeout_s = 0.2;
  constexpr long long kAnswered = 20;
  auto drives = std::make_unique<ServerThread>(link.drives, kAnswered);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  bench::BenchMeasurements m;
  // Until the link faults: max_missed + 1 periods after the last reply, later on a loaded host
  // (a reply later than lockstep_timeout_s is a missed period too, and moves the last reply on).
  for (long long k = 0; k < kAnswered + 200 && udp.state() != bench::HardwareState::kError; ++k) {
    udp.Read(m);
    udp.Write({});
  }
  ASSERT_EQ(udp.state(), bench::HardwareState::kError);
  drives.reset();  // the drives' socket closed: nobody answers
  long long before = testing::ThreadAllocations();
  EXPECT_FALSE(udp.Configure());
  EXPECT_EQ(testing::ThreadAllocations() - before, 0) << "a failed reconnect";
  EXPECT_EQ(udp.error(), "no drive answered at " + link.drives.listen + " within 0.2 s");
  drives = std::make_unique<ServerThread>(link.drives);  // the drives back, on the same ports
  before = testing::ThreadAllocations();
  const bool reconnected = udp.Configure();
  const bool activated = reconnected && udp.Activate();
  EXPECT_EQ(testing::ThreadAllocations() - before, 0) << "a reconnect and an enable";
  ASSERT_TRUE(reconnected) << udp.error();
  ASSERT_TRUE(activated) << udp.error();
  EXPECT_EQ(udp.error(), "");
  const long long missed = udp.stats().missed_cycles;
  for (long long k = 0; k < 50; ++k) {
    udp.Read(m);
    udp.Write({});
  }
  EXPECT_EQ(udp.state(), bench::HardwareState::kActive);
  EXPECT_EQ(udp.stats().missed_cycles, missed) << "every period answered after the reconnect";
  EXPECT_FALSE(m.side[0].drive_fault);
}

TEST(UdpDriveBench, ADriveFaultInTheStatusWordTripsTheLoop) {
  const Link link(true, 0);
  constexpr long long kFaultAt = 30;
  ServerThread drives(link.drives, -1, kFaultAt);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  loop::BenchLoop loop(TestSetup(), udp, {});
  for (long long k = 0; k < kFaultAt + 5; ++k) loop.Step(Refs(k));
  EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kDriveFault);
  ASSERT_GE(drives.fault_from(), kFaultAt);
  EXPECT_EQ(loop.monitor().trip_step(), drives.fault_from() + 1);  // the reply to that command says so
  EXPECT_TRUE(loop.snapshot().measured.side[0].drive_fault);
  EXPECT_FALSE(loop.snapshot().measured.side[1].drive_fault);
  EXPECT_EQ(udp.state(), bench::HardwareState::kActive) << "the drive's fault is the drive's, not the link's";
  drives.Stop();
  EXPECT_EQ(drives.server().applied().axle.machine_moment_nm[0], 0.0) << "a faulted drive is torque-free";
}

TEST(UdpDriveBench, LiveModeTakesTheNewestReplyAndFaultsWhenTheDrivesGoSilent) {
  Link link(false, 1);
  // On the wall clock: a host stall of up to 100 ms (200 periods) is missed periods, not a fault,
  // as for a bench host that is not isolated; silence after the drives stop trips it.
  link.bench.max_missed_cycles = 200;
  constexpr long long kAnswered = 300;
  ServerThread drives(link.drives, kAnswered);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  loop::BenchLoop loop(TestSetup(), udp, {});
  long long k = 0;
  // 2 kHz on the wall clock: a reply has half a millisecond and more to come back.
  for (; k < kAnswered + link.bench.max_missed_cycles + 20 && !loop.snapshot().tripped; ++k) {
    loop.Step(Refs(k));
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  drives.Stop();
  const long long answered = drives.server().stats().cycles;
  ASSERT_TRUE(loop.snapshot().tripped);
  EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kDriveFault);
  // Period n expects the reply to command n - 2: the first period without one is answered + 2.
  EXPECT_LE(loop.monitor().trip_step(), answered + 2 + link.bench.max_missed_cycles);
  EXPECT_GT(loop.monitor().trip_step(), answered);
  const UdpDriveStats s = udp.stats();
  EXPECT_GE(s.replies_received, kAnswered);
  EXPECT_GT(s.round_trips, kAnswered / 2);
  EXPECT_GT(s.rtt_max_us, 0);
  EXPECT_LE(s.rtt_p50_us, s.rtt_p99_us);
  EXPECT_LE(s.rtt_p99_us, s.rtt_max_us);
  PrintRoundTrip("loopback live (reply seen at the next Read)", s);
}

// A controller alive but waiting (KeepAlive every 10 ms, five watchdog times long) keeps the
// simulator's watchdog fed without stepping it; silence then trips it, and the next cyclic reply
// says so.
TEST(UdpDriveBench, KeepAlivesFeedTheWatchdogWithoutSteppingAndSilenceTripsIt) {
  constexpr double kWatchdogS = 0.06;
  const Link link(true, 0, kWatchdogS);
  const double t0 = core::MonotonicSeconds();  // the server's start is later
  ServerThread drives(link.drives);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  loop::BenchLoop loop(TestSetup(), udp, {});
  constexpr long long kSteps = 20;
  for (long long k = 0; k < kSteps; ++k) loop.Step(Refs(k));
  const BenchSnapshot before = loop.snapshot();

  long long keepalives = 0;
  double last_keepalive = core::MonotonicSeconds();
  for (const double end = last_keepalive + 5.0 * kWatchdogS; core::MonotonicSeconds() < end; ++keepalives) {
    udp.KeepAlive();
    last_keepalive = core::MonotonicSeconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(3.0 * kWatchdogS));  // silence

  loop.Step(Refs(kSteps));  // the measurement of command kSteps - 1, then command kSteps
  EXPECT_EQ(loop.snapshot().step, before.step + 1);
  EXPECT_FALSE(loop.snapshot().tripped) << "the watchdog did not trip while the controller was alive";
  loop.Step(Refs(kSteps + 1));  // the reply to command kSteps: the watchdog's fault
  EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kDriveFault);
  EXPECT_EQ(udp.last_status().side[0].status, kStatusFault | kStatusWatchdog);
  const UdpDriveStats s = udp.stats();
  EXPECT_EQ(s.keepalives_sent, keepalives);
  EXPECT_EQ(s.keepalive_replies, keepalives);
  EXPECT_EQ(s.missed_cycles, 0);
  EXPECT_EQ(s.stale_cycles, 0);
  drives.Stop();
  const DriveSimStats& d = drives.server().stats();
  EXPECT_EQ(d.cycles, kSteps + 2) << "keepalives do not step the drives";
  EXPECT_EQ(d.keepalives, keepalives);
  EXPECT_EQ(d.seq_gaps, 0);
  ASSERT_EQ(d.watchdog_trips, 1);
  EXPECT_GT(t0 + d.trip_time_s[0], last_keepalive) << "tripped only in the silence";
  EXPECT_GE(d.trip_silence_s[0], kWatchdogS);
}

TEST(UdpDriveBench, NoDriveFailsConfigureNamingTheAddress) {
  const auto [a, b] = FreePorts();
  UdpDriveBench udp({.listen = Loopback(a), .peer = Loopback(b), .connect_timeout_s = 0.2});
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(udp.Configure());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_EQ(udp.state(), bench::HardwareState::kError);
  EXPECT_EQ(udp.error(), "no drive answered at " + Loopback(b) + " within 0.2 s");
  bench::BenchMeasurements m;
  udp.Read(m);
  EXPECT_TRUE(m.side[0].drive_fault);
  EXPECT_FALSE(udp.Activate());
}

TEST(UdpDriveBench, APortInUseFailsConfigureWithTheReason) {
  const Link link(true, 0);
  ServerThread drives(link.drives);
  UdpDriveOptions o = link.bench;
  o.listen = link.drives.listen;  // taken by the simulator
  UdpDriveBench udp(o);
  EXPECT_FALSE(udp.Configure());
  EXPECT_NE(udp.error().find("cannot bind " + o.listen + ": EADDRINUSE"), std::string::npos) << udp.error();
}

TEST(UdpDriveBench, MalformedDatagramsAreCountedNotFatal) {
  const Link link(true, 0);
  ServerThread drives(link.drives);
  UdpDriveBench udp(link.bench);
  ASSERT_TRUE(udp.Configure()) << udp.error();
  ASSERT_TRUE(udp.Activate()) << udp.error();
  loop::BenchLoop loop(TestSetup(), udp, {});
  for (long long k = 0; k < 10; ++k) loop.Step(Refs(k));
  // From the peer's host (another port): a short datagram, bad magic, a command frame.
  const int stray = FreePorts().first;
  UdpLink junk(Loopback(stray), link.bench.listen);
  const std::uint8_t short_bytes[3] = {1, 2, 3};
  std::uint8_t frame[kCommandFrameBytes];
  EncodeCommand({}, frame);
  ASSERT_TRUE(junk.Send(short_bytes, sizeof short_bytes));
  ASSERT_TRUE(junk.Send(frame, sizeof frame));
  frame[0] = 'X';
  ASSERT_TRUE(junk.Send(frame, sizeof frame));
  // From another host (127.0.0.2 is loopback too): refused whatever it carries.
  UdpLink foreign("127.0.0.2:" + std::to_string(stray), link.bench.listen);
  std::uint8_t status[kStatusFrameBytes];
  EncodeStatus({}, status);
  ASSERT_TRUE(foreign.Send(status, sizeof status));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (long long k = 10; k < 30; ++k) loop.Step(Refs(k));
  const UdpDriveStats s = udp.stats();
  EXPECT_EQ(s.malformed, 4);
  EXPECT_EQ(s.decode.of(DecodeError::kTooShort), 1);
  EXPECT_EQ(s.decode.of(DecodeError::kWrongType), 1);
  EXPECT_EQ(s.decode.of(DecodeError::kBadMagic), 1);
  EXPECT_EQ(s.decode.of(DecodeError::kWrongSender), 1);
  EXPECT_EQ(s.missed_cycles, 0);
  EXPECT_FALSE(loop.snapshot().tripped);
  drives.Stop();
}

// The simulator's watchdog, driven frame by frame from this thread (no race, exact applied values).
class DriveSimWatchdog : public ::testing::Test {
 protected:
  DriveSimWatchdog()
      : link_(true, 0, 0.02),
        drives_(TestSetup().bench, link_.drives),
        controller_(link_.bench.listen, link_.bench.peer) {}

  // Sends one command frame, lets the simulator handle it, returns its reply.
  StatusFrame Exchange(std::uint16_t control, double moment_nm) {
    CommandFrame f;
    f.seq = seq_++;
    f.control = control;
    f.machine_moment_ref_nm = {moment_nm, moment_nm};
    f.drive_moment_nm = 40.0;
    std::uint8_t buf[kCommandFrameBytes];
    EXPECT_TRUE(controller_.Send(buf, EncodeCommand(f, buf)));
    EXPECT_EQ(drives_.Serve(0.5).frames, 1);
    std::uint8_t rx[kMaxFrameBytes];
    StatusFrame st;
    EXPECT_TRUE(controller_.WaitReadable(core::MonotonicSeconds() + 0.5));
    bool from_peer = false;
    const long n = controller_.Receive(rx, sizeof rx, from_peer);
    EXPECT_TRUE(from_peer);
    EXPECT_EQ(DecodeStatus(rx, static_cast<std::size_t>(n), st), DecodeError::kNone);
    EXPECT_EQ(st.command_seq, f.seq);
    return st;
  }

  Link link_;
  DriveSimServer drives_;
  UdpLink controller_;
  std::uint32_t seq_ = 100;
};

TEST_F(DriveSimWatchdog, SilenceGoesTorqueFreeAndLatchesUntilAFaultReset) {
  StatusFrame st = Exchange(kControlConnect | kControlFaultReset, 0.0);
  EXPECT_EQ(st.side[0].status, kStatusReady);
  st = Exchange(kControlConnect | kControlEnable, 0.0);
  EXPECT_EQ(st.side[1].status, kStatusReady | kStatusEnabled);
  for (int i = 0; i < 5; ++i) st = Exchange(kControlEnable, 100.0);
  EXPECT_EQ(drives_.applied().axle.machine_moment_nm[0], 100.0);
  EXPECT_EQ(drives_.stats().cycles, 5);

  DriveSimEvent e;
  const double t0 = core::MonotonicSeconds();
  while (!e.watchdog_tripped && core::MonotonicSeconds() - t0 < 2.0) e = drives_.Serve(0.5);
  ASSERT_TRUE(e.watchdog_tripped);
  EXPECT_GE(e.silence_s, 0.02);
  EXPECT_LT(e.silence_s, 0.2);  // woken at its deadline, not at the 0.5 s timeout
  EXPECT_EQ(drives_.stats().watchdog_trips, 1);
  EXPECT_TRUE(drives_.stats().watchdog_latched);

  // The controller is back, enabled, with a reference: the machines stay torque-free.
  st = Exchange(kControlEnable, 100.0);
  EXPECT_EQ(st.side[0].status, kStatusFault | kStatusWatchdog);
  EXPECT_EQ(drives_.applied().axle.machine_moment_nm[0], 0.0);
  EXPECT_EQ(drives_.applied().axle.machine_moment_nm[1], 0.0);
  EXPECT_EQ(drives_.applied().axle.drive_moment_nm, 40.0);  // the car's moment is the car's
  // A fault reset clears the latch.
  st = Exchange(kControlEnable | kControlFaultReset, 100.0);
  EXPECT_EQ(st.side[0].status, kStatusReady | kStatusEnabled);
  EXPECT_EQ(drives_.applied().axle.machine_moment_nm[1], 100.0);
  EXPECT_EQ(drives_.stats().seq_gaps, 0);
}

TEST_F(DriveSimWatchdog, AKeepAliveAnswersThePresentStatusWithoutAStep) {
  Exchange(kControlConnect | kControlFaultReset, 0.0);
  Exchange(kControlConnect | kControlEnable, 0.0);
  StatusFrame cyclic;
  for (int i = 0; i < 5; ++i) cyclic = Exchange(kControlEnable, 100.0);
  const StatusFrame kept = Exchange(kControlKeepAlive | kControlEnable, 55.0);
  EXPECT_EQ(kept.side[0].status, kStatusReady | kStatusEnabled) << "the enable state is kept";
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(kept.side[s].encoder_speed_rad_s, cyclic.side[s].encoder_speed_rad_s);
    EXPECT_EQ(kept.side[s].machine_speed_rad_s, cyclic.side[s].machine_speed_rad_s);
    EXPECT_EQ(kept.side[s].hub_speed_rad_s, cyclic.side[s].hub_speed_rad_s);
    EXPECT_EQ(kept.side[s].side_shaft_speed_rad_s, cyclic.side[s].side_shaft_speed_rad_s);
    EXPECT_EQ(kept.side[s].hub_moment_nm, cyclic.side[s].hub_moment_nm);
    EXPECT_EQ(kept.side[s].machine_moment_nm, cyclic.side[s].machine_moment_nm);
  }
  EXPECT_EQ(drives_.stats().cycles, 5);
  EXPECT_EQ(drives_.stats().keepalives, 1);
  EXPECT_EQ(drives_.applied().axle.machine_moment_nm[0], 100.0) << "the last cyclic frame's, held";
  // Without enable the drives go torque-free as with a cyclic frame.
  EXPECT_EQ(Exchange(kControlKeepAlive, 0.0).side[1].status, kStatusReady);
  EXPECT_FALSE(drives_.stats().enabled);
  Exchange(kControlEnable, 100.0);
  EXPECT_EQ(drives_.stats().seq_gaps, 0) << "a keepalive continues the sequence";
  EXPECT_EQ(drives_.stats().cycles, 6);
}

TEST_F(DriveSimWatchdog, AConnectWithoutEnableDoesNotArmIt) {
  Exchange(kControlConnect | kControlFaultReset, 0.0);
  const DriveSimEvent e = drives_.Serve(0.06);
  EXPECT_FALSE(e.watchdog_tripped);
  EXPECT_EQ(drives_.stats().watchdog_trips, 0);
}

TEST_F(DriveSimWatchdog, MalformedCommandsAreCounted) {
  const std::uint8_t junk[20] = {};
  ASSERT_TRUE(controller_.Send(junk, sizeof junk));
  CommandFrame f;
  f.machine_moment_ref_nm[0] = std::nan("");
  std::uint8_t buf[kCommandFrameBytes];
  ASSERT_TRUE(controller_.Send(buf, EncodeCommand(f, buf)));
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(drives_.Serve(0.05).frames, 0);
  EXPECT_EQ(drives_.stats().malformed, 2);
  EXPECT_EQ(drives_.stats().decode.of(DecodeError::kBadMagic), 1);
  EXPECT_EQ(drives_.stats().decode.of(DecodeError::kNonFinite), 1);
  EXPECT_EQ(drives_.stats().cycles, 0);
}

TEST(HardwareUrl, SimAndUdp) {
  const auto sim = OpenBenchHardware("sim", TestSetup().bench, false);
  EXPECT_NE(dynamic_cast<bench::SimulatedTwoWheelBench*>(sim.get()), nullptr);
  const auto udp = OpenBenchHardware(
      "udp:listen=127.0.0.1:6001,peer=localhost:6002,delay_cycles=0,max_missed=7,"
      "timeout_s=0.25,lockstep_timeout_s=2",
      TestSetup().bench, true);
  const auto* u = dynamic_cast<UdpDriveBench*>(udp.get());
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->options().listen, "127.0.0.1:6001");
  EXPECT_EQ(u->options().peer, "localhost:6002");
  EXPECT_EQ(u->options().delay_cycles, 0);
  EXPECT_EQ(u->options().max_missed_cycles, 7);
  EXPECT_EQ(u->options().connect_timeout_s, 0.25);
  EXPECT_EQ(u->options().lockstep_timeout_s, 2.0);
  EXPECT_TRUE(u->options().lockstep);
  const UdpDriveOptions d = ParseUdpDriveUrl("udp:peer=127.0.0.1:2,listen=127.0.0.1:1", false);
  EXPECT_EQ(d.delay_cycles, 1);
  EXPECT_EQ(d.max_missed_cycles, 5);
  EXPECT_FALSE(d.lockstep);
}

TEST(HardwareUrl, BadUrlsNameTheUrlAndTheBadPart) {
  const auto message = [](const std::string& url) {
    try {
      OpenBenchHardware(url, TestSetup().bench, false);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = "udp:listen=127.0.0.1:1,peer=127.0.0.1:2";
  const std::pair<std::string, std::string> cases[] = {
      {"", "empty URL"},
      {"ethercat:eth0", "unknown hardware 'ethercat'"},
      {"udp:listen=127.0.0.1:1", "missing 'peer=HOST:PORT'"},
      {"udp:peer=127.0.0.1:1", "missing 'listen=HOST:PORT'"},
      {base + ",delay_cycles=2", "'delay_cycles=2': 0 or 1"},
      {base + ",delay_cycles=x", "'delay_cycles=x' is not a whole number"},
      {base + ",max_missed=-1", "'max_missed=-1' is not a whole number"},
      {base + ",timeout_s=0", "'timeout_s=0' is not a time > 0 s"},
      {base + ",speed=2", "unknown key 'speed'"},
      {base + ",listen=127.0.0.1:3", "'listen' given twice"},
      {base + ",oops", "expected key=value, got 'oops'"},
      {"udp:listen=127.0.0.1:70000,peer=127.0.0.1:2", "'listen=127.0.0.1:70000': port '70000' is not a number"},
      {"udp:listen=127.0.0.1,peer=127.0.0.1:2", "'listen=127.0.0.1': expected HOST:PORT"},
  };
  for (const auto& [url, part] : cases) {
    const std::string m = message(url);
    EXPECT_NE(m.find("bench hardware '" + url + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(part), std::string::npos) << url << " -> " << m;
  }
}

// Fuzzing (issue 17): inet_pton read "127.0.0.1\0junk" (a YAML "\0" in hardware.url or can.url)
// as 127.0.0.1; a NUL in HOST is an error, and what() shows it as \0.
TEST(HardwareUrl, NulByteInHostIsAnErrorNotTheAddressBeforeIt) {
  using namespace std::string_literals;
  try {
    (void)io::ParseUdpEndpoint("127.0.0.1\0junk:6002"s, "peer");
    ADD_FAILURE() << "a HOST with a NUL byte was accepted";
  } catch (const io::UdpEndpointError& e) {
    EXPECT_STREQ(e.what(), "'peer=127.0.0.1\\0junk:6002': HOST has a NUL byte");
    EXPECT_FALSE(e.syntax());
  }
  EXPECT_THROW((void)ParseUdpDriveUrl("udp:listen=127.0.0.1\0x:1,peer=127.0.0.1:2"s, false), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::drive
