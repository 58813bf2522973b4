// SPDX-License-Identifier: Apache-2.0
// The drives' process image (drive/process_image.hpp, docs/drive-protocol.md): both frames round
// trip bit for bit, the documented byte offsets hold, and every malformed case is refused with
// its reason (and counted by reason).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "velbench/drive/process_image.hpp"

namespace velbench::drive {
namespace {

CommandFrame SampleCommand() {
  CommandFrame f;
  f.seq = 0xFFFFFFFEu;
  f.t_us = -1234567890123LL;
  f.control = kControlEnable | kControlFaultReset;
  f.machine_moment_ref_nm = {123.456, -0.1 / 3.0};
  f.drive_moment_nm = 987.25;
  f.brake_moment_nm = -5e-310;  // a denormal survives too
  return f;
}

StatusFrame SampleStatus() {
  StatusFrame f;
  f.seq = 17;
  f.command_seq = 0x80000001u;
  f.t_us = 9876543210LL;
  for (int s = 0; s < 2; ++s) {
    SideStatus& d = f.side[static_cast<std::size_t>(s)];
    d.status = static_cast<std::uint16_t>(s == 0 ? (kStatusReady | kStatusEnabled) : (kStatusFault | kStatusWatchdog));
    const double k = s + 1.0;
    d.encoder_speed_rad_s = 10.1 * k;
    d.machine_speed_rad_s = 10.2 * k;
    d.hub_speed_rad_s = -10.3 * k;
    d.side_shaft_speed_rad_s = 10.4 / k;
    d.hub_moment_nm = 1e-300 * k;
    d.machine_moment_nm = -2500.0 * k;
  }
  return f;
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

double F64At(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  double x = 0.0;
  std::memcpy(&x, &v, sizeof x);
  return x;
}

TEST(ProcessImage, CommandRoundTripsBitForBit) {
  const CommandFrame in = SampleCommand();
  std::uint8_t buf[kCommandFrameBytes];
  ASSERT_EQ(EncodeCommand(in, buf), kCommandFrameBytes);
  CommandFrame out;
  ASSERT_EQ(DecodeCommand(buf, sizeof buf, out), DecodeError::kNone);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.t_us, in.t_us);
  EXPECT_EQ(out.control, in.control);
  EXPECT_EQ(Bits(out.machine_moment_ref_nm[0]), Bits(in.machine_moment_ref_nm[0]));
  EXPECT_EQ(Bits(out.machine_moment_ref_nm[1]), Bits(in.machine_moment_ref_nm[1]));
  EXPECT_EQ(Bits(out.drive_moment_nm), Bits(in.drive_moment_nm));
  EXPECT_EQ(Bits(out.brake_moment_nm), Bits(in.brake_moment_nm));
}

TEST(ProcessImage, StatusRoundTripsBitForBit) {
  const StatusFrame in = SampleStatus();
  std::uint8_t buf[kStatusFrameBytes];
  ASSERT_EQ(EncodeStatus(in, buf), kStatusFrameBytes);
  StatusFrame out;
  ASSERT_EQ(DecodeStatus(buf, sizeof buf, out), DecodeError::kNone);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.command_seq, in.command_seq);
  EXPECT_EQ(out.t_us, in.t_us);
  for (std::size_t s = 0; s < 2; ++s) {
    const SideStatus &a = in.side[s], &b = out.side[s];
    EXPECT_EQ(b.status, a.status);
    EXPECT_EQ(b.encoder_speed_rad_s, a.encoder_speed_rad_s);
    EXPECT_EQ(b.machine_speed_rad_s, a.machine_speed_rad_s);
    EXPECT_EQ(b.hub_speed_rad_s, a.hub_speed_rad_s);
    EXPECT_EQ(b.side_shaft_speed_rad_s, a.side_shaft_speed_rad_s);
    EXPECT_EQ(b.hub_moment_nm, a.hub_moment_nm);
    EXPECT_EQ(b.machine_moment_nm, a.machine_moment_nm);
  }
}

// The offsets of docs/drive-protocol.md, read back byte by byte (little-endian).
TEST(ProcessImage, LayoutIsTheDocumentedOne) {
  std::uint8_t c[kCommandFrameBytes];
  EncodeCommand(SampleCommand(), c);
  EXPECT_EQ(std::memcmp(c, "VBPI", 4), 0);
  EXPECT_EQ(c[4] | (c[5] << 8), kLayoutVersion);
  EXPECT_EQ(c[6] | (c[7] << 8), kFrameTypeCommand);
  EXPECT_EQ(c[8] | (c[9] << 8), 64);
  EXPECT_EQ(c[12], 0xFE);
  EXPECT_EQ(c[15], 0xFF);
  EXPECT_EQ(c[24], kControlEnable | kControlFaultReset);
  EXPECT_EQ(F64At(c + 32), 123.456);
  EXPECT_EQ(F64At(c + 48), 987.25);
  for (int i : {10, 11, 26, 27, 28, 29, 30, 31}) EXPECT_EQ(c[i], 0) << "reserved byte " << i;

  std::uint8_t s[kStatusFrameBytes];
  EncodeStatus(SampleStatus(), s);
  EXPECT_EQ(s[6], kFrameTypeStatus);
  EXPECT_EQ(s[8] | (s[9] << 8), 136);
  EXPECT_EQ(s[12], 17);
  EXPECT_EQ(s[16], 0x01);
  EXPECT_EQ(s[19], 0x80);
  EXPECT_EQ(s[32], kStatusReady | kStatusEnabled);
  EXPECT_EQ(s[34], kStatusFault | kStatusWatchdog);
  EXPECT_EQ(F64At(s + 40), 10.1);             // left encoder
  EXPECT_EQ(F64At(s + 40 + 5 * 8), -2500.0);  // left machine moment
  EXPECT_EQ(F64At(s + 88), 20.2);             // right encoder
  EXPECT_EQ(F64At(s + 88 + 5 * 8), -5000.0);  // right machine moment
}

// Every way a datagram can be malformed, each refused with its reason and counted.
TEST(ProcessImage, MalformedFramesAreRefusedByReason) {
  std::uint8_t good[kStatusFrameBytes];
  EncodeStatus(SampleStatus(), good);
  DecodeCounters counters;
  StatusFrame out;
  out.seq = 4242;
  const auto check = [&](std::vector<std::uint8_t> bytes, DecodeError want) {
    const DecodeError got = DecodeStatus(bytes.data(), bytes.size(), out);
    EXPECT_EQ(got, want) << ToString(want);
    counters.Count(got);
  };
  const std::vector<std::uint8_t> base(good, good + sizeof good);
  check(std::vector<std::uint8_t>(base.begin(), base.begin() + 15), DecodeError::kTooShort);
  check({}, DecodeError::kTooShort);
  auto magic = base;
  magic[0] ^= 1;
  check(magic, DecodeError::kBadMagic);
  auto version = base;
  version[4] = 2;
  check(version, DecodeError::kBadVersion);
  std::uint8_t cmd[kCommandFrameBytes];
  EncodeCommand(SampleCommand(), cmd);
  check(std::vector<std::uint8_t>(cmd, cmd + sizeof cmd), DecodeError::kWrongType);         // a command, not a status
  check(std::vector<std::uint8_t>(base.begin(), base.end() - 1), DecodeError::kBadLength);  // cut short
  auto longer = base;
  longer.push_back(0);
  check(longer, DecodeError::kBadLength);  // one byte more than its length
  auto length = base;
  length[8] = 64;
  check(std::vector<std::uint8_t>(length.begin(), length.begin() + 64), DecodeError::kBadLength);  // wrong for its type
  for (int side = 0; side < 2; ++side) {
    auto nan = base;
    const double bad[2] = {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()};
    std::uint64_t v = 0;
    std::memcpy(&v, &bad[side], 8);
    for (int i = 0; i < 8; ++i)
      nan[40 + 48 * static_cast<std::size_t>(side) + 16 + static_cast<std::size_t>(i)] =
          static_cast<std::uint8_t>(v >> (8 * i));
    check(nan, DecodeError::kNonFinite);
  }
  EXPECT_EQ(out.seq, 4242u) << "a malformed frame wrote its fields";
  EXPECT_EQ(counters.of(DecodeError::kTooShort), 2);
  EXPECT_EQ(counters.of(DecodeError::kBadMagic), 1);
  EXPECT_EQ(counters.of(DecodeError::kBadVersion), 1);
  EXPECT_EQ(counters.of(DecodeError::kWrongType), 1);
  EXPECT_EQ(counters.of(DecodeError::kBadLength), 3);
  EXPECT_EQ(counters.of(DecodeError::kNonFinite), 2);
  EXPECT_EQ(counters.total(), 10);

  // The command side: a non-finite reference (it would reach the drive's torque) is refused too.
  CommandFrame c = SampleCommand();
  c.machine_moment_ref_nm[1] = std::numeric_limits<double>::quiet_NaN();
  EncodeCommand(c, cmd);
  CommandFrame cout;
  EXPECT_EQ(DecodeCommand(cmd, sizeof cmd, cout), DecodeError::kNonFinite);
  EXPECT_EQ(DecodeCommand(good, sizeof good, cout), DecodeError::kWrongType);
}

TEST(ProcessImage, SequenceOrderWraps) {
  EXPECT_TRUE(SeqAfter(1, 0));
  EXPECT_FALSE(SeqAfter(0, 0));
  EXPECT_TRUE(SeqAfter(2, 0xFFFFFFFFu));
  EXPECT_FALSE(SeqAfter(0xFFFFFFFFu, 2));
}

}  // namespace
}  // namespace velbench::drive
