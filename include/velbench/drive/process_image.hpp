// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cyclic process image between the bench controller and the loading-machine drives: one
// command frame per period from the controller, one status frame per command from the drives,
// each a UDP datagram with a fixed little-endian layout (docs/drive-protocol.md has the byte
// offsets, bits, units and timing, written so that an EtherCAT master or a vendor gateway can
// implement the drive side).
//
// Usage:
//   std::uint8_t buf[kCommandFrameBytes];
//   EncodeCommand(CommandFrame{.seq = 7, .t_us = now_us, .control = kControlEnable, ...}, buf);
//   StatusFrame status;
//   const DecodeError e = DecodeStatus(data, size, status);   // kNone or why the frame is malformed
//   if (e != DecodeError::kNone) counters.Count(e);            // counted, never thrown
//
// Every frame starts with the same 16-byte header: magic "VBPI", the layout version, the frame
// type, the frame's length and the sender's sequence number. Decode checks all of them, the
// exact length of the type, and that every f64 is finite: a frame that fails any check is
// malformed and none of its fields are used. Encode/Decode do not allocate.

#include <array>
#include <cstddef>
#include <cstdint>

namespace velbench::drive {

inline constexpr std::uint32_t kMagic = 0x49504256u;  ///< "VBPI" as little-endian bytes
inline constexpr std::uint16_t kLayoutVersion = 1;
inline constexpr std::uint16_t kFrameTypeCommand = 1;  ///< controller -> drives
inline constexpr std::uint16_t kFrameTypeStatus = 2;   ///< drives -> controller
inline constexpr std::size_t kHeaderBytes = 16;
inline constexpr std::size_t kCommandFrameBytes = 64;
inline constexpr std::size_t kStatusFrameBytes = 136;
/// A receive buffer that holds any frame of this layout and shows a longer datagram as such.
inline constexpr std::size_t kMaxFrameBytes = 256;

// Control word (command frame), one for both drives.
inline constexpr std::uint16_t kControlEnable = 1u << 0;      ///< torque follows the reference
inline constexpr std::uint16_t kControlFaultReset = 1u << 1;  ///< clears a latched fault (watchdog)
/// A connect (handshake) frame: the drive answers with its present status and starts no cycle (a
/// simulation does not step); Configure and Activate send it, the cyclic frames do not.
inline constexpr std::uint16_t kControlConnect = 1u << 2;
/// A keepalive frame (UdpDriveBench::KeepAlive, a period in which the controller waits for its
/// inputs): feeds the drive's watchdog and latches the enable bit like a cyclic frame, but runs no
/// cycle (a simulation does not step; a drive holds the previous references) and is answered
/// with the present status. Its seq continues the cyclic sequence (no gap, no new session).
inline constexpr std::uint16_t kControlKeepAlive = 1u << 3;

// Status word (status frame), one per drive.
inline constexpr std::uint16_t kStatusReady = 1u << 0;     ///< powered, no fault: can be enabled
inline constexpr std::uint16_t kStatusEnabled = 1u << 1;   ///< torque follows the reference
inline constexpr std::uint16_t kStatusFault = 1u << 2;     ///< latched fault: torque-free
inline constexpr std::uint16_t kStatusWatchdog = 1u << 3;  ///< the fault is the drive's watchdog

/// Controller -> drives, once per period.
struct CommandFrame {
  std::uint32_t seq = 0;      ///< +1 per frame sent
  std::int64_t t_us = 0;      ///< controller time at sending (CLOCK_MONOTONIC, microseconds)
  std::uint16_t control = 0;  ///< kControl* bits
  std::array<double, 2> machine_moment_ref_nm{0.0, 0.0};  ///< left, right: the drives' moment references
  double drive_moment_nm = 0.0;                           ///< simulation only: M*_drive, the car's powertrain moment
  double brake_moment_nm = 0.0;                           ///< simulation only: the car's friction brakes (drive sign)
};

/// One drive's measurements: bench::SideMeasurement's values, in its units.
struct SideStatus {
  std::uint16_t status = 0;  ///< kStatus* bits
  double encoder_speed_rad_s = 0.0;
  double machine_speed_rad_s = 0.0;
  double hub_speed_rad_s = 0.0;
  double side_shaft_speed_rad_s = 0.0;
  double hub_moment_nm = 0.0;
  double machine_moment_nm = 0.0;
};

/// Drives -> controller, one per command frame received.
struct StatusFrame {
  std::uint32_t seq = 0;          ///< the drive's own sequence number, +1 per frame sent
  std::uint32_t command_seq = 0;  ///< the seq of the command frame this one answers
  std::int64_t t_us = 0;          ///< drive time at sending (its clock, microseconds)
  std::array<SideStatus, 2> side{};
};

/// Why a datagram was not accepted. kWrongSender is the transport's (not from the peer's host).
enum class DecodeError : std::uint8_t {
  kNone,
  kTooShort,     ///< shorter than the 16-byte header
  kBadMagic,     ///< not "VBPI"
  kBadVersion,   ///< another layout version
  kWrongType,    ///< a frame type this end does not receive
  kBadLength,    ///< the length field, the datagram's size and the type's length disagree
  kNonFinite,    ///< an f64 field is NaN or infinite
  kWrongSender,  ///< from a host other than the configured peer
  kCount
};
const char* ToString(DecodeError e);
/// A JSON key for the reason: "too_short", "bad_magic", "bad_version", "wrong_type", "bad_length",
/// "non_finite", "wrong_sender" ("none" for kNone).
const char* ToKey(DecodeError e);

/// Malformed frames by reason (fixed size; Count does not allocate).
struct DecodeCounters {
  std::array<long long, static_cast<std::size_t>(DecodeError::kCount)> by_reason{};
  void Count(DecodeError e) { ++by_reason[static_cast<std::size_t>(e)]; }
  long long of(DecodeError e) const { return by_reason[static_cast<std::size_t>(e)]; }
  long long total() const;  ///< every reason but kNone
};

/// Writes kCommandFrameBytes into `out`; returns that size.
std::size_t EncodeCommand(const CommandFrame& frame, std::uint8_t* out);
/// Writes kStatusFrameBytes into `out`; returns that size.
std::size_t EncodeStatus(const StatusFrame& frame, std::uint8_t* out);
/// `out` is written only when the result is kNone.
DecodeError DecodeCommand(const std::uint8_t* data, std::size_t size, CommandFrame& out);
DecodeError DecodeStatus(const std::uint8_t* data, std::size_t size, StatusFrame& out);

/// a is after b in sequence-number order (modulo 2^32: correct across the wrap for distances
/// below 2^31 frames, 2.5 days at 10 kHz).
inline bool SeqAfter(std::uint32_t a, std::uint32_t b) { return static_cast<std::int32_t>(a - b) > 0; }

}  // namespace velbench::drive
