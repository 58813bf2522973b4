// SPDX-License-Identifier: Apache-2.0
// Hardware-in-the-loop style tests (issue 6): velbenchd and `velbench ecu-sim` as separate
// processes talking over the virtual CAN bus (UDP on loopback) and LCM multicast (ttl=0) on
// test-unique ports; the test subscribes over LCM like the automation system would. Lockstep
// simulated time wherever timing is asserted; every test is bounded in time and kills what it
// started.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>

#include "hil_support.hpp"
#include "velbench/controller_status_t.hpp"
#include "velbench/energy_state_t.hpp"

namespace {

using velbench::testing::Child;
using velbench::testing::HilPorts;
using velbench::testing::Source;
using velbench::testing::Telemetry;
using velbench::testing::Temp;

// Ports unique to this test process (ctest runs tests in parallel): 20000-40004.
int PortBase() { return 20000 + static_cast<int>(::getpid() % 4000) * 5; }
const HilPorts& Ports() {
  static const HilPorts ports{PortBase()};
  return ports;
}
std::string LcmUrl() { return Ports().LcmUrl(); }
std::string EcuBus() { return Ports().EcuBus(); }

std::string WriteConfig(const std::string& name, double state_rate_hz, const std::string& can_url = Ports().DaemonBus(),
                        const std::string& dbc = Source("config/can/vehicle.dbc")) {
  return velbench::testing::WriteDaemonConfig(name, LcmUrl(), state_rate_hz, can_url, dbc);
}

// velbenchd in batch use: one maneuver from its start, then exit (--auto-start; without it the
// daemon is a server waiting for `velbench bench start`, tests/integration/daemon_lifecycle_test.cpp).
std::vector<std::string> Daemon(const std::string& config, const std::vector<std::string>& extra) {
  std::vector<std::string> a = {VELBENCHD, "--config", config, "--auto-start"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

bool Running(Telemetry& tm) {
  return tm.WaitFor([&] { return !tm.statuses.empty(); }, 10.0);
}

// A WLTC class-1 minute played by ecu-sim in lockstep: the bench tracks the car.
TEST(Hil, TrackingDuringAManeuverInLockstep) {
  Telemetry tm(Ports().RecorderUrl());
  ASSERT_TRUE(tm.good());
  const std::string cfg = WriteConfig("track", 100.0);
  Child daemon(Daemon(cfg, {"--clock", "sim", "--json"}), Temp("track_daemon.out"));
  ASSERT_TRUE(Running(tm)) << daemon.output();
  Child ecu({VELBENCH_CLI, "ecu-sim", "--cycle", "wltc_class1", "--duration", "60", "--bus", EcuBus(), "--clock", "sim",
             "--speed", "20"},
            Temp("track_ecu.out"));
  EXPECT_EQ(ecu.Wait(60.0), 0) << ecu.output();
  ASSERT_EQ(daemon.Wait(30.0), 0) << daemon.output();
  // No heap allocation on the loop thread after its start (velbenchd counts them).
  const std::string out = daemon.output();
  const auto json = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_EQ(json["loop_allocations"].get<long long>(), 0) << out;
  ASSERT_TRUE(tm.WaitFor([&] { return !tm.summaries.empty(); }, 5.0));
  std::lock_guard<std::mutex> lock(tm.m_);
  const auto& s = tm.summaries.back();
  EXPECT_EQ(std::string(s.exit_reason), "end of maneuver (SIM_Clock)");
  EXPECT_NEAR(s.duration_s, 60.0, 0.2);
  EXPECT_LT(s.speed_rmse_rad_s[0], 0.1);
  EXPECT_LT(s.speed_rmse_rad_s[1], 0.1);
  EXPECT_GT(s.energy_j, 0.0);
  // The states: the car moved, the hubs followed, the sequence has no gaps.
  ASSERT_GT(tm.states.size(), 5000u);
  double max_w = 0.0;
  for (std::size_t i = 1; i < tm.states.size(); ++i) {
    EXPECT_EQ(tm.states[i].seq, tm.states[i - 1].seq + 1);
    max_w = std::max(max_w, tm.states[i].omega_ref_rad_s[0]);
    EXPECT_NEAR(tm.states[i].omega_hub_rad_s[0], tm.states[i].omega_ref_rad_s[0], 1.0);
  }
  EXPECT_GT(max_w, 10.0);  // class 1 reaches ~50 km/h in its first minute
  EXPECT_EQ(tm.statuses.back().state, velbench::bench_status_t::FINISHED);
}

// CAN silence: ecu-sim stops the pedal/torque frames at 5 s but keeps the clock. The watchdog
// trips within the 50 ms timeout plus one period after the last frame (lockstep).
TEST(Hil, WatchdogTripsOnCanSilence) {
  Telemetry tm(Ports().RecorderUrl());
  const std::string cfg = WriteConfig("watchdog", 1000.0);
  Child daemon(Daemon(cfg, {"--clock", "sim"}), Temp("wd_daemon.out"));
  ASSERT_TRUE(Running(tm)) << daemon.output();
  Child ecu({VELBENCH_CLI, "ecu-sim", "--cycle", "wltc_class1", "--duration", "8", "--silence-after", "5", "--bus",
             EcuBus(), "--clock", "sim", "--speed", "4"},
            Temp("wd_ecu.out"));
  EXPECT_EQ(ecu.Wait(60.0), 0) << ecu.output();
  ASSERT_EQ(daemon.Wait(30.0), 4) << daemon.output();  // exit 4: the run ended in the safe state
  ASSERT_TRUE(tm.WaitFor([&] { return !tm.summaries.empty(); }, 5.0));
  std::lock_guard<std::mutex> lock(tm.m_);
  double trip_t = -1.0;
  for (const auto& in : tm.inputs) {
    if (in.watchdog_tripped) {
      trip_t = static_cast<double>(in.utime) * 1e-6;
      EXPECT_GT(in.age_s[0], 0.05);  // the pedal's age when it tripped
      break;
    }
    EXPECT_LE(in.age_s[0], 0.05 + 1e-9);
  }
  ASSERT_GT(trip_t, 0.0) << "no watchdog trip seen";
  const double last_frame = 4.99;  // ecu-sim's last pedal tick before 5 s
  EXPECT_GE(trip_t, last_frame + 0.05 - 1e-6);
  EXPECT_LE(trip_t, last_frame + 0.05 + 1e-4 + 1e-3 + 1e-6);  // timeout + one period (+ the 1 kHz sampling)
  EXPECT_EQ(std::string(tm.summaries.back().exit_reason), "safe state: CAN watchdog");
  // Safe state: machine moments ramp to zero, the powertrain moment command is zero.
  const auto& last = tm.states.back();
  EXPECT_EQ(last.machine_moment_nm[0], 0.0);
  EXPECT_EQ(last.machine_moment_nm[1], 0.0);
  EXPECT_EQ(last.drive_moment_nm, 0.0);
  EXPECT_EQ(tm.statuses.back().state, velbench::bench_status_t::TRIPPED);
}

// SIGTERM on the real clock (no car on the bus: the watchdog is not armed): controlled ramp-down,
// summary, exit 0.
TEST(Hil, CleanShutdownOnSigterm) {
  Telemetry tm(Ports().RecorderUrl());
  const std::string cfg = WriteConfig("shutdown", 100.0);
  Child daemon(Daemon(cfg, {}), Temp("stop_daemon.out"));
  ASSERT_TRUE(Running(tm)) << daemon.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  daemon.Signal(SIGTERM);
  ASSERT_EQ(daemon.Wait(10.0), 0) << daemon.output();
  const std::string out = daemon.output();
  EXPECT_NE(out.find("stopped (signal)"), std::string::npos) << out;
  EXPECT_NE(out.find("wake-up latency"), std::string::npos) << out;
  ASSERT_TRUE(tm.WaitFor([&] { return !tm.summaries.empty(); }, 5.0));
  std::lock_guard<std::mutex> lock(tm.m_);
  EXPECT_EQ(tm.statuses.back().state, velbench::bench_status_t::STOPPED);
}

// Start-up errors are clear and early: a malformed DBC, an unknown transport, a CAN port in use,
// a bad LCM URL — exit 2 with the reason.
TEST(Hil, StartupErrorsAreClear) {
  const std::string bad_dbc = Temp("bad.dbc");
  std::ofstream(bad_dbc)
      << "VERSION \"\"\n\nBO_ 256 VCU_Pedal: 8 VCU\n SG_ AccelPedalPos : 0|16@1+ (0.1,0 [0|100] \"%\" BENCH\n";
  struct Case {
    std::string name, config;
    std::vector<std::string> extra;
    std::string expect;
  };
  int busy = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(PortBase() + 2));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(busy, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::vector<Case> cases = {
      {"dbc", WriteConfig("e_dbc", 100.0, Ports().DaemonBus(), bad_dbc), {}, bad_dbc + ":4:"},
      {"transport", WriteConfig("e_url", 100.0, "carrier-pigeon:coop1"), {}, "unknown CAN transport"},
      {"port",
       WriteConfig("e_port", 100.0, "udp:listen=127.0.0.1:" + std::to_string(PortBase() + 2) + ",peer=127.0.0.1:9"),
       {},
       "Address already in use"},
      {"lcm", WriteConfig("e_lcm", 100.0), {"--lcm-url", "udpm://239.255.76.67:99999?ttl=0"}, "LCM"},
  };
  for (const auto& c : cases) {
    Child d(Daemon(c.config, c.extra), Temp("e_" + c.name + ".out"));
    EXPECT_EQ(d.Wait(10.0), 2) << c.name << ": " << d.output();
    EXPECT_NE(d.output().find(c.expect), std::string::npos) << c.name << ": " << d.output();
  }
  close(busy);
}

// A candump log written by python-can (can.CanutilsLogWriter) replays through velbenchd.
TEST(Hil, PythonCanLogReplaysThroughTheDaemon) {
  const std::string log = Temp("python_can.log");
  const std::string cmd = "python3 " + Source("tests/integration/write_pedal_log.py") + " " + log + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());  // NOLINT(concurrency-mt-unsafe): the test thread alone
  if (WIFEXITED(rc) && WEXITSTATUS(rc) == 77) GTEST_SKIP() << "python-can not installed";
  ASSERT_EQ(rc, 0);
  Telemetry tm(Ports().RecorderUrl());
  const std::string cfg = WriteConfig("log", 100.0, "log:" + log + "?fast");
  Child daemon(Daemon(cfg, {"--clock", "sim", "--json"}), Temp("log_daemon.out"));
  ASSERT_EQ(daemon.Wait(60.0), 0) << daemon.output();
  const std::string out = daemon.output();
  EXPECT_NE(out.find("\"exit_reason\": \"end of the CAN log\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"malformed\": 0"), std::string::npos) << out;
  ASSERT_TRUE(tm.WaitFor([&] { return !tm.summaries.empty(); }, 5.0));
  std::lock_guard<std::mutex> lock(tm.m_);
  EXPECT_NEAR(tm.summaries.back().duration_s, 10.0, 0.2);
  double max_speed = 0.0;
  for (const auto& s : tm.states) max_speed = std::max(max_speed, s.vehicle_speed_m_s);
  EXPECT_GT(max_speed, 2.0);  // the logged pedal drove the virtual car
  std::filesystem::remove(log);
}

// lcm-logger (liblcm-bin) records the daemon's channels; the log decodes with the generated types.
TEST(Hil, LcmLoggerRecordsTheDaemonChannels) {
  const std::string lcm_log = Temp("logger.lcmlog");
  // lcm-logger 1.3.1 takes only the long form of the URL option (its -l is missing from getopt).
  Child logger({"/usr/bin/lcm-logger", "-f", "--lcm-url=" + LcmUrl(), lcm_log}, Temp("logger.out"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Telemetry tm(Ports().RecorderUrl());
  const std::string cfg = WriteConfig("logger", 100.0);
  Child daemon(Daemon(cfg, {"--clock", "sim"}), Temp("logger_daemon.out"));
  ASSERT_TRUE(Running(tm)) << daemon.output();
  Child ecu({VELBENCH_CLI, "ecu-sim", "--cycle", "wltc_class1", "--duration", "5", "--bus", EcuBus(), "--clock", "sim",
             "--speed", "10"},
            Temp("logger_ecu.out"));
  EXPECT_EQ(ecu.Wait(30.0), 0) << ecu.output();
  ASSERT_EQ(daemon.Wait(30.0), 0) << daemon.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  logger.Signal(SIGINT);
  EXPECT_EQ(logger.Wait(10.0), 0) << logger.output();
  lcm::LogFile log(lcm_log, "r");
  ASSERT_TRUE(log.good());
  long long states = 0, summaries = 0, decoded_other = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel == "VELBENCH_STATE") {
      velbench::bench_state_t m;
      ASSERT_GE(m.decode(ev->data, 0, ev->datalen), 0);
      ++states;
    } else if (ev->channel == "VELBENCH_SUMMARY") {
      velbench::run_summary_t m;
      ASSERT_GE(m.decode(ev->data, 0, ev->datalen), 0);
      ++summaries;
    } else if (ev->channel == "VELBENCH_ENERGY") {
      velbench::energy_state_t m;
      ASSERT_GE(m.decode(ev->data, 0, ev->datalen), 0);
      ++decoded_other;
    } else if (ev->channel == "VELBENCH_CONTROLLER") {
      velbench::controller_status_t m;
      ASSERT_GE(m.decode(ev->data, 0, ev->datalen), 0);
      ++decoded_other;
    }
  }
  EXPECT_GT(states, 400);
  EXPECT_EQ(summaries, 1);
  EXPECT_GT(decoded_other, 800);
  std::filesystem::remove(lcm_log);
}

// SocketCAN: the transport exists and compiles; on a kernel without CAN the daemon says so.
TEST(Hil, SocketCanSkipsWithoutKernelSupport) {
  const std::string cfg = WriteConfig("socketcan", 100.0, "socketcan:vcan0");
  Child d(Daemon(cfg, {}), Temp("socketcan.out"));
  const int status = d.Wait(10.0);
  const std::string out = d.output();
  if (out.find("no SocketCAN support") != std::string::npos) {
    EXPECT_EQ(status, 2);
    GTEST_SKIP() << "this kernel has no SocketCAN: " << out;
  }
  // With SocketCAN but no vcan0 the error names the interface; with vcan0 the daemon runs.
  if (status == 2) {
    EXPECT_NE(out.find("vcan0"), std::string::npos) << out;
  } else {
    d.Signal(SIGTERM);
  }
}

}  // namespace
