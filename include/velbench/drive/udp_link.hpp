// SPDX-License-Identifier: Apache-2.0
#pragma once
// The UDP endpoint of the drive link, for both ends (the controller's drive::UdpDriveBench and the
// drive simulator): a non-blocking IPv4 datagram socket bound to `listen`, sending to `peer`. The
// addresses are resolved once, here; Send/Receive/WaitReadable are one sendto, recvfrom or ppoll
// each and do not allocate, so they may run in the 10 kHz loop.
//
// Usage:
//   UdpLink link("127.0.0.1:6001", "127.0.0.1:6002");   // throws DriveLinkError
//   link.Send(buf, n);                                   // false: the datagram was dropped
//   bool from_peer;
//   long size = link.Receive(rx, sizeof rx, from_peer);  // -1: nothing there (never waits)
//   if (link.WaitReadable(core::MonotonicSeconds() + 0.001)) ...
//
// Like the CAN bus over UDP (docs/can.md), the socket is not connect()ed (a peer that is not up
// yet must not turn into ECONNREFUSED on receive), not SO_REUSEADDR (a second endpoint on the
// same port fails to open instead of sharing the datagrams), and datagrams from a host other than
// the peer's are reported (`from_peer` false) for the caller to count as malformed.

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace velbench::drive {

/// A drive link that cannot be opened or used (bad address, port in use, socket failure).
class DriveLinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "HOST:PORT" (an IPv4 address or a name, resolved now; port 1..65535) -> address
/// (io::ParseUdpEndpoint). `what` names the field in the error ("listen", "peer"). Throws
/// DriveLinkError.
sockaddr_in ParseEndpoint(const std::string& text, const std::string& what);

class UdpLink {
 public:
  UdpLink(const std::string& listen, const std::string& peer);
  ~UdpLink();
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  /// One datagram to the peer without blocking; false when the kernel did not take it.
  bool Send(const std::uint8_t* data, std::size_t size);
  /// One datagram without waiting: its full size (may exceed `capacity`: only `capacity` bytes
  /// are written), or -1 when none is there. `from_peer`: it came from the peer's host.
  long Receive(std::uint8_t* buffer, std::size_t capacity, bool& from_peer);
  /// Waits until a datagram is there or CLOCK_MONOTONIC passes `deadline_s`; false on timeout
  /// (and if poll fails: the caller then sees no reply, never an exception in the loop).
  bool WaitReadable(double deadline_s);

  const std::string& listen_text() const { return listen_text_; }
  const std::string& peer_text() const { return peer_text_; }

 private:
  int fd_ = -1;
  sockaddr_in peer_{};
  std::string listen_text_, peer_text_;
};

}  // namespace velbench::drive
