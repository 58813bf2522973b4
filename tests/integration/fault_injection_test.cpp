// SPDX-License-Identifier: Apache-2.0
// Fault injection at velbenchd's inputs (issue 17 item 5), with velbenchd and `velbench ecu-sim`
// as processes in lockstep simulated time over the UDP CAN bus on loopback (hil_support.hpp):
//
//  - HostileDatagrams: 100,000 malformed datagrams of fourteen kinds at the daemon's CAN port
//    while a maneuver runs, in bursts between lockstep periods; each burst is counted in full
//    (can_inputs_t.malformed) before the next, the summary and the status count every one, and
//    the run's results (--json summary, run_summary_t) are those of the clean run, field by field.
//  - Out-of-range CAN signals: a candump log with the car's frames at extreme raw values (the
//    vehicle DBC's signals are integers: no NaN or infinity can come over the wire), replayed in
//    lockstep: clamped into the DBC's range and counted, no NaN in any published state.
//
// Ports 53000-60499 from the pid (hil_test 20000-40004, daemon_lifecycle_test 10000-19999,
// drive_hil 50100-52999, golden 61000+). Every child is bounded in time and killed at the end.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "hil_support.hpp"
#include "velbench/can/can_bus.hpp"
#include "velbench/can/frame_encoder.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"

namespace {

using velbench::testing::Child;
using velbench::testing::Clock;
using velbench::testing::HilPorts;
using velbench::testing::Source;
using velbench::testing::Telemetry;
using velbench::testing::Temp;
using Datagram = std::vector<std::uint8_t>;

const HilPorts& Ports() {
  static const HilPorts ports{53000 + static_cast<int>(::getpid() % 1500) * 5};
  return ports;
}

// --- the hostile datagrams (cannelloni version 2, docs/can.md "UDP") --------------------------

constexpr std::uint32_t kPedalId = 0x100;  // VCU_Pedal (config/can/vehicle.dbc)

Datagram Header(std::uint16_t count, std::uint8_t version = 2, std::uint8_t op_code = 0) {
  return {version, op_code, 0x5A, static_cast<std::uint8_t>(count >> 8), static_cast<std::uint8_t>(count)};
}
Datagram& Frame(Datagram& d, std::uint32_t id, std::uint8_t len_byte, std::size_t data_bytes) {
  for (int shift = 24; shift >= 0; shift -= 8) d.push_back(static_cast<std::uint8_t>(id >> shift));
  d.push_back(len_byte);
  d.insert(d.end(), data_bytes, std::uint8_t{0xFF});  // a pedal at 6553.5 % if it were applied
  return d;
}

// A kind of malformed datagram: made by `make`, sent `per_burst` at a time from the loopback
// host (another port than the car's: the bus accepts any port of its peer's host), or from
// 127.0.0.2 (another host) when `foreign_host`.
struct HostileKind {
  std::string name;
  Datagram (*make)(std::mt19937& rng);
  int per_burst;
  bool foreign_host = false;
};

Datagram Garbage(std::mt19937& rng) {
  Datagram d(1 + rng() % 600);
  for (auto& b : d) b = static_cast<std::uint8_t>(rng());
  if (d[0] == 2) d[0] = 0xA5;  // any first byte but version 2
  return d;
}

// 16 rounds of one burst per kind: 16 x (13 x 480 + 10) = 100,000 datagrams.
constexpr int kRounds = 16;
const std::vector<HostileKind>& HostileKinds() {
  static const std::vector<HostileKind> kinds = {
      {"empty", [](std::mt19937&) { return Datagram{}; }, 480},
      {"truncated header",
       [](std::mt19937&) {
         return Datagram{2, 0, 1};
       },
       480},
      {"bad version",
       [](std::mt19937&) {
         auto d = Header(1, 1);
         return Frame(d, kPedalId, 8, 8);
       },
       480},
      {"op code not DATA",
       [](std::mt19937&) {
         auto d = Header(1, 2, 1);
         return Frame(d, kPedalId, 8, 8);
       },
       480},
      {"count above its frames",
       [](std::mt19937&) {
         auto d = Header(2);
         return Frame(d, kPedalId, 8, 8);
       },
       480},
      {"bytes after its count",
       [](std::mt19937&) {
         auto d = Header(1);
         Frame(d, kPedalId, 8, 8);
         return Frame(d, kPedalId, 8, 8);
       },
       480},
      {"classic len 9",
       [](std::mt19937&) {
         auto d = Header(1);
         return Frame(d, kPedalId, 9, 9);
       },
       480},
      {"data cut short",
       [](std::mt19937&) {
         auto d = Header(1);
         return Frame(d, kPedalId, 8, 3);
       },
       480},
      {"11-bit id beyond 0x7FF",
       [](std::mt19937&) {
         auto d = Header(1);
         return Frame(d, 0x7FF + 1, 8, 8);
       },
       480},
      {"CAN FD frame (skipped)",
       [](std::mt19937&) {
         auto d = Header(1);
         return Frame(d, kPedalId, 0x80 | 8, 9);
       },
       480},
      {"CAN FD len 65",
       [](std::mt19937&) {
         auto d = Header(1);
         return Frame(d, kPedalId, 0x80 | 65, 66);
       },
       480},
      {"garbage", Garbage, 480},
      {"oversize (65507 bytes, count 65535)",
       [](std::mt19937&) {
         auto d = Header(0xFFFF);
         while (d.size() + 5 <= 65507) Frame(d, kPedalId, 0, 0);
         d.resize(65507, 0);
         return d;
       },
       10},
      {"well formed from 127.0.0.2",
       [](std::mt19937&) {
         auto d = Header(1);
         return Frame(d, kPedalId, 8, 8);
       },
       480, true},
  };
  return kinds;
}

// A plain UDP socket bound to `host` (kernel-chosen port) that sends to the daemon's CAN port.
class HostileSender {
 public:
  explicit HostileSender(const char* host) : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    ::inet_pton(AF_INET, host, &a.sin_addr);
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  }
  ~HostileSender() { ::close(fd_); }
  HostileSender(const HostileSender&) = delete;
  HostileSender& operator=(const HostileSender&) = delete;
  bool bound() const { return bound_; }
  bool SendTo(int port, const Datagram& d) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    return ::sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
           static_cast<ssize_t>(d.size());
  }

 private:
  int fd_;
  bool bound_ = false;
};

// --- the runs --------------------------------------------------------------------------------

// The figures of run_summary_t (VELBENCH_SUMMARY) that do not depend on the wall clock.
struct LcmSummary {
  long long steps = 0;
  double duration_s = 0.0, energy_j = 0.0, speed_rmse_rad_s[2] = {0.0, 0.0}, drive_moment_rmse_nm = 0.0;
  std::string exit_reason;
  bool operator==(const LcmSummary&) const = default;
};

struct RunResult {
  std::string summary;  ///< the daemon's --json summary (its text: nlohmann::json may throw on a move)
  LcmSummary lcm_summary;
  long long status_malformed = -1;  ///< the last bench_status_t.malformed_frames
  std::map<std::string, long long> counted_by_kind;
};

// Sends every kind's bursts while the maneuver runs; after each burst waits (at most 5 s) until
// the daemon's can_inputs_t.malformed has counted it in full. Returns the count seen per kind.
std::map<std::string, long long> SendHostileBursts(Telemetry& tm) {
  HostileSender local("127.0.0.1"), foreign("127.0.0.2");
  EXPECT_TRUE(local.bound() && foreign.bound());
  std::mt19937 rng(17);
  std::map<std::string, long long> counted;
  long long sent = 0;
  for (int round = 0; round < kRounds; ++round) {
    for (const HostileKind& kind : HostileKinds()) {
      const long long before = sent;
      for (int i = 0; i < kind.per_burst; ++i) {
        if ((kind.foreign_host ? foreign : local).SendTo(Ports().base, kind.make(rng))) ++sent;
      }
      long long seen = -1;
      tm.WaitFor(
          [&] {
            seen = tm.inputs.empty() ? -1 : tm.inputs.back().malformed;
            return seen >= sent;
          },
          5.0);
      counted[kind.name] += std::min(seen, sent) - before;
      if (seen != sent) {
        ADD_FAILURE() << kind.name << " burst of round " << round << ": " << seen << " counted, " << sent << " sent";
        return counted;
      }
    }
  }
  return counted;
}

RunResult RunManeuver(const std::string& name, bool hostile) {
  Telemetry tm(Ports().RecorderUrl());
  EXPECT_TRUE(tm.good());
  const std::string cfg = velbench::testing::WriteDaemonConfig(name, Ports().LcmUrl(), 100.0, Ports().DaemonBus());
  Child daemon({VELBENCHD, "--config", cfg, "--auto-start", "--clock", "sim", "--json"}, Temp(name + "_daemon.out"));
  RunResult r;
  if (!tm.WaitFor([&] { return !tm.statuses.empty(); }, 10.0)) {
    ADD_FAILURE() << "velbenchd did not start: " << daemon.output();
    return r;
  }
  Child ecu({VELBENCH_CLI, "ecu-sim", "--cycle", "wltc_class1", "--duration", "30", "--bus", Ports().EcuBus(),
             "--clock", "sim", "--speed", "3"},
            Temp(name + "_ecu.out"));
  if (hostile) {
    EXPECT_TRUE(tm.WaitFor([&] { return !tm.inputs.empty() && tm.inputs.back().frames > 0; }, 10.0));
    r.counted_by_kind = SendHostileBursts(tm);
  }
  EXPECT_EQ(ecu.Wait(60.0), 0) << ecu.output();
  EXPECT_EQ(daemon.Wait(30.0), 0) << daemon.output();
  const std::string out = daemon.output();
  r.summary = out.substr(std::min(out.find('{'), out.size()));
  // The summary comes first, then the maneuver's last status (FINISHED).
  EXPECT_TRUE(tm.WaitFor(
      [&] {
        return !tm.summaries.empty() && !tm.statuses.empty() &&
               tm.statuses.back().state == velbench::bench_status_t::FINISHED;
      },
      5.0));
  std::lock_guard<std::mutex> lock(tm.m_);
  if (!tm.summaries.empty()) {
    const velbench::run_summary_t& s = tm.summaries.back();
    r.lcm_summary = {
        s.steps,      s.duration_s, s.energy_j, {s.speed_rmse_rad_s[0], s.speed_rmse_rad_s[1]}, s.drive_moment_rmse_nm,
        s.exit_reason};
  }
  if (!tm.statuses.empty()) r.status_malformed = tm.statuses.back().malformed_frames;
  return r;
}

// The deterministic part of a --json summary: without wall-clock and host figures.
nlohmann::json Deterministic(nlohmann::json s) {
  for (const char* key : {"compute_us", "wakeup_us", "lcm", "warnings"}) s.erase(key);
  return s;
}

TEST(FaultInjection, HostileDatagramsAreCountedAndChangeNoResult) {
  const auto start = Clock::now();
  const RunResult clean = RunManeuver("clean", false);
  const RunResult hostile = RunManeuver("hostile", true);
  long long expected_total = 0;
  for (const HostileKind& kind : HostileKinds()) {
    const long long expected = static_cast<long long>(kind.per_burst) * kRounds;
    expected_total += expected;
    EXPECT_EQ(hostile.counted_by_kind.count(kind.name) ? hostile.counted_by_kind.at(kind.name) : 0, expected)
        << kind.name;
  }
  ASSERT_EQ(expected_total, 100000);
  const nlohmann::json clean_summary = nlohmann::json::parse(clean.summary),
                       hostile_summary = nlohmann::json::parse(hostile.summary);
  ASSERT_EQ(clean_summary["can"]["malformed"], 0) << clean.summary;
  EXPECT_EQ(hostile_summary["can"]["malformed"], expected_total) << hostile.summary;
  EXPECT_EQ(hostile.status_malformed, expected_total);
  // Everything else is the clean run's, bit for bit (the car's frames all arrived and were
  // applied at the same periods; no hostile frame reached a signal).
  nlohmann::json want = Deterministic(clean_summary), got = Deterministic(hostile_summary);
  got["can"]["malformed"] = want["can"]["malformed"];
  EXPECT_EQ(got, want) << "hostile: " << got.dump(1) << "\nclean: " << want.dump(1);
  EXPECT_GT(want["can"]["frames"].get<long long>(), 4000);
  EXPECT_TRUE(hostile.lcm_summary == clean.lcm_summary) << "run_summary_t differs";
  EXPECT_EQ(clean.lcm_summary.exit_reason, "end of maneuver (SIM_Clock)");
  EXPECT_GT(clean.lcm_summary.steps, 0);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_LT(wall_s, 45.0);
  std::printf("[fault-injection] 100000 hostile datagrams, two runs: %.1f s of wall time\n", wall_s);
}

// --- out-of-range CAN signals through the daemon ---------------------------------------------

// No NaN, infinity or null (nlohmann writes NaN as null) anywhere in a JSON value.
bool AllFinite(const nlohmann::json& j) {
  if (j.is_null()) return false;
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& item : j) {
      if (!AllFinite(item)) return false;
    }
  }
  return true;
}

// A candump log of the car (100 Hz, 5 s: pedal 20 %, brake 0, motor 50 N*m at 300 rpm, 10 km/h)
// in which every signal the daemon reads sits at an extreme raw value from 2 s to 3 s (the
// encoder clamps to the raw range: +-1e9 writes 0xFFFF, 32767 or -32768). Returns the number
// of out-of-range values in it.
long long WriteExtremeCarLog(const std::string& path) {
  const velbench::io::DbcDatabase dbc = velbench::io::LoadDbc(Source("config/can/vehicle.dbc"));
  velbench::can::FrameEncoder pedal(dbc, "VCU_Pedal"), motor(dbc, "VCU_Motor"), car(dbc, "VCU_Vehicle");
  std::ofstream out(path);
  long long bad_values = 0;
  for (int k = 0; k <= 500; ++k) {
    const double t = k * 0.01;
    const bool bad = t >= 2.0 - 1e-9 && t < 3.0 - 1e-9;
    const double hi = bad ? 1e9 : 0.0, lo = bad ? -1e9 : 0.0;
    const can_frame frames[] = {pedal.Set("AccelPedalPos", bad ? hi : 20.0).Set("BrakePressure", bad ? hi : 0.0).Take(),
                                motor.Set("MotorTorqueReq", bad ? lo : 50.0)
                                    .Set("MotorTorqueAct", bad ? hi : 50.0)
                                    .Set("MotorSpeed", bad ? lo : 300.0)
                                    .Take(),
                                car.Set("VehicleSpeed", bad ? hi : 10.0).Take()};
    for (const can_frame& f : frames) {
      out << velbench::io::FormatCandumpLine(velbench::can::FromLinuxFrame(f, t), "can0") << '\n';
    }
    bad_values += bad ? 6 : 0;
  }
  return bad_values;
}

// Every CAN signal the daemon reads at its extreme for a second of a lockstep replay: clamped
// into the DBC's range and counted in the summary, and no NaN in any published state, input
// message or summary.
TEST(FaultInjection, ExtremeCanSignalsAreClampedCountedAndPublishNoNaN) {
  const std::string log = Temp("extreme.log");
  const long long bad_values = WriteExtremeCarLog(log);
  ASSERT_EQ(bad_values, 600);
  Telemetry tm(Ports().RecorderUrl());
  const std::string cfg =
      velbench::testing::WriteDaemonConfig("extreme", Ports().LcmUrl(), 1000.0, "log:" + log + "?fast");
  Child daemon({VELBENCHD, "--config", cfg, "--auto-start", "--clock", "sim", "--json"}, Temp("extreme_daemon.out"));
  const int exit_code = daemon.Wait(60.0);
  const std::string out = daemon.output();
  ASSERT_TRUE(exit_code == 0 || exit_code == 4) << out;
  const auto summary = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_EQ(summary["can"]["out_of_range"], bad_values) << summary.dump(1);
  EXPECT_EQ(summary["can"]["malformed"], 0);
  EXPECT_FALSE(summary["can"]["watchdog_tripped"].get<bool>());
  EXPECT_TRUE(AllFinite(summary)) << summary.dump(1);
  ASSERT_TRUE(tm.WaitFor([&] { return !tm.summaries.empty(); }, 5.0));
  std::lock_guard<std::mutex> lock(tm.m_);
  const velbench::run_summary_t& s = tm.summaries.back();
  for (double v : {s.duration_s, s.energy_j, s.speed_rmse_rad_s[0], s.speed_rmse_rad_s[1], s.drive_moment_rmse_nm}) {
    EXPECT_TRUE(std::isfinite(v)) << v;
  }
  ASSERT_GT(tm.states.size(), 4000u);
  for (const auto& st : tm.states) {
    for (double v : {st.omega_ref_rad_s[0], st.omega_ref_rad_s[1], st.omega_hub_rad_s[0], st.omega_hub_rad_s[1],
                     st.omega_machine_rad_s[0], st.omega_machine_rad_s[1], st.machine_moment_nm[0],
                     st.machine_moment_nm[1], st.hub_moment_nm[0], st.hub_moment_nm[1], st.drive_moment_ref_nm,
                     st.drive_moment_nm, st.brake_moment_nm, st.vehicle_speed_m_s, st.pedal}) {
      ASSERT_TRUE(std::isfinite(v)) << "state " << st.seq;
    }
  }
  double max_pedal = 0.0, min_torque = 0.0, max_brake = 0.0;
  for (const auto& in : tm.inputs) {
    for (double v : {in.accel_pedal_pct, in.brake_pressure_bar, in.motor_torque_req_nm, in.motor_torque_act_nm,
                     in.motor_speed_rpm, in.vehicle_speed_kmh}) {
      ASSERT_TRUE(std::isfinite(v)) << "can_inputs " << in.seq;
    }
    max_pedal = std::max(max_pedal, in.accel_pedal_pct);
    max_brake = std::max(max_brake, in.brake_pressure_bar);
    min_torque = std::min(min_torque, in.motor_torque_req_nm);
  }
  // The extremes as the daemon read them: the DBC's bounds.
  EXPECT_EQ(max_pedal, 100.0);
  EXPECT_EQ(max_brake, 200.0);
  EXPECT_EQ(min_torque, -1000.0);
  std::printf("[fault-injection] extreme CAN signals: exit %d, %s, trip_reason '%s'\n", exit_code,
              summary["exit_reason"].get<std::string>().c_str(), summary["trip_reason"].get<std::string>().c_str());
  std::filesystem::remove(log);
}

}  // namespace
