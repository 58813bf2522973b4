// SPDX-License-Identifier: Apache-2.0
// velbenchd as a server (issue 16 "Must show"; docs/daemon.md "Lifecycle"): the daemon runs as
// a process in lockstep (--clock sim), INACTIVE until the test's START (daemon::OperatorClient
// over LCM on loopback); each maneuver is driven by its own `velbench ecu-sim --clock sim` run,
// started after the START's ack (the lockstep clock restarts at every START). The test records
// the daemon's LCM channels (tests/integration/hil_support.hpp) and asserts on them:
//   - two maneuvers back to back on one daemon, two summaries (LCM and stdout), PI then LQI*;
//   - E-stop while ACTIVE: the machine moments at zero within the ramp time, ESTOP -> FAULT
//     ("operator E-stop"), RESET -> INACTIVE, and a START after it runs (once the wheels are at rest);
//   - START while ACTIVE rejected with its reason; malformed commands counted and rejected;
//   - a status subscriber that loses every message for 0.5 s around a CAN-watchdog trip sees
//     the trip within one heartbeat period after its loss;
//   - the drives over UDP (`velbench drive-sim`): a link fault while INACTIVE latches FAULT with
//     the link's reason, RESET reconnects (on the loop thread, without allocating), two maneuvers
//     run; their JSON summaries count the loop per maneuver and carry the link's counts.
// Ports 10000-19999 (hil_test 20000-40004, the golden test 61000+, bench/daemon_latency.sh
// 30000-50002); every child process is bounded in time and killed when its test ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hil_support.hpp"
#include "velbench/bench_command_t.hpp"
#include "velbench/daemon/bench_lifecycle.hpp"
#include "velbench/daemon/operator_client.hpp"

namespace {

using velbench::bench_state_t;
using velbench::bench_status_t;
using velbench::daemon::OperatorClient;
using velbench::daemon::OperatorCommand;
using velbench::daemon::OperatorReply;
using velbench::daemon::OperatorRequest;
using velbench::testing::Child;
using velbench::testing::HilPorts;
using velbench::testing::Telemetry;
using velbench::testing::Temp;

// Ports unique to this test process: 10000-19999.
const HilPorts& Ports() {
  static const HilPorts ports{10000 + static_cast<int>(::getpid() % 2000) * 5};
  return ports;
}

constexpr double kPeriodS = 1e-4;           // config/daemon/default.yaml realtime.period_s
constexpr double kSpeedUp = 10.0;           // ecu-sim --speed: simulated seconds per wall second
constexpr double kRampNmPerS = 25000.0;     // config/bench/default.yaml safety.ramp_nm_per_s
constexpr double kMachineLimitNm = 2500.0;  // config/bench/default.yaml limits.machine_moment_nm

// A short drive cycle: standstill, up to 12 km/h, cruise, braked to standstill (a maneuver that
// ends at 15.5 s leaves the wheels at rest for the next one). A sample every second: ecu-sim
// --duration cuts a cycle at its last sample before the duration.
std::string WriteCycle() {
  const std::vector<std::pair<double, double>> corners_kmh = {{0, 0}, {1, 0}, {7, 12}, {9, 12}, {14, 0}, {16, 0}};
  std::string path = Temp("lifecycle_cycle.csv");
  std::ofstream out(path);
  out << "time_s,speed_kmh\n";
  for (std::size_t i = 0; i + 1 < corners_kmh.size(); ++i) {
    const auto [t0, v0] = corners_kmh[i];
    const auto [t1, v1] = corners_kmh[i + 1];
    for (double t = t0; t < t1; t += 1.0) out << t << "," << v0 + (v1 - v0) * (t - t0) / (t1 - t0) << "\n";
  }
  out << corners_kmh.back().first << "," << corners_kmh.back().second << "\n";
  return path;
}

// velbenchd as a server in lockstep (no --auto-start, no --duration: INACTIVE, waiting for START),
// a recorder of its channels and a client for its commands.
class DaemonLifecycle : public ::testing::Test {
 protected:
  void StartDaemon(double state_rate_hz, const std::vector<std::string>& extra = {}) {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    tm_ = std::make_unique<Telemetry>(Ports().RecorderUrl());
    ASSERT_TRUE(tm_->good());
    const std::string cfg =
        velbench::testing::WriteDaemonConfig(name, Ports().LcmUrl(), state_rate_hz, Ports().DaemonBus());
    std::vector<std::string> argv = {VELBENCHD, "--config", cfg, "--clock", "sim"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    daemon_ = std::make_unique<Child>(argv, Temp(name + "_daemon.out"), Temp(name + "_daemon.err"));
    velbench::daemon::OperatorClientOptions o;
    o.lcm_url = Ports().LcmUrl();
    o.timeout_s = 5.0;
    client_ = std::make_unique<OperatorClient>(o);
    ASSERT_TRUE(tm_->WaitFor([&] { return !tm_->statuses.empty(); }, 10.0)) << DaemonOutput();
    std::lock_guard<std::mutex> lock(tm_->m_);
    EXPECT_EQ(tm_->statuses.front().lifecycle, bench_status_t::INACTIVE);
  }

  OperatorReply Send(OperatorCommand command) {
    OperatorRequest r;
    r.command = command;
    return client_->Send(r);
  }
  OperatorReply Start(const std::string& controller, double duration_s) {
    OperatorRequest r;
    r.command = OperatorCommand::kStart;
    r.maneuver = cycle_;
    r.controller = controller;
    r.duration_s = duration_s;
    return client_->Send(r);
  }
  // The car for one maneuver: the cycle in lockstep, `extra` ecu-sim options.
  std::unique_ptr<Child> Car(const std::vector<std::string>& extra = {}, double speed_up = kSpeedUp) {
    std::vector<std::string> a = {VELBENCH_CLI,     "ecu-sim", "--cycle", cycle_,    "--bus",
                                  Ports().EcuBus(), "--clock", "sim",     "--speed", std::to_string(speed_up)};
    a.insert(a.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(a, Temp(std::to_string(++cars_) + "_ecu.out"));
  }
  // Waits (under the recorder's lock) for a status that satisfies `cond`.
  bool WaitForStatus(const std::function<bool(const bench_status_t&)>& cond, double timeout_s) {
    return tm_->WaitFor([&] { return !tm_->statuses.empty() && cond(tm_->statuses.back()); }, timeout_s);
  }
  // SHUTDOWN is answered and the server exits 0.
  void ShutDown() {
    const OperatorReply r = Send(OperatorCommand::kShutdown);
    EXPECT_TRUE(r.accepted()) << r.reason;
    EXPECT_EQ(daemon_->Wait(10.0), 0) << DaemonOutput();
  }
  std::string DaemonOutput() const { return daemon_->output() + daemon_->error_output(); }

  std::string cycle_ = WriteCycle();
  std::unique_ptr<Telemetry> tm_;
  std::unique_ptr<Child> daemon_;
  std::unique_ptr<OperatorClient> client_;
  int cars_ = 0;
};

double Seconds(std::int64_t utime_us) { return static_cast<double>(utime_us) * 1e-6; }

// Two maneuvers on one daemon, PI then LQI*: each accepted as the next index, each driven by its
// own ecu-sim run, each with its own time (from 0), summary on LCM and on stdout, and tracking.
TEST_F(DaemonLifecycle, TwoManeuversBackToBackTwoSummaries) {
  StartDaemon(100.0);
  const std::vector<std::string> controllers = {"PI", "LQI*"};
  const double length_s = 15.5;  // ends at standstill
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const int index = static_cast<int>(i) + 1;
    const OperatorReply r = Start(controllers[i], length_s);
    ASSERT_TRUE(r.accepted()) << r.reason << "\n" << DaemonOutput();
    EXPECT_EQ(r.maneuver_index, index);
    EXPECT_EQ(r.lifecycle, bench_status_t::ACTIVE);
    const std::unique_ptr<Child> car = Car();
    EXPECT_EQ(car->Wait(60.0), 0) << car->output();
    ASSERT_TRUE(WaitForStatus(
        [&](const bench_status_t& s) { return s.maneuver_index == index && s.lifecycle == bench_status_t::INACTIVE; },
        10.0))
        << DaemonOutput();
  }
  ASSERT_TRUE(tm_->WaitFor([&] { return tm_->summaries.size() == 2; }, 5.0));
  ShutDown();
  const std::string out = daemon_->output();  // stdout alone
  const std::string name = std::filesystem::path(cycle_).stem().string();
  const std::size_t first = out.find("velbenchd: maneuver 1 (" + name + ", PI): duration reached after 15.500 s");
  const std::size_t second = out.find("velbenchd: maneuver 2 (" + name + ", LQI*): duration reached after 15.500 s");
  EXPECT_NE(first, std::string::npos) << out;
  EXPECT_NE(second, std::string::npos) << out;
  EXPECT_LT(first, second) << out;
  std::lock_guard<std::mutex> lock(tm_->m_);
  for (const velbench::run_summary_t& s : tm_->summaries) {
    EXPECT_EQ(std::string(s.exit_reason), "duration reached");
    EXPECT_NEAR(s.duration_s, length_s, kPeriodS + 1e-9);  // each maneuver's own time, not the daemon's
    EXPECT_EQ(s.steps, 155000);
    EXPECT_LT(s.speed_rmse_rad_s[0], 0.1);
    EXPECT_LT(s.speed_rmse_rad_s[1], 0.1);
    EXPECT_GT(s.energy_j, 0.0);
  }
  EXPECT_EQ(tm_->summaries[1].seq, tm_->summaries[0].seq + 1);
  // The states: maneuver time from 0 twice (one restart), the car moved in both.
  int restarts = 0;
  double max_w = 0.0;
  for (std::size_t k = 1; k < tm_->states.size(); ++k) {
    const bench_state_t& s = tm_->states[k];
    EXPECT_EQ(s.seq, tm_->states[k - 1].seq + 1);
    if (s.utime < tm_->states[k - 1].utime) {
      ++restarts;
      EXPECT_EQ(s.utime, 0);
      EXPECT_LT(std::abs(s.omega_hub_rad_s[0]), 0.2);  // the first maneuver left the wheels (nearly) at rest
    }
    max_w = std::max(max_w, s.omega_ref_rad_s[0]);
  }
  EXPECT_EQ(restarts, 1);
  EXPECT_GT(max_w, 10.0);  // 12 km/h
  const bench_status_t& last = tm_->statuses.back();
  EXPECT_EQ(last.state, bench_status_t::FINISHED);
  EXPECT_GE(last.commands_accepted, 2);
  EXPECT_EQ(last.commands_rejected, 0);
}

// The first status that satisfies `cond`, or nullptr.
const bench_status_t* FirstStatus(const std::vector<bench_status_t>& statuses,
                                  const std::function<bool(const bench_status_t&)>& cond) {
  const auto it = std::find_if(statuses.begin(), statuses.end(), cond);
  return it != statuses.end() ? &*it : nullptr;
}

// The safe-state ramp in the recorded states of one maneuver, in maneuver time (utime) from
// the E-stop period at t_estop_s.
struct Ramp {
  double loaded_nm = 0.0;  ///< the largest machine moment command in the 10 ms before the E-stop
  double zero_s = -1.0;    ///< the first state at or after the E-stop with both commands at zero
  bool contiguous = true;  ///< no state lost from 10 ms before the E-stop on (seq without a gap)
  bool stays_zero = true;  ///< every state after zero_s at zero
};

Ramp MeasureRamp(const std::vector<bench_state_t>& states, double t_estop_s) {
  Ramp r;
  const bench_state_t* previous = nullptr;
  for (const bench_state_t& s : states) {
    const double t_s = Seconds(s.utime);
    if (t_s < t_estop_s - 0.01) continue;
    if (previous != nullptr && s.seq != previous->seq + 1) r.contiguous = false;
    previous = &s;
    const double m_nm = std::max(std::abs(s.machine_moment_nm[0]), std::abs(s.machine_moment_nm[1]));
    if (t_s < t_estop_s) {
      r.loaded_nm = std::max(r.loaded_nm, m_nm);
    } else if (r.zero_s < 0.0) {
      if (m_nm == 0.0) r.zero_s = t_s;
    } else if (m_nm != 0.0) {
      r.stays_zero = false;
    }
  }
  return r;
}

// E-stop while ACTIVE (the car accelerating): the machine moment commands ramp to zero within
// |M|/ramp rate (at most 2500 N*m / 25 kN*m/s = 0.1 s) of the E-stop period, in maneuver time;
// ESTOP -> FAULT with "operator E-stop"; RESET -> INACTIVE; the next START runs a maneuver.
TEST_F(DaemonLifecycle, EstopWhileActiveRampsDownThenResetAndStartAgain) {
  const double state_rate_hz = 1000.0;
  StartDaemon(state_rate_hz);
  ASSERT_TRUE(Start("LQI*", 0.0).accepted()) << DaemonOutput();
  {
    // 4x: four 1 kHz state channels are 16000 datagrams a wall second for the recorder.
    const std::unique_ptr<Child> car = Car({"--duration", "6"}, 4.0);
    ASSERT_TRUE(WaitForStatus([](const bench_status_t& s) { return s.maneuver_time_s >= 4.0; }, 30.0))
        << DaemonOutput() << car->output();
    const OperatorReply estop = Send(OperatorCommand::kEstop);
    ASSERT_TRUE(estop.accepted()) << estop.reason;
    EXPECT_EQ(estop.lifecycle, bench_status_t::ESTOP);
    ASSERT_TRUE(WaitForStatus([](const bench_status_t& s) { return s.lifecycle == bench_status_t::FAULT; }, 10.0))
        << DaemonOutput();
    EXPECT_EQ(car->Wait(30.0), 0) << car->output();
  }
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    ASSERT_EQ(tm_->summaries.size(), 1u);
    EXPECT_EQ(std::string(tm_->summaries[0].exit_reason), "safe state: operator E-stop");
    // The lifecycle: ACTIVE, then ESTOP (ramping), then FAULT with the reason.
    const auto& st = tm_->statuses;
    const bench_status_t* estop = FirstStatus(st, [](const auto& s) { return s.lifecycle == bench_status_t::ESTOP; });
    ASSERT_NE(estop, nullptr);
    const bench_status_t* fault = FirstStatus(st, [](const auto& s) { return s.lifecycle == bench_status_t::FAULT; });
    ASSERT_NE(fault, nullptr);
    EXPECT_LT(estop->seq, fault->seq);
    EXPECT_EQ(std::string(fault->trip_reason), "operator E-stop");
    EXPECT_EQ(fault->state, bench_status_t::TRIPPED);
    EXPECT_EQ(st.back().lifecycle, bench_status_t::FAULT);
    // The ramp, in maneuver time from the E-stop period (the status carries maneuver_time_s).
    const double t_estop_s = estop->maneuver_time_s;
    const Ramp ramp = MeasureRamp(tm_->states, t_estop_s);
    ASSERT_TRUE(ramp.contiguous) << "the recording lost states of the ramp";
    ASSERT_GE(ramp.zero_s, 0.0) << "the machine moments never reached zero";
    EXPECT_TRUE(ramp.stays_zero);
    const double ramp_s = ramp.zero_s - t_estop_s, sample_s = 1.0 / state_rate_hz;
    std::printf("E-stop at %.4f s (maneuver time): %.1f N*m ramped to zero in %.4f s (states every %.4f s)\n",
                t_estop_s, ramp.loaded_nm, ramp_s, sample_s);
    EXPECT_GT(ramp.loaded_nm, 50.0);  // the machines were loading the wheels
    EXPECT_LE(ramp_s, ramp.loaded_nm / kRampNmPerS + sample_s + kPeriodS + 1e-9);
    EXPECT_LE(ramp_s, kMachineLimitNm / kRampNmPerS + sample_s + 1e-9);
    EXPECT_EQ(tm_->states.back().machine_moment_nm[0], 0.0);
    EXPECT_EQ(tm_->states.back().machine_moment_nm[1], 0.0);
  }
  const OperatorReply reset = Send(OperatorCommand::kReset);
  ASSERT_TRUE(reset.accepted()) << reset.reason;
  EXPECT_EQ(reset.lifecycle, bench_status_t::INACTIVE);
  // The wheels coast torque-free after the E-stop: the daemon refuses a START until they are at
  // rest (a maneuver's virtual vehicle starts at standstill), then it runs.
  OperatorReply again;
  const auto give_up = velbench::testing::Clock::now() + std::chrono::seconds(20);
  for (again = Start("PI", 3.0); !again.accepted() && velbench::testing::Clock::now() < give_up;
       again = Start("PI", 3.0)) {
    ASSERT_NE(again.reason.find("standstill"), std::string::npos) << again.reason;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(again.accepted()) << again.reason;
  EXPECT_EQ(again.maneuver_index, 2);
  const std::unique_ptr<Child> car = Car({"--duration", "4"});
  EXPECT_EQ(car->Wait(30.0), 0) << car->output();
  ASSERT_TRUE(tm_->WaitFor([&] { return tm_->summaries.size() == 2; }, 10.0)) << DaemonOutput();
  ASSERT_TRUE(WaitForStatus([](const bench_status_t& s) { return s.lifecycle == bench_status_t::INACTIVE; }, 5.0));
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    EXPECT_EQ(std::string(tm_->summaries[1].exit_reason), "duration reached");
    EXPECT_NEAR(tm_->summaries[1].duration_s, 3.0, kPeriodS + 1e-9);
    EXPECT_EQ(tm_->statuses.back().state, bench_status_t::FINISHED);
    EXPECT_EQ(tm_->statuses.back().maneuver_index, 2);
  }
  ShutDown();
}

// START while ACTIVE is rejected with its reason; a datagram that is no bench_command_t and a
// bench_command_t with an unknown code are counted and rejected; the daemon answers on.
TEST_F(DaemonLifecycle, StartWhileActiveAndMalformedCommandsRejected) {
  StartDaemon(100.0);
  // ACTIVE without a car: the lockstep maneuver waits, commands and heartbeats go on.
  const OperatorReply first = Start("LQI*", 0.0);
  ASSERT_TRUE(first.accepted()) << first.reason;
  const OperatorReply second = Start("PI", 0.0);
  EXPECT_EQ(second.outcome, velbench::daemon::OperatorOutcome::kRejected);
  EXPECT_NE(second.reason.find("START while ACTIVE"), std::string::npos) << second.reason;
  EXPECT_EQ(second.lifecycle, bench_status_t::ACTIVE);
  EXPECT_EQ(second.maneuver_index, 1);

  tm_->PublishRaw("VELBENCH_COMMAND", {0xde, 0xad, 0xbe, 0xef, 0x00, 0x01, 0x02});
  velbench::bench_command_t unknown{};
  unknown.request_id = (static_cast<std::int64_t>(::getpid()) << 20) | 0xfffff;  // not one of the client's
  unknown.command = 42;
  tm_->Publish("VELBENCH_COMMAND", unknown);
  ASSERT_TRUE(tm_->WaitFor([&] { return tm_->acks.size() >= 4; }, 5.0)) << DaemonOutput();
  ASSERT_TRUE(WaitForStatus([](const bench_status_t& s) { return s.commands_malformed == 2; }, 5.0)) << DaemonOutput();
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    const auto& acks = tm_->acks;
    const auto raw = std::find_if(acks.begin(), acks.end(), [](const auto& a) { return a.request_id == -1; });
    ASSERT_NE(raw, acks.end());
    EXPECT_FALSE(raw->accepted);
    EXPECT_EQ(raw->command, -1);
    EXPECT_NE(std::string(raw->reason).find("malformed"), std::string::npos) << raw->reason;
    const auto code =
        std::find_if(acks.begin(), acks.end(), [&](const auto& a) { return a.request_id == unknown.request_id; });
    ASSERT_NE(code, acks.end());
    EXPECT_FALSE(code->accepted);
    EXPECT_EQ(code->command, 42);
    EXPECT_NE(std::string(code->reason).find("unknown command code 42"), std::string::npos) << code->reason;
    EXPECT_EQ(code->lifecycle, bench_status_t::ACTIVE);
    const bench_status_t& s = tm_->statuses.back();
    EXPECT_EQ(s.lifecycle, bench_status_t::ACTIVE);
    EXPECT_EQ(s.commands_accepted, 1);
    EXPECT_EQ(s.commands_rejected, 3);  // START while ACTIVE and the two malformed ones
    EXPECT_EQ(s.maneuver_index, 1);
  }
  // Still running and answering: STATUS, then STOP ends the maneuver (INACTIVE), SHUTDOWN exits.
  const OperatorReply status = Send(OperatorCommand::kStatus);
  EXPECT_TRUE(status.accepted()) << status.reason;
  EXPECT_EQ(status.lifecycle, bench_status_t::ACTIVE);
  const OperatorReply stop = Send(OperatorCommand::kStop);
  EXPECT_TRUE(stop.accepted()) << stop.reason;
  ASSERT_TRUE(WaitForStatus([](const bench_status_t& s) { return s.lifecycle == bench_status_t::INACTIVE; }, 5.0))
      << DaemonOutput();
  ASSERT_TRUE(tm_->WaitFor([&] { return tm_->summaries.size() == 1; }, 5.0));
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    EXPECT_EQ(std::string(tm_->summaries[0].exit_reason), "stopped (operator)");
    EXPECT_EQ(tm_->statuses.back().state, bench_status_t::STOPPED);
    EXPECT_EQ(tm_->statuses.back().commands_malformed, 2);
  }
  ShutDown();
}

// A status subscriber that loses every message for 0.5 s around a trip (the CAN watchdog:
// ecu-sim stops the pedal frames at 5 s) sees the trip in the first status after its loss,
// within one heartbeat period. The loss is applied to the complete recording (no seq gap): a
// window of 0.5 s of the daemon's time (the status utime), at every offset around the trip.
TEST_F(DaemonLifecycle, StatusSubscriberDroppingAroundATripSeesItWithinAHeartbeat) {
  StartDaemon(100.0);
  ASSERT_TRUE(Start("LQI*", 0.0).accepted()) << DaemonOutput();
  const std::unique_ptr<Child> car = Car({"--duration", "8", "--silence-after", "5"});
  EXPECT_EQ(car->Wait(30.0), 0) << car->output();
  ASSERT_TRUE(WaitForStatus([](const bench_status_t& s) { return s.lifecycle == bench_status_t::FAULT; }, 10.0))
      << DaemonOutput();
  std::int64_t trip_us = 0;
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    const bench_status_t* trip =
        FirstStatus(tm_->statuses, [](const auto& s) { return s.lifecycle == bench_status_t::FAULT; });
    ASSERT_NE(trip, nullptr);
    trip_us = trip->utime;
    EXPECT_NEAR(trip->maneuver_time_s, 4.99 + 0.05, 2e-3);  // the last pedal frame + the timeout
  }
  // The heartbeat goes on in FAULT: wait until the daemon's time is 1 s past the trip.
  ASSERT_TRUE(WaitForStatus([&](const bench_status_t& s) { return s.utime > trip_us + 1000000; }, 10.0));
  std::vector<bench_status_t> st;
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    st = tm_->statuses;
    ASSERT_EQ(tm_->summaries.size(), 1u);
    EXPECT_EQ(std::string(tm_->summaries[0].exit_reason), "safe state: CAN watchdog");
  }
  for (std::size_t k = 1; k < st.size(); ++k) {
    ASSERT_EQ(st[k].seq, st[k - 1].seq + 1) << "the recording lost one";
  }
  const double heartbeat_s = st.back().heartbeat_period_s;
  EXPECT_GT(heartbeat_s, 0.0);
  EXPECT_LE(heartbeat_s, 0.1);  // at least 10 Hz
  const std::int64_t window_us = 500000, heartbeat_us = std::llround(heartbeat_s * 1e6);
  std::int64_t worst_us = 0;
  for (std::int64_t offset_us = 10000; offset_us < window_us; offset_us += 10000) {
    const std::int64_t begin_us = trip_us - window_us + offset_us, end_us = begin_us + window_us;
    // The subscriber's last status before its loss: still ACTIVE (the loss hides the trip).
    const auto before = std::find_if(st.rbegin(), st.rend(), [&](const auto& s) { return s.utime < begin_us; });
    ASSERT_NE(before, st.rend());
    EXPECT_EQ(before->lifecycle, bench_status_t::ACTIVE);
    const bench_status_t* after = FirstStatus(st, [&](const auto& s) { return s.utime > end_us; });
    ASSERT_NE(after, nullptr);
    EXPECT_EQ(after->lifecycle, bench_status_t::FAULT) << "window from " << begin_us << " us";
    EXPECT_EQ(std::string(after->trip_reason), "CAN watchdog");
    EXPECT_LE(after->utime - end_us, heartbeat_us) << "window from " << begin_us << " us";
    worst_us = std::max(worst_us, after->utime - end_us);
  }
  std::printf("CAN-watchdog trip at %.4f s (daemon time): seen at most %.4f s after a 0.5 s loss (heartbeat %.3f s)\n",
              Seconds(trip_us), Seconds(worst_us), heartbeat_s);
  ShutDown();
}

// The number after the `n`-th (0, 1, ...) "key": in `text` (velbenchd's JSON summaries, one after
// the other), or -1 when there is none.
long long JsonCount(const std::string& text, const std::string& key, int n) {
  std::size_t at = 0;
  for (int i = 0; i <= n; ++i) {
    at = text.find("\"" + key + "\":", at);
    if (at == std::string::npos) return -1;
    at += key.size() + 3;
  }
  return std::strtoll(text.c_str() + at, nullptr, 10);
}

// Issue 17's soak findings: with the drives over UDP, a link fault between maneuvers (drive-sim
// stopped 0.5 s: more than max_missed = 5 periods without a reply) is FAULT with the link's
// reason (not INACTIVE with START refused "RESET" and RESET refused "not in FAULT"); RESET
// reconnects the link on the loop thread without a heap allocation; the two maneuvers after it
// count the loop's periods each since its own start and print the link's counts.
TEST_F(DaemonLifecycle, ADriveLinkFaultWhileInactiveLatchesFaultResetReconnectsWithoutAllocating) {
  const std::string bench_end = "127.0.0.1:" + std::to_string(Ports().base + 2);
  const std::string drives_end = "127.0.0.1:" + std::to_string(Ports().base + 3);
  const Child drives({VELBENCH_CLI, "drive-sim", "--listen", drives_end, "--peer", bench_end, "--watchdog", "5"},
                     Temp("link_fault_drives.out"));
  const std::string hardware = "udp:listen=" + bench_end + ",peer=" + drives_end +
                               ",delay_cycles=0,max_missed=5,timeout_s=5,lockstep_timeout_s=0.01";
  StartDaemon(100.0, {"--hardware", hardware, "--json"});
  drives.Signal(SIGSTOP);
  const bool faulted =
      WaitForStatus([](const bench_status_t& s) { return s.lifecycle == bench_status_t::FAULT; }, 10.0);
  drives.Signal(SIGCONT);
  ASSERT_TRUE(faulted) << DaemonOutput();
  {
    std::lock_guard<std::mutex> lock(tm_->m_);
    EXPECT_NE(std::string(tm_->statuses.back().trip_reason).find("drive link: more than 5 periods in a row"),
              std::string::npos)
        << tm_->statuses.back().trip_reason;
  }
  const OperatorReply refused = Start("PI", 1.0);
  EXPECT_FALSE(refused.accepted());
  EXPECT_NE(refused.reason.find("RESET"), std::string::npos) << refused.reason;
  const OperatorReply reset = Send(OperatorCommand::kReset);
  ASSERT_TRUE(reset.accepted()) << reset.reason << "\n" << DaemonOutput();
  EXPECT_EQ(reset.lifecycle, bench_status_t::INACTIVE);
  const double length_s = 15.5;  // ends at standstill
  for (int index = 1; index <= 2; ++index) {
    const OperatorReply r = Start("PI", length_s);
    ASSERT_TRUE(r.accepted()) << r.reason << "\n" << DaemonOutput();
    // In real time: each lockstep period waits for the drives' reply too (drive_hil_test.py's
    // ~36k periods/s on an idle host), and a car ahead of the daemon overruns the CAN socket.
    const std::unique_ptr<Child> car = Car({}, 1.0);
    EXPECT_EQ(car->Wait(60.0), 0) << car->output();
    ASSERT_TRUE(WaitForStatus(
        [&](const bench_status_t& s) { return s.maneuver_index == index && s.lifecycle == bench_status_t::INACTIVE; },
        10.0))
        << DaemonOutput();
  }
  ShutDown();
  const std::string out = daemon_->output();  // stdout: the JSON summaries
  const long long steps = std::llround(length_s / kPeriodS);
  for (int n = 0; n < 2; ++n) {
    EXPECT_EQ(JsonCount(out, "loop_allocations", n), 0) << "summary " << n + 1 << ":\n" << out;
    EXPECT_EQ(JsonCount(out, "steps", n), steps) << out;
    // The loop's periods in this maneuver (a lockstep wait repeats one; the loop's statistics are
    // refreshed every 0.1 s of loop time), not since the daemon started (maneuver 2: > 2 steps).
    const long long loop_steps = JsonCount(out, "loop_steps", n);
    EXPECT_GE(loop_steps, steps - 1000) << out;
    EXPECT_LT(loop_steps, 2 * steps) << out;
    EXPECT_GE(JsonCount(out, "missed_cycles", n), 6) << "the link's counts since the daemon started";
    EXPECT_GT(JsonCount(out, "replies_received", n), steps * (n + 1)) << out;
  }
  EXPECT_NE(out.find("\"counts_since\": \"daemon start\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"since\": \"daemon start\""), std::string::npos) << "wakeup_us, compute_us:\n" << out;
}

}  // namespace
