// SPDX-License-Identifier: Apache-2.0
#pragma once
// What every UDP endpoint of velbench shares (the CAN bus over UDP in can/, the drives' process
// image in drive/): a "HOST:PORT" text parsed and resolved once, with the error naming the field,
// and the wait for a datagram (or any readable descriptor) up to a CLOCK_MONOTONIC deadline.
//
// Usage:
//   const sockaddr_in peer = io::ParseUdpEndpoint("127.0.0.1:6002", "peer");  // throws UdpEndpointError
//   switch (io::WaitReadable(fd, core::MonotonicSeconds() + 0.001)) {
//     case io::Readable::kYes: ...  case io::Readable::kTimeout: ...
//     case io::Readable::kFailed: ... errno ...   // poll failed (not EINTR: that waits on)
//   }
//
// HOST is an IPv4 address or a name (resolved here with getaddrinfo, never in a loop); PORT
// 1..65535. WaitReadable is one ppoll per wake-up and does not allocate.

#include <netinet/in.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace velbench::io {

/// A bad "HOST:PORT". what(): "'peer=localhost': expected HOST:PORT", "'listen=127.0.0.1:70000':
/// port '70000' is not a number in 1..65535" or "'peer=nohost:1': cannot resolve host 'nohost'
/// (Name or service not known)". syntax(): the first kind (no HOST:PORT at all).
class UdpEndpointError : public std::invalid_argument {
 public:
  UdpEndpointError(const std::string& what, bool syntax) : std::invalid_argument(what), syntax_(syntax) {}
  bool syntax() const { return syntax_; }

 private:
  bool syntax_;
};

/// `text` ("HOST:PORT") as an IPv4 address; `key` names the field in the error ("listen", "peer").
sockaddr_in ParseUdpEndpoint(std::string_view text, std::string_view key);

enum class Readable { kYes, kTimeout, kFailed };

/// Waits until `fd` is readable or CLOCK_MONOTONIC passes `deadline_s`. kFailed: poll failed,
/// errno says why.
Readable WaitReadable(int fd, double deadline_s);

}  // namespace velbench::io
