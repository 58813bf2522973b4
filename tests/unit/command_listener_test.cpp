// SPDX-License-Identifier: Apache-2.0
// The operator's command messages as the daemon reads them (daemon::ParseCommandMessage,
// daemon::PrepareStart, without LCM): the regressions of the lcm_command fuzz target
// (tests/fuzz/corpus/lcm_command/regress-*.bin).
#include "velbench/daemon/command_listener.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/bench_command_t.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/io/config_path.hpp"

namespace velbench::daemon {
namespace {

std::vector<std::uint8_t> Encode(const velbench::bench_command_t& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

velbench::bench_command_t Start(const std::string& maneuver, double duration_s) {
  velbench::bench_command_t m{};
  m.request_id = 77;
  m.command = velbench::bench_command_t::START;
  m.maneuver = maneuver;
  m.duration_s = duration_s;
  return m;
}

ParsedCommand Parse(const std::vector<std::uint8_t>& b) {
  return ParseCommandMessage(b.data(), static_cast<int>(b.size()));
}

TEST(CommandMessage, ACommandReadsWithItsFields) {
  const ParsedCommand p = Parse(Encode(Start("wltc_class1", 12.5)));
  EXPECT_FALSE(p.item.malformed);
  EXPECT_EQ(p.item.request_id, 77);
  EXPECT_EQ(p.item.command, OperatorCommand::kStart);
  EXPECT_EQ(p.start.maneuver, "wltc_class1");
  EXPECT_EQ(p.start.duration_s, 12.5);
}

TEST(CommandMessage, UnknownCodeIsMalformedWithItsRequestId) {
  velbench::bench_command_t m = Start("", 0.0);
  m.command = 42;
  const ParsedCommand p = Parse(Encode(m));
  EXPECT_TRUE(p.item.malformed);
  EXPECT_EQ(p.item.request_id, 77);
  EXPECT_EQ(p.item.code, 42);
  EXPECT_EQ(p.item.reason.view(), "malformed: unknown command code 42");
}

// The offset of `maneuver`'s int32 length: hash, utime, request_id (8 each), command (1).
constexpr std::size_t kManeuverLength = 25;

void SetLength(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t length) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(length >> (24 - 8 * i));
}

// Fuzz finding (lcm_command): lcm-gen's decode trusts a string's length. 0 or below threw
// std::length_error out of the LCM handler (the listener thread: std::terminate, velbenchd
// gone); INT32_MIN read 2 GiB past the datagram. Now malformed, like any message that does not read.
TEST(CommandMessage, StringLengthsThatLcmGenTrustsAreMalformed) {
  const std::vector<std::uint8_t> good = Encode(Start("nedc", 0.0));
  for (const std::uint32_t length : {0u, 0xFFFFFFFFu, 0x80000000u, 0x7FFFFFFFu}) {
    std::vector<std::uint8_t> b = good;
    SetLength(b, kManeuverLength, length);
    ParsedCommand p;
    ASSERT_NO_THROW(p = Parse(b)) << length;
    EXPECT_TRUE(p.item.malformed) << length;
    EXPECT_EQ(p.item.request_id, -1) << length;
    EXPECT_EQ(p.item.reason.view(), "malformed: not a bench_command_t (" + std::to_string(b.size()) + " bytes)");
  }
  std::vector<std::uint8_t> unterminated = good;
  unterminated[kManeuverLength + 4 + 4] = 'x';  // "nedc" and its NUL: the NUL replaced
  EXPECT_TRUE(Parse(unterminated).item.malformed);
  EXPECT_FALSE(Parse(good).item.malformed);
}

struct Rig {
  DaemonConfig config = LoadDaemonConfig(io::ConfigPath("daemon/default.yaml"));
  DaemonBench bench = LoadDaemonBench(config);
  bench::SimulatedTwoWheelBench hardware{bench.setup.bench};
  ManeuverFactory factory{bench, hardware, config};

  // PrepareStart of a START message; the reason is empty when prepared.
  std::string Prepare(const velbench::bench_command_t& m, std::unique_ptr<Maneuver>& prepared) {
    ParsedCommand p = Parse(Encode(m));
    std::string why = PrepareStart(factory, p.start, p.item);
    prepared.reset(p.item.maneuver);
    EXPECT_EQ(why.empty(), !p.item.invalid);
    return why;
  }
};

TEST(CommandMessage, AStartIsPreparedWithTheRequestId) {
  Rig rig;
  std::unique_ptr<Maneuver> m;
  EXPECT_EQ(rig.Prepare(Start("", 30.0), m), "");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->request_id, 77);
  EXPECT_EQ(m->duration_s, 30.0);
  EXPECT_EQ(m->name, "manual");
}

// Fuzz finding (lcm_command): a START with duration_s +inf (or 1e300) was prepared; the loop's
// llround(duration / period) is then unspecified and the status published an infinite duration.
TEST(CommandMessage, AStartDurationMustBeFiniteAndBounded) {
  Rig rig;
  for (const double d : {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), 1e300,
                         kMaxManeuverDurationS * 1.5, -1.0}) {
    std::unique_ptr<Maneuver> m;
    EXPECT_EQ(rig.Prepare(Start("", d), m), "duration_s must be in [0, 1e6] s") << d;
    EXPECT_EQ(m, nullptr);
  }
  std::unique_ptr<Maneuver> m;
  EXPECT_EQ(rig.Prepare(Start("", kMaxManeuverDurationS), m), "");
}

// Fuzz finding (lcm_command): a START naming /dev/zero read it until memory ran out (16 GiB in 5 s
// here); a FIFO blocked the listener in open(). Refused at once: not a regular file.
TEST(CommandMessage, AStartNamingADeviceIsRefusedAtOnce) {
  Rig rig;
  for (const std::string device : {"/dev/zero", "/dev/urandom"}) {
    std::unique_ptr<Maneuver> m;
    const std::string why = rig.Prepare(Start(device, 0.0), m);
    EXPECT_NE(why.find("neither a shipped cycle nor a file"), std::string::npos) << why;
    EXPECT_EQ(m, nullptr);
  }
}

}  // namespace
}  // namespace velbench::daemon
