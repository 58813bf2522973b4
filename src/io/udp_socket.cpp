// SPDX-License-Identifier: Apache-2.0
// The shared pieces of the UDP endpoints (udp_socket.hpp).
#include "velbench/io/udp_socket.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <ctime>
#include <string>

#include "velbench/core/monotonic_clock.hpp"

namespace velbench::io {

sockaddr_in ParseUdpEndpoint(std::string_view text, std::string_view key) {
  std::string field(1, '\'');  // appended, not "'" + ...: GCC 12's -Wrestrict false positive
  field.append(key).append("=").append(text).append("': ");
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0) throw UdpEndpointError(field + "expected HOST:PORT", true);
  const std::string host(text.substr(0, colon));
  // inet_pton and getaddrinfo would read "127.0.0.1\0junk" (a YAML "\0") as 127.0.0.1; what()
  // shows the NUL as \0 (a C string would end there).
  if (host.find('\0') != std::string::npos) {
    std::string shown;
    for (const char c : field) shown += c == '\0' ? std::string("\\0") : std::string(1, c);
    throw UdpEndpointError(shown + "HOST has a NUL byte", false);
  }
  const std::string_view port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() || port < 1 ||
      port > 65535) {
    throw UdpEndpointError(field + "port '" + std::string(port_text) + "' is not a number in 1..65535", false);
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) == 1) return addr;
  // A name ("localhost", a bench PC's hostname): resolved once, here, not in the loop.
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw UdpEndpointError(field + "cannot resolve host '" + host + "' (" + ::gai_strerror(rc) + ")", false);
  }
  addr.sin_addr = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr;
  ::freeaddrinfo(found);
  return addr;
}

Readable WaitReadable(int fd, double deadline_s) {
  for (;;) {
    const double left = deadline_s - core::MonotonicSeconds();
    if (left <= 0.0) return Readable::kTimeout;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left);
    ts.tv_nsec = static_cast<long>((left - static_cast<double>(ts.tv_sec)) * 1e9);
    pollfd p{fd, POLLIN, 0};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return Readable::kYes;
    if (r < 0 && errno != EINTR) return Readable::kFailed;
  }
}

}  // namespace velbench::io
