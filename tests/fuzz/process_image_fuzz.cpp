// SPDX-License-Identifier: Apache-2.0
// Fuzz target: one datagram of the drive process image (drive::DecodeCommand, the drives' side,
// and drive::DecodeStatus, the controller's side, on the same bytes; docs/drive-protocol.md).
// Malformed frames are counted, never thrown. Checked: `out` is untouched unless kNone; a frame
// accepted has the exact length of its type and finite f64 fields; encoded again it gives the
// input with the reserved bytes zero (they are ignored on receive) and decodes to the same frame.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_support.hpp"
#include "velbench/drive/process_image.hpp"

namespace {

namespace drive = velbench::drive;
using velbench::fuzz::Require;

// Reserved byte ranges [begin, end) of each frame (docs/drive-protocol.md).
constexpr std::size_t kHeaderReserved[2] = {10, 12};
constexpr std::size_t kCommandReserved[1][2] = {{26, 32}};
constexpr std::size_t kStatusReserved[2][2] = {{20, 24}, {36, 40}};

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool SameCommand(const drive::CommandFrame& a, const drive::CommandFrame& b) {
  return a.seq == b.seq && a.t_us == b.t_us && a.control == b.control &&
         SameBits(a.machine_moment_ref_nm[0], b.machine_moment_ref_nm[0]) &&
         SameBits(a.machine_moment_ref_nm[1], b.machine_moment_ref_nm[1]) &&
         SameBits(a.drive_moment_nm, b.drive_moment_nm) && SameBits(a.brake_moment_nm, b.brake_moment_nm);
}

std::array<double, 6> Values(const drive::SideStatus& s) {
  return {s.encoder_speed_rad_s,    s.machine_speed_rad_s, s.hub_speed_rad_s,
          s.side_shaft_speed_rad_s, s.hub_moment_nm,       s.machine_moment_nm};
}

bool SameStatus(const drive::StatusFrame& a, const drive::StatusFrame& b) {
  if (a.seq != b.seq || a.command_seq != b.command_seq || a.t_us != b.t_us) return false;
  for (std::size_t s = 0; s < 2; ++s) {
    if (a.side[s].status != b.side[s].status) return false;
    const auto va = Values(a.side[s]), vb = Values(b.side[s]);
    for (std::size_t i = 0; i < va.size(); ++i) {
      if (!SameBits(va[i], vb[i])) return false;
    }
  }
  return true;
}

// The input with its reserved bytes zeroed equals `encoded` (`size` bytes).
template <std::size_t N>
bool SameButReserved(const std::uint8_t* data, const std::uint8_t* encoded, std::size_t size,
                     const std::size_t (&reserved)[N][2]) {
  std::array<std::uint8_t, drive::kMaxFrameBytes> expected{};
  std::copy(data, data + size, expected.begin());
  std::fill(expected.begin() + kHeaderReserved[0], expected.begin() + kHeaderReserved[1], std::uint8_t{0});
  for (const auto& r : reserved) std::fill(expected.begin() + r[0], expected.begin() + r[1], std::uint8_t{0});
  return std::memcmp(expected.data(), encoded, size) == 0;
}

// Decodes the bytes as a command; true if accepted.
bool CheckCommand(const std::uint8_t* data, std::size_t size) {
  drive::CommandFrame sentinel;
  sentinel.seq = 0xDEADBEEF;
  drive::CommandFrame frame = sentinel;
  const drive::DecodeError e = drive::DecodeCommand(data, size, frame);
  Require(e < drive::DecodeError::kCount && e != drive::DecodeError::kWrongSender, "a decode reason");
  if (e != drive::DecodeError::kNone) {
    Require(SameCommand(frame, sentinel), "a malformed command leaves `out` untouched");
    return false;
  }
  Require(size == drive::kCommandFrameBytes, "a command frame has its exact length");
  Require(std::isfinite(frame.machine_moment_ref_nm[0]) && std::isfinite(frame.machine_moment_ref_nm[1]) &&
              std::isfinite(frame.drive_moment_nm) && std::isfinite(frame.brake_moment_nm),
          "an accepted command has finite moments");
  std::uint8_t encoded[drive::kCommandFrameBytes];
  Require(drive::EncodeCommand(frame, encoded) == size, "EncodeCommand writes kCommandFrameBytes");
  Require(SameButReserved(data, encoded, size, kCommandReserved), "a command encodes back to its bytes");
  drive::CommandFrame again;
  Require(drive::DecodeCommand(encoded, size, again) == drive::DecodeError::kNone && SameCommand(frame, again),
          "a command encoded again decodes to itself");
  return true;
}

// Decodes the bytes as a status; true if accepted.
bool CheckStatus(const std::uint8_t* data, std::size_t size) {
  drive::StatusFrame sentinel;
  sentinel.seq = 0xDEADBEEF;
  drive::StatusFrame frame = sentinel;
  const drive::DecodeError e = drive::DecodeStatus(data, size, frame);
  Require(e < drive::DecodeError::kCount && e != drive::DecodeError::kWrongSender, "a decode reason");
  if (e != drive::DecodeError::kNone) {
    Require(SameStatus(frame, sentinel), "a malformed status leaves `out` untouched");
    return false;
  }
  Require(size == drive::kStatusFrameBytes, "a status frame has its exact length");
  for (const drive::SideStatus& side : frame.side) {
    for (const double v : Values(side)) Require(std::isfinite(v), "an accepted status has finite measurements");
  }
  std::uint8_t encoded[drive::kStatusFrameBytes];
  Require(drive::EncodeStatus(frame, encoded) == size, "EncodeStatus writes kStatusFrameBytes");
  Require(SameButReserved(data, encoded, size, kStatusReserved), "a status encodes back to its bytes");
  drive::StatusFrame again;
  Require(drive::DecodeStatus(encoded, size, again) == drive::DecodeError::kNone && SameStatus(frame, again),
          "a status encoded again decodes to itself");
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool command = CheckCommand(data, size);
  const bool status = CheckStatus(data, size);
  Require(!(command && status), "a datagram is a command or a status, never both");
  return 0;
}
