// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/lcm_log_writer.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>
#include <velbench/bench_state_t.hpp>
#include <velbench/bench_status_t.hpp>
#include <velbench/energy_state_t.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace velbench::io {
namespace {

std::string TempLog(const std::string& tag) {
  return (std::filesystem::temp_directory_path() /
          ("velbench_lcm_" + tag + "_" + std::to_string(::getpid()) + ".lcmlog"))
      .string();
}

bench_state_t State(int i) {
  bench_state_t s{};
  s.utime = std::int64_t{1000} * i;
  s.step = i;
  for (int w = 0; w < 2; ++w) {
    s.omega_ref_rad_s[w] = 10.0 * i + w;
    s.omega_hub_rad_s[w] = 10.0 * i + w + 0.25;
    s.omega_machine_rad_s[w] = 10.0 * i + w + 0.5;
    s.machine_moment_nm[w] = -1.5 * i - w;
    s.hub_moment_nm[w] = 2.5 * i + w;
  }
  s.drive_moment_ref_nm = 100.0 + i;
  s.drive_moment_nm = 99.0 + i;
  s.brake_moment_nm = 0.125 * i;
  s.vehicle_speed_m_s = 0.01 * i;
  s.pedal = (i % 101) / 100.0;
  return s;
}

energy_state_t Energy(int i) {
  energy_state_t e{};
  e.utime = std::int64_t{1000} * i;
  e.soc = 0.9 - 1e-4 * i;
  e.battery_voltage_v = 400.0 - 0.01 * i;
  e.battery_current_a = 0.5 * i;
  e.battery_power_w = e.battery_voltage_v * e.battery_current_a;
  e.energy_j = 3.0 * i;
  e.mech_power_w = 0.9 * e.battery_power_w;
  e.distance_m = 0.02 * i;
  return e;
}

bench_status_t Status(int i) {
  bench_status_t s{};
  s.utime = std::int64_t{1000} * i;
  s.state = i == 0 ? bench_status_t::IDLE : bench_status_t::RUNNING;
  s.message = "step " + std::to_string(i);
  s.malformed_frames = i / 7;
  s.overruns = i / 13;
  return s;
}

template <class Msg>
Msg Decode(const lcm::LogEvent& ev) {
  Msg m;
  EXPECT_EQ(m.decode(ev.data, 0, ev.datalen), ev.datalen) << "event " << ev.eventnum << " on " << ev.channel;
  return m;
}

TEST(LcmLogWriter, WritesEventsThatLcmLogFileReadsBackInOrder) {
  const std::string path = TempLog("roundtrip");
  constexpr int kSteps = 300;
  {
    LcmLogWriter log(path);
    for (int i = 0; i < kSteps; ++i) {
      const std::int64_t t = std::int64_t{1000} * i;
      log.Write(kStateChannel, t, State(i));
      if (i % 2 == 0) log.Write(kEnergyChannel, t, Energy(i));
      if (i % 10 == 0) log.Write(kStatusChannel, t, Status(i));
      if (i == kSteps / 2) log.Flush();
    }
    bench_status_t done = Status(kSteps);
    done.state = bench_status_t::FINISHED;
    done.message = "finished";
    log.Write(kStatusChannel, std::int64_t{1000} * kSteps, done);
    EXPECT_EQ(log.events(), kSteps + kSteps / 2 + kSteps / 10 + 1);
    log.Close();
    log.Close();  // idempotent
    EXPECT_FALSE(log.is_open());
    EXPECT_EQ(log.events(), kSteps + kSteps / 2 + kSteps / 10 + 1);
    EXPECT_THROW(log.Write(kStateChannel, 0, State(0)), std::logic_error);
  }

  lcm::LogFile in(path, "r");
  ASSERT_TRUE(in.good());
  long long n = 0, states = 0, energies = 0, statuses = 0;
  std::int64_t last_t = -1;
  bench_status_t last_status{};
  while (const lcm::LogEvent* ev = in.readNextEvent()) {
    EXPECT_EQ(ev->eventnum, n);
    EXPECT_GE(ev->timestamp, last_t);
    last_t = ev->timestamp;
    const int i = static_cast<int>(ev->timestamp / 1000);
    if (ev->channel == kStateChannel) {
      const auto s = Decode<bench_state_t>(*ev);
      const auto want = State(i);
      EXPECT_EQ(s.utime, ev->timestamp);
      EXPECT_EQ(s.step, i);
      EXPECT_EQ(s.omega_ref_rad_s[1], want.omega_ref_rad_s[1]);
      EXPECT_EQ(s.omega_hub_rad_s[0], want.omega_hub_rad_s[0]);
      EXPECT_EQ(s.omega_machine_rad_s[1], want.omega_machine_rad_s[1]);
      EXPECT_EQ(s.machine_moment_nm[1], want.machine_moment_nm[1]);
      EXPECT_EQ(s.hub_moment_nm[0], want.hub_moment_nm[0]);
      EXPECT_EQ(s.drive_moment_ref_nm, want.drive_moment_ref_nm);
      EXPECT_EQ(s.drive_moment_nm, want.drive_moment_nm);
      EXPECT_EQ(s.brake_moment_nm, want.brake_moment_nm);
      EXPECT_EQ(s.vehicle_speed_m_s, want.vehicle_speed_m_s);
      EXPECT_EQ(s.pedal, want.pedal);
      ++states;
    } else if (ev->channel == kEnergyChannel) {
      const auto e = Decode<energy_state_t>(*ev);
      const auto want = Energy(i);
      EXPECT_EQ(i % 2, 0);
      EXPECT_EQ(e.utime, ev->timestamp);
      EXPECT_EQ(e.soc, want.soc);
      EXPECT_EQ(e.battery_voltage_v, want.battery_voltage_v);
      EXPECT_EQ(e.battery_current_a, want.battery_current_a);
      EXPECT_EQ(e.battery_power_w, want.battery_power_w);
      EXPECT_EQ(e.energy_j, want.energy_j);
      EXPECT_EQ(e.mech_power_w, want.mech_power_w);
      EXPECT_EQ(e.distance_m, want.distance_m);
      ++energies;
    } else if (ev->channel == kStatusChannel) {
      last_status = Decode<bench_status_t>(*ev);
      EXPECT_EQ(last_status.utime, ev->timestamp);
      if (i < kSteps) {
        EXPECT_EQ(last_status.message, "step " + std::to_string(i));
        EXPECT_EQ(last_status.malformed_frames, i / 7);
        EXPECT_EQ(last_status.overruns, i / 13);
      }
      ++statuses;
    } else {
      ADD_FAILURE() << "unexpected channel " << ev->channel;
    }
    ++n;
  }
  EXPECT_EQ(states, kSteps);
  EXPECT_EQ(energies, kSteps / 2);
  EXPECT_EQ(statuses, kSteps / 10 + 1);
  EXPECT_EQ(n, kSteps + kSteps / 2 + kSteps / 10 + 1);
  EXPECT_EQ(last_status.state, bench_status_t::FINISHED);
  EXPECT_EQ(last_status.message, "finished");
  EXPECT_EQ(last_t, std::int64_t{1000} * kSteps);
  std::filesystem::remove(path);
}

TEST(LcmLogWriter, UnopenablePathNamesPathAndReason) {
  const std::string path = "/nonexistent-velbench-dir/run.lcmlog";
  try {
    LcmLogWriter log(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST(LcmLogWriter, RejectsChannelNamesLcmReadersCannotRead) {
  const std::string path = TempLog("channel");
  LcmLogWriter log(path);
  EXPECT_THROW(log.Write("", 0, Status(0)), std::invalid_argument);
  EXPECT_THROW(log.Write(std::string(1000, 'x'), 0, Status(0)), std::invalid_argument);
  log.Write(std::string(999, 'x'), 0, Status(0));
  EXPECT_EQ(log.events(), 1);
  log.Close();
  lcm::LogFile in(path, "r");
  const lcm::LogEvent* ev = in.readNextEvent();
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(ev->channel.size(), 999u);
  std::filesystem::remove(path);
}

TEST(LcmLogWriter, TornTailIsIgnoredByTheReader) {
  // What a crash between flushes can leave: a record cut in the middle.
  const std::string path = TempLog("torn");
  {
    LcmLogWriter log(path);
    for (int i = 0; i < 10; ++i) log.Write(kStateChannel, i, State(i));
  }
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 17);
  lcm::LogFile in(path, "r");
  int n = 0;
  while (const lcm::LogEvent* ev = in.readNextEvent()) {
    EXPECT_EQ(Decode<bench_state_t>(*ev).step, n);
    ++n;
  }
  EXPECT_EQ(n, 9);
  std::filesystem::remove(path);
}

TEST(LcmLogWriter, MovedFromWriterIsClosedAndTheTargetKeepsWriting) {
  const std::string path = TempLog("move");
  LcmLogWriter a(path);
  a.Write(kStatusChannel, 0, Status(0));
  LcmLogWriter b(std::move(a));
  EXPECT_TRUE(b.is_open());
  b.Write(kStatusChannel, 1000, Status(1));
  EXPECT_EQ(b.events(), 2);
  b.Close();
  lcm::LogFile in(path, "r");
  int n = 0;
  while (in.readNextEvent() != nullptr) ++n;
  EXPECT_EQ(n, 2);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace velbench::io
