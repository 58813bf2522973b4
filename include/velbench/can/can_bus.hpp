// SPDX-License-Identifier: Apache-2.0
#pragma once
// CAN buses for the bench daemon: a live SocketCAN interface, a point-to-point virtual bus over
// UDP in the cannelloni format (bridge it to a real bus with cannelloni), or a candump log
// replayed in (scaled) real time. One interface, chosen by URL, so that the daemon runs the same
// code against the car, against a second process on the same PC, and against a recorded drive.
//
// Usage:
//   std::unique_ptr<CanBus> bus = OpenCanBus("udp:listen=127.0.0.1:5001,peer=127.0.0.1:5002");
//   bus->Send(frame);                                   // never blocks; drops are counted
//   TimedFrame rx[32];
//   int n = bus->Receive(rx, 32, 0.005);                // 0 on timeout
//   if (bus->malformed() > 0) ...                       // bad datagrams/lines: counted, not thrown
//
// URLs (docs/can.md has the details and the UDP wire format):
//   socketcan:IFACE                              raw CAN socket on IFACE (socketcan:vcan0)
//   udp:listen=HOST:PORT,peer=HOST:PORT          cannelloni (version 2) datagrams over UDP/IPv4:
//                                                receives on `listen`, sends to `peer`
//   log:PATH[?OPTION[&OPTION]]                   replays a candump log; real time by default.
//                                                Options: speed=X (speed=2: twice as fast),
//                                                fast (no pacing), iface=NAME (one interface)
// Anything else, or a URL that cannot be opened (no such interface, port in use, unreadable
// log), throws CanBusError naming the URL and the reason.
//
// Threads: Send and Receive may run on two different threads at the same time (the loop sends,
// a CanReceiver thread receives), but each of them on one thread at a time. The counters may be
// read from any thread.
//
// The frame is Linux's `struct can_frame` (<linux/can.h>): classic CAN, can_id with the
// CAN_EFF_FLAG (29-bit id), CAN_RTR_FLAG (remote request; `len` is the requested DLC, no data)
// and CAN_ERR_FLAG bits; `len` 0..8. ToLinuxFrame/FromLinuxFrame convert from and to the
// io::CanFrame that the DBC and candump code use.

#include <linux/can.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "velbench/core/monotonic_clock.hpp"
#include "velbench/io/can_frame.hpp"

namespace velbench::can {

/// A received frame and when it arrived: CLOCK_MONOTONIC seconds (MonotonicSeconds()) at
/// reception for live buses; for log replay the log's timestamp relative to its first frame.
struct TimedFrame {
  can_frame frame;
  double time_s;
};

class CanBusError : public std::runtime_error {
 public:
  CanBusError(const std::string& url, const std::string& reason);
  const std::string& url() const { return url_; }
  const std::string& reason() const { return reason_; }  ///< what() without the URL

 private:
  std::string url_;
  std::string reason_;
};

class CanBus {
 public:
  virtual ~CanBus();

  /// Sends one frame without blocking. A frame the bus cannot take now (transmit queue full, a
  /// log bus) is dropped and counted in sent_dropped(): the loop must not stall on the bus.
  /// Throws CanBusError for a frame that is not classic CAN (len > 8, an 11-bit id with bits
  /// above 0x7FF) and when the bus is gone (e.g. the interface went down).
  virtual void Send(const can_frame& frame) = 0;

  /// Up to `max` frames, waiting at most `timeout_s` for the first one (<= 0: no wait); 0 on
  /// timeout. A malformed datagram or frame is counted in malformed(), never thrown. Throws
  /// CanBusError only when the bus itself fails.
  virtual int Receive(TimedFrame* out, int max, double timeout_s) = 0;

  virtual long long malformed() const = 0;
  virtual long long sent_dropped() const = 0;
  /// True once a log bus has returned its last frame; live buses never end.
  virtual bool at_end() const { return false; }
  /// The URL it was opened with.
  virtual std::string url() const = 0;
};

/// Opens a bus by URL (see above). Throws CanBusError.
std::unique_ptr<CanBus> OpenCanBus(const std::string& url);

/// Whether this kernel has SocketCAN (socket(AF_CAN) works); if not, and `why` is given, the
/// reason, as OpenCanBus("socketcan:...") would report it. Says nothing about a given interface.
bool SocketCanAvailable(std::string* why = nullptr);

/// CLOCK_MONOTONIC in seconds (core/monotonic_clock.hpp): the clock of TimedFrame::time_s on
/// live buses.
using core::MonotonicSeconds;
/// Sleeps until CLOCK_MONOTONIC reaches `until_s` (core/monotonic_clock.hpp: absolute, as
/// MonotonicSeconds() counts; a time already past returns at once; a signal does not cut it
/// short). The pacing of every sender on the wall clock: the log bus, `velbench ecu-sim`.
using core::SleepUntil;

/// io::CanFrame -> can_frame. Throws std::invalid_argument for a frame that classic CAN cannot
/// carry (len > 8, id beyond 11/29 bits).
can_frame ToLinuxFrame(const io::CanFrame& frame);
/// can_frame -> io::CanFrame (flags split into `extended`/`remote`; CAN_ERR_FLAG is dropped:
/// io::CanFrame has no error frames, check can_id before converting one).
io::CanFrame FromLinuxFrame(const can_frame& frame, double time_s);

}  // namespace velbench::can
