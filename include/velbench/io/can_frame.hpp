// SPDX-License-Identifier: Apache-2.0
#pragma once
// One CAN frame as it travels between candump logs, SocketCAN and the virtual bus.
//
// Usage:
//   CanFrame f;
//   f.id = 0x100;                       // 11-bit id (standard frame)
//   f.len = 2;
//   f.data[0] = 0xE8; f.data[1] = 0x03;
//   f.id = 0x18FF1234; f.extended = true;   // 29-bit id
//
// `data` has room for a CAN FD payload (64 bytes) so that the same type can carry FD frames
// later without a second frame type; classic frames use the first `len` (<= 8) bytes and leave
// the rest zero, so frames compare and hash by value.

#include <array>
#include <cstdint>

namespace velbench::io {

struct CanFrame {
  uint32_t id = 0;        ///< the identifier alone: no EFF/RTR/ERR flag bits (see `extended`)
  bool extended = false;  ///< 29-bit identifier
  bool remote = false;    ///< remote request: no payload, `len` is the requested DLC
  uint8_t len = 0;        ///< payload length in bytes (classic CAN: 0..8)
  std::array<uint8_t, 64> data{};
  double time_s = 0.0;  ///< receive time as logged (candump: seconds since the epoch)
};

}  // namespace velbench::io
