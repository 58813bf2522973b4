// SPDX-License-Identifier: Apache-2.0
#pragma once
// Inside velbench_canbus: the transports behind OpenCanBus, the cannelloni codec and the small
// helpers they share. Not installed; include/velbench/can/can_bus.hpp is the interface.

#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "velbench/can/can_bus.hpp"

namespace velbench::can::detail {

// `rest` is the URL after the transport's "name:" prefix; `url` the whole URL, for errors.
std::unique_ptr<CanBus> OpenSocketCanBus(const std::string& url, std::string_view rest);
std::unique_ptr<CanBus> OpenUdpBus(const std::string& url, std::string_view rest);
std::unique_ptr<CanBus> OpenLogBus(const std::string& url, std::string_view rest);

/// The reason Send refuses a frame (len > 8, bad id), or empty when it is classic CAN.
std::string CheckClassicFrame(const can_frame& frame);

/// Waits until `fd` is readable or CLOCK_MONOTONIC passes `deadline_s`; false on timeout.
/// Throws CanBusError (naming `url`) if poll fails.
bool WaitReadable(const std::string& url, int fd, double deadline_s);

// --- cannelloni UDP format, version 2 (docs/can.md) ------------------------------------------
inline constexpr std::size_t kCannelloniHeaderSize = 5;       // version, op code, seq no, count (BE)
inline constexpr std::size_t kCannelloniFrameHeaderSize = 5;  // can_id (BE), len
inline constexpr uint8_t kCannelloniVersion = 2;
inline constexpr uint8_t kCannelloniOpData = 0;
inline constexpr uint8_t kCannelloniFdFlag = 0x80;  // in `len`: CAN FD frame, a flags byte follows
inline constexpr std::size_t kCannelloniMaxFdLen = 64;
/// The largest UDP payload over IPv4.
inline constexpr std::size_t kMaxDatagram = 65507;
/// The most frames a datagram can hold (5-byte frames without data).
inline constexpr std::size_t kMaxFramesPerDatagram =
    (kMaxDatagram - kCannelloniHeaderSize) / kCannelloniFrameHeaderSize;
/// One classic frame in a datagram of its own.
inline constexpr std::size_t kMaxSingleFrameDatagram =
    kCannelloniHeaderSize + kCannelloniFrameHeaderSize + CAN_MAX_DLEN;

/// Writes `frame` as a one-frame DATA datagram into `out` (kMaxSingleFrameDatagram bytes);
/// returns its size. The frame must have passed CheckClassicFrame.
std::size_t EncodeCannelloni(const can_frame& frame, uint8_t seq_no, uint8_t* out);

struct CannelloniParse {
  int frames = 0;               ///< classic frames written to `out`
  int fd_frames = 0;            ///< well-formed CAN FD frames, skipped (the bus is classic)
  const char* error = nullptr;  ///< set: the datagram is malformed and `frames` is 0
};

/// Parses one datagram into `out` (room for kMaxFramesPerDatagram frames). The datagram is
/// checked whole before any frame counts, so a malformed one gives no frames at all; one of more
/// than kMaxDatagram bytes is malformed.
CannelloniParse ParseCannelloni(const uint8_t* data, std::size_t size, can_frame* out);

}  // namespace velbench::can::detail
