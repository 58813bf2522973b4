// SPDX-License-Identifier: Apache-2.0
// The drive link's UDP socket (udp_link.hpp).
#include "velbench/drive/udp_link.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include "velbench/core/errno_text.hpp"
#include "velbench/io/udp_socket.hpp"

namespace velbench::drive {

sockaddr_in ParseEndpoint(const std::string& text, const std::string& what) {
  try {
    return io::ParseUdpEndpoint(text, what);
  } catch (const io::UdpEndpointError& e) {
    throw DriveLinkError(e.what());
  }
}

UdpLink::UdpLink(const std::string& listen, const std::string& peer) : listen_text_(listen), peer_text_(peer) {
  const sockaddr_in local = ParseEndpoint(listen, "listen");
  peer_ = ParseEndpoint(peer, "peer");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw DriveLinkError("socket(AF_INET, SOCK_DGRAM): " + core::ErrnoText(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) < 0) {
    const int err = errno;
    ::close(fd_);
    throw DriveLinkError("cannot bind " + listen + ": " + core::ErrnoText(err));
  }
}

UdpLink::~UdpLink() { ::close(fd_); }

bool UdpLink::Send(const std::uint8_t* data, std::size_t size) {
  for (;;) {
    const ssize_t r = ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (r == static_cast<ssize_t>(size)) return true;
    if (r < 0 && errno == EINTR) continue;
    return false;  // queue full, network unreachable for a moment: lost, as UDP may lose it anyway
  }
}

long UdpLink::Receive(std::uint8_t* buffer, std::size_t capacity, bool& from_peer) {
  for (;;) {
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    // MSG_TRUNC: the datagram's real size, so that an oversized one shows as such.
    const ssize_t r =
        ::recvfrom(fd_, buffer, capacity, MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (r >= 0) {
      from_peer = from.sin_family == AF_INET && from.sin_addr.s_addr == peer_.sin_addr.s_addr;
      return static_cast<long>(r);
    }
    if (errno == EINTR) continue;
    return -1;  // EAGAIN: nothing there; anything else is not a datagram either
  }
}

bool UdpLink::WaitReadable(double deadline_s) {
  // A broken socket (kFailed): the caller sees no reply (missed cycles), never an exception.
  return io::WaitReadable(fd_, deadline_s) == io::Readable::kYes;
}

}  // namespace velbench::drive
