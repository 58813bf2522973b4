// SPDX-License-Identifier: Apache-2.0
// The process image's byte layout (docs/drive-protocol.md): little-endian, written byte by byte so
// that the layout does not depend on the host.
#include "velbench/drive/process_image.hpp"

#include <bit>
#include <cmath>
#include <numeric>

namespace velbench::drive {
namespace {

// Byte offsets (docs/drive-protocol.md).
constexpr std::size_t kOffMagic = 0, kOffVersion = 4, kOffType = 6, kOffLength = 8, kOffSeq = 12;
constexpr std::size_t kOffCmdTime = 16, kOffCmdControl = 24, kOffCmdRefLeft = 32, kOffCmdRefRight = 40,
                      kOffCmdDrive = 48, kOffCmdBrake = 56;
constexpr std::size_t kOffStCommandSeq = 16, kOffStTime = 24, kOffStStatusLeft = 32, kOffStStatusRight = 34,
                      kOffStSideLeft = 40, kOffStSideRight = 88;
constexpr std::size_t kSideValues = 6;

void Store(std::uint8_t* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t Load(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}
void StoreF64(std::uint8_t* p, double x) { Store(p, std::bit_cast<std::uint64_t>(x), 8); }
double LoadF64(const std::uint8_t* p) { return std::bit_cast<double>(Load(p, 8)); }
std::uint16_t LoadU16(const std::uint8_t* p) { return static_cast<std::uint16_t>(Load(p, 2)); }
std::uint32_t LoadU32(const std::uint8_t* p) { return static_cast<std::uint32_t>(Load(p, 4)); }

void StoreHeader(std::uint8_t* out, std::uint16_t type, std::size_t length, std::uint32_t seq) {
  for (std::size_t i = 0; i < length; ++i) out[i] = 0;  // reserved bytes are zero
  Store(out + kOffMagic, kMagic, 4);
  Store(out + kOffVersion, kLayoutVersion, 2);
  Store(out + kOffType, type, 2);
  Store(out + kOffLength, length, 2);
  Store(out + kOffSeq, seq, 4);
}

DecodeError CheckHeader(const std::uint8_t* data, std::size_t size, std::uint16_t type, std::size_t length) {
  if (size < kHeaderBytes) return DecodeError::kTooShort;
  if (LoadU32(data + kOffMagic) != kMagic) return DecodeError::kBadMagic;
  if (LoadU16(data + kOffVersion) != kLayoutVersion) return DecodeError::kBadVersion;
  if (LoadU16(data + kOffType) != type) return DecodeError::kWrongType;
  if (LoadU16(data + kOffLength) != length || size != length) return DecodeError::kBadLength;
  return DecodeError::kNone;
}

// The six f64 of one side, in SideMeasurement's order.
void StoreSide(std::uint8_t* p, const SideStatus& s) {
  const double v[kSideValues] = {s.encoder_speed_rad_s,    s.machine_speed_rad_s, s.hub_speed_rad_s,
                                 s.side_shaft_speed_rad_s, s.hub_moment_nm,       s.machine_moment_nm};
  for (std::size_t i = 0; i < kSideValues; ++i) StoreF64(p + 8 * i, v[i]);
}
bool LoadSide(const std::uint8_t* p, SideStatus& s) {
  double* v[kSideValues] = {&s.encoder_speed_rad_s,    &s.machine_speed_rad_s, &s.hub_speed_rad_s,
                            &s.side_shaft_speed_rad_s, &s.hub_moment_nm,       &s.machine_moment_nm};
  bool finite = true;
  for (std::size_t i = 0; i < kSideValues; ++i) {
    *v[i] = LoadF64(p + 8 * i);
    finite = finite && std::isfinite(*v[i]);
  }
  return finite;
}

}  // namespace

const char* ToString(DecodeError e) {
  switch (e) {
    case DecodeError::kNone:
      return "none";
    case DecodeError::kTooShort:
      return "shorter than the 16-byte header";
    case DecodeError::kBadMagic:
      return "bad magic (not VBPI)";
    case DecodeError::kBadVersion:
      return "another layout version";
    case DecodeError::kWrongType:
      return "unexpected frame type";
    case DecodeError::kBadLength:
      return "length does not match";
    case DecodeError::kNonFinite:
      return "non-finite value";
    case DecodeError::kWrongSender:
      return "not from the peer's host";
    case DecodeError::kCount:
      break;
  }
  return "?";
}

const char* ToKey(DecodeError e) {
  switch (e) {
    case DecodeError::kNone:
      return "none";
    case DecodeError::kTooShort:
      return "too_short";
    case DecodeError::kBadMagic:
      return "bad_magic";
    case DecodeError::kBadVersion:
      return "bad_version";
    case DecodeError::kWrongType:
      return "wrong_type";
    case DecodeError::kBadLength:
      return "bad_length";
    case DecodeError::kNonFinite:
      return "non_finite";
    case DecodeError::kWrongSender:
      return "wrong_sender";
    case DecodeError::kCount:
      break;
  }
  return "?";
}

long long DecodeCounters::total() const { return std::accumulate(by_reason.begin() + 1, by_reason.end(), 0LL); }

std::size_t EncodeCommand(const CommandFrame& f, std::uint8_t* out) {
  StoreHeader(out, kFrameTypeCommand, kCommandFrameBytes, f.seq);
  Store(out + kOffCmdTime, static_cast<std::uint64_t>(f.t_us), 8);
  Store(out + kOffCmdControl, f.control, 2);
  StoreF64(out + kOffCmdRefLeft, f.machine_moment_ref_nm[0]);
  StoreF64(out + kOffCmdRefRight, f.machine_moment_ref_nm[1]);
  StoreF64(out + kOffCmdDrive, f.drive_moment_nm);
  StoreF64(out + kOffCmdBrake, f.brake_moment_nm);
  return kCommandFrameBytes;
}

std::size_t EncodeStatus(const StatusFrame& f, std::uint8_t* out) {
  StoreHeader(out, kFrameTypeStatus, kStatusFrameBytes, f.seq);
  Store(out + kOffStCommandSeq, f.command_seq, 4);
  Store(out + kOffStTime, static_cast<std::uint64_t>(f.t_us), 8);
  Store(out + kOffStStatusLeft, f.side[0].status, 2);
  Store(out + kOffStStatusRight, f.side[1].status, 2);
  StoreSide(out + kOffStSideLeft, f.side[0]);
  StoreSide(out + kOffStSideRight, f.side[1]);
  return kStatusFrameBytes;
}

DecodeError DecodeCommand(const std::uint8_t* data, std::size_t size, CommandFrame& out) {
  if (const DecodeError e = CheckHeader(data, size, kFrameTypeCommand, kCommandFrameBytes); e != DecodeError::kNone)
    return e;
  CommandFrame f;
  f.seq = LoadU32(data + kOffSeq);
  f.t_us = static_cast<std::int64_t>(Load(data + kOffCmdTime, 8));
  f.control = LoadU16(data + kOffCmdControl);
  f.machine_moment_ref_nm = {LoadF64(data + kOffCmdRefLeft), LoadF64(data + kOffCmdRefRight)};
  f.drive_moment_nm = LoadF64(data + kOffCmdDrive);
  f.brake_moment_nm = LoadF64(data + kOffCmdBrake);
  if (!std::isfinite(f.machine_moment_ref_nm[0]) || !std::isfinite(f.machine_moment_ref_nm[1]) ||
      !std::isfinite(f.drive_moment_nm) || !std::isfinite(f.brake_moment_nm))
    return DecodeError::kNonFinite;
  out = f;
  return DecodeError::kNone;
}

DecodeError DecodeStatus(const std::uint8_t* data, std::size_t size, StatusFrame& out) {
  if (const DecodeError e = CheckHeader(data, size, kFrameTypeStatus, kStatusFrameBytes); e != DecodeError::kNone)
    return e;
  StatusFrame f;
  f.seq = LoadU32(data + kOffSeq);
  f.command_seq = LoadU32(data + kOffStCommandSeq);
  f.t_us = static_cast<std::int64_t>(Load(data + kOffStTime, 8));
  f.side[0].status = LoadU16(data + kOffStStatusLeft);
  f.side[1].status = LoadU16(data + kOffStStatusRight);
  const bool left_ok = LoadSide(data + kOffStSideLeft, f.side[0]);
  const bool right_ok = LoadSide(data + kOffStSideRight, f.side[1]);
  if (!left_ok || !right_ok) return DecodeError::kNonFinite;
  out = f;
  return DecodeError::kNone;
}

}  // namespace velbench::drive
