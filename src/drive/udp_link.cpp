// SPDX-License-Identifier: Apache-2.0
// The drive link's UDP socket (udp_link.hpp).
#include "velbench/drive/udp_link.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <ctime>

#include "velbench/core/errno_text.hpp"

namespace velbench::drive {

sockaddr_in ParseEndpoint(const std::string& text, const std::string& what) {
  const std::string field = "'" + what + "=" + text + "'";
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw DriveLinkError(field + ": expected HOST:PORT");
  const std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() || port < 1 ||
      port > 65535) {
    throw DriveLinkError(field + ": port '" + port_text + "' is not a number in 1..65535");
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) == 1) return addr;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw DriveLinkError(field + ": cannot resolve host '" + host + "' (" + ::gai_strerror(rc) + ")");
  }
  addr.sin_addr = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr;
  ::freeaddrinfo(found);
  return addr;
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
  for (;;) {
    const double left = deadline_s - MonotonicSeconds();
    if (left <= 0.0) return false;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left);
    ts.tv_nsec = static_cast<long>((left - static_cast<double>(ts.tv_sec)) * 1e9);
    pollfd p{fd_, POLLIN, 0};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;  // a broken socket: the caller sees no reply (missed cycles)
  }
}

double MonotonicSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

std::int64_t MonotonicMicros() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace velbench::drive
