// SPDX-License-Identifier: Apache-2.0
// Fuzz target: one cannelloni datagram at the UDP CAN port (can::detail::ParseCannelloni, the
// receive side of udp:listen=...,peer=...; docs/can.md). Malformed datagrams are counted, never
// thrown; checked: an error gives no frames, at most kMaxFramesPerDatagram frames, every frame is
// classic (len <= 8, 11-bit ids <= 0x7FF), and each frame encoded again (EncodeCannelloni) parses
// back to the same frame. Any size: the parser must not rely on the caller's buffer.

#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "bus_impl.hpp"
#include "fuzz_support.hpp"

namespace {

namespace can = velbench::can::detail;
using velbench::fuzz::Require;

bool SameFrame(const can_frame& a, const can_frame& b) {
  if (a.can_id != b.can_id || a.len != b.len) return false;
  const std::size_t data = (a.can_id & CAN_RTR_FLAG) != 0 ? 0 : a.len;
  return std::memcmp(a.data, b.data, data) == 0;
}

void CheckRoundTrip(const can_frame& frame) {
  std::uint8_t datagram[can::kMaxSingleFrameDatagram];
  const std::size_t size = can::EncodeCannelloni(frame, 7, datagram);
  Require(size <= sizeof datagram, "an encoded frame fits kMaxSingleFrameDatagram");
  static std::vector<can_frame> back(can::kMaxFramesPerDatagram);
  const can::CannelloniParse again = can::ParseCannelloni(datagram, size, back.data());
  Require(again.error == nullptr && again.frames == 1 && again.fd_frames == 0, "an encoded frame parses");
  Require(SameFrame(frame, back[0]), "an encoded frame parses back to itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::vector<can_frame> out(can::kMaxFramesPerDatagram);
  const can::CannelloniParse parsed = can::ParseCannelloni(data, size, out.data());
  Require(parsed.frames >= 0 && parsed.fd_frames >= 0, "counts >= 0");
  Require(static_cast<std::size_t>(parsed.frames) + static_cast<std::size_t>(parsed.fd_frames) <=
              can::kMaxFramesPerDatagram,
          "at most kMaxFramesPerDatagram frames");
  if (parsed.error != nullptr) {
    Require(parsed.frames == 0 && parsed.fd_frames == 0, "a malformed datagram gives no frames");
    return 0;
  }
  for (int i = 0; i < parsed.frames; ++i) {
    const can_frame& f = out[static_cast<std::size_t>(i)];
    Require(f.len <= CAN_MAX_DLEN, "a classic frame has len <= 8");
    Require(can::CheckClassicFrame(f).empty(), "a parsed frame is classic CAN (Send would take it)");
    CheckRoundTrip(f);
  }
  return 0;
}
