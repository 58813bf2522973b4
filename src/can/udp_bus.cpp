// SPDX-License-Identifier: Apache-2.0
// The UDP transport: cannelloni version 2 datagrams between two fixed endpoints (docs/can.md).
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <vector>

#include "bus_impl.hpp"
#include "velbench/core/errno_text.hpp"
#include "velbench/io/udp_socket.hpp"

namespace velbench::can::detail {
namespace {

constexpr const char* kUdpSyntax = " (syntax: udp:listen=HOST:PORT,peer=HOST:PORT)";
// Bursts of frames from a bridged bus should wait in the kernel, not be dropped there, while the
// receiver thread is descheduled; the kernel caps the request at net.core.rmem_max.
constexpr int kReceiveBufferBytes = 1 << 20;

uint32_t LoadBe32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

// One endpoint of the URL ("127.0.0.1:5001"), resolved to an IPv4 address.
sockaddr_in ParseEndpoint(const std::string& url, std::string_view key, std::string_view value) {
  try {
    return io::ParseUdpEndpoint(value, key);
  } catch (const io::UdpEndpointError& e) {
    throw CanBusError(url, e.what() + std::string(e.syntax() ? kUdpSyntax : ""));
  }
}

class UdpBus final : public CanBus {
 public:
  UdpBus(const std::string& url, const sockaddr_in& listen, const std::string& listen_text, const sockaddr_in& peer)
      : url_(url), peer_(peer), datagram_(kMaxDatagram + 1), pending_(kMaxFramesPerDatagram) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw CanBusError(url, "socket(AF_INET, SOCK_DGRAM): " + core::ErrnoText(errno));
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &kReceiveBufferBytes, sizeof kReceiveBufferBytes);
    // No SO_REUSEADDR: a second bus on the same port must fail here, not share the datagrams.
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&listen), sizeof listen) < 0) {
      const int err = errno;
      ::close(fd_);
      throw CanBusError(url, "udp: cannot bind " + listen_text + ": " + core::ErrnoText(err));
    }
  }
  ~UdpBus() override { ::close(fd_); }
  UdpBus(const UdpBus&) = delete;
  UdpBus& operator=(const UdpBus&) = delete;

  void Send(const can_frame& frame) override {
    if (const std::string why = CheckClassicFrame(frame); !why.empty()) throw CanBusError(url_, why);
    uint8_t buffer[kMaxSingleFrameDatagram];
    const std::size_t size = EncodeCannelloni(frame, seq_no_++, buffer);
    for (;;) {
      // Not connect()ed on purpose: a connected socket would report the peer's ICMP "port
      // unreachable" (peer not started yet) as ECONNREFUSED on the next receive.
      const ssize_t r =
          ::sendto(fd_, buffer, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
      if (r == static_cast<ssize_t>(size)) return;
      if (r < 0 && errno == EINTR) continue;
      // EBADF, EINVAL, ENOTSOCK...: this bus is broken. Everything else (queue full, network
      // unreachable for a moment) loses the datagram, as UDP may do anyway: counted.
      if (r < 0 && (errno == EBADF || errno == EINVAL || errno == ENOTSOCK || errno == EFAULT)) {
        throw CanBusError(url_, "sendto: " + core::ErrnoText(errno));
      }
      sent_dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }

  int Receive(TimedFrame* out, int max, double timeout_s) override {
    if (max <= 0) return 0;
    const double deadline = MonotonicSeconds() + std::max(timeout_s, 0.0);
    int n = 0;
    for (;;) {
      // Frames of the last datagram that did not fit into the caller's array come first.
      while (n < max && pending_next_ < pending_count_) out[n++] = TimedFrame{pending_[pending_next_++], pending_time_};
      if (n == max) return n;
      sockaddr_in from{};
      socklen_t from_len = sizeof from;
      const ssize_t r = ::recvfrom(fd_, datagram_.data(), datagram_.size(), MSG_DONTWAIT,
                                   reinterpret_cast<sockaddr*>(&from), &from_len);
      if (r >= 0) {
        Accept(static_cast<std::size_t>(r), from);
        continue;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) throw CanBusError(url_, "recvfrom: " + core::ErrnoText(errno));
      if (n > 0 || !WaitReadable(url_, fd_, deadline)) return n;
    }
  }

  long long malformed() const override { return malformed_.load(std::memory_order_relaxed); }
  long long sent_dropped() const override { return sent_dropped_.load(std::memory_order_relaxed); }
  std::string url() const override { return url_; }

 private:
  // One datagram into pending_; anything unusable is counted.
  void Accept(std::size_t size, const sockaddr_in& from) {
    pending_next_ = pending_count_ = 0;
    pending_time_ = MonotonicSeconds();
    // Like cannelloni, only the peer's host may feed the bus (a stray sender on the port
    // would otherwise inject frames into the car).
    if (from.sin_family != AF_INET || from.sin_addr.s_addr != peer_.sin_addr.s_addr) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const CannelloniParse parsed = ParseCannelloni(datagram_.data(), size, pending_.data());
    if (parsed.error != nullptr) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    malformed_.fetch_add(parsed.fd_frames, std::memory_order_relaxed);
    pending_count_ = static_cast<std::size_t>(parsed.frames);
  }

  std::string url_;
  sockaddr_in peer_;
  int fd_ = -1;
  uint8_t seq_no_ = 0;  // Send side
  // Receive side, sized once here: Receive does not allocate.
  std::vector<uint8_t> datagram_;
  std::vector<can_frame> pending_;
  std::size_t pending_next_ = 0;
  std::size_t pending_count_ = 0;
  double pending_time_ = 0.0;
  std::atomic<long long> malformed_{0};
  std::atomic<long long> sent_dropped_{0};
};

}  // namespace

std::size_t EncodeCannelloni(const can_frame& frame, uint8_t seq_no, uint8_t* out) {
  out[0] = kCannelloniVersion;
  out[1] = kCannelloniOpData;
  out[2] = seq_no;
  out[3] = 0;  // count, big-endian: one frame
  out[4] = 1;
  const uint32_t id = frame.can_id;
  out[5] = static_cast<uint8_t>(id >> 24);
  out[6] = static_cast<uint8_t>(id >> 16);
  out[7] = static_cast<uint8_t>(id >> 8);
  out[8] = static_cast<uint8_t>(id);
  out[9] = frame.len;
  std::size_t size = kCannelloniHeaderSize + kCannelloniFrameHeaderSize;
  // cannelloni sends no data bytes for a remote request: its `len` is the requested DLC.
  if ((frame.can_id & CAN_RTR_FLAG) == 0) {
    std::memcpy(out + size, frame.data, frame.len);
    size += frame.len;
  }
  return size;
}

CannelloniParse ParseCannelloni(const uint8_t* data, std::size_t size, can_frame* out) {
  CannelloniParse result;
  const auto fail = [&result](const char* why) {
    result.frames = 0;
    result.fd_frames = 0;
    result.error = why;
    return result;
  };
  if (size < kCannelloniHeaderSize) return fail("shorter than the 5-byte header");
  // Longer could announce more than kMaxFramesPerDatagram frames, beyond the room in `out`.
  if (size > kMaxDatagram) return fail("longer than the largest UDP datagram");
  if (data[0] != kCannelloniVersion) return fail("not version 2");
  if (data[1] != kCannelloniOpData) return fail("op code is not DATA (0)");
  const std::size_t count = (std::size_t{data[3]} << 8) | data[4];
  std::size_t pos = kCannelloniHeaderSize;
  for (std::size_t i = 0; i < count; ++i) {
    if (size - pos < kCannelloniFrameHeaderSize) return fail("fewer frames than its count");
    const uint32_t id = LoadBe32(data + pos);
    const uint8_t len_byte = data[pos + 4];
    pos += kCannelloniFrameHeaderSize;
    const bool fd = (len_byte & kCannelloniFdFlag) != 0;
    const std::size_t len = len_byte & ~kCannelloniFdFlag & 0xFFu;
    if (fd) {
      if (size - pos < 1) return fail("CAN FD frame without its flags byte");
      pos += 1;
      if (len > kCannelloniMaxFdLen) return fail("CAN FD frame longer than 64 bytes");
    } else {
      if (len > CAN_MAX_DLEN) return fail("classic frame longer than 8 bytes");
      if ((id & CAN_EFF_FLAG) == 0 && (id & CAN_EFF_MASK) > CAN_SFF_MASK) return fail("11-bit id beyond 0x7FF");
    }
    const std::size_t payload = (!fd && (id & CAN_RTR_FLAG) != 0) ? 0 : len;
    if (size - pos < payload) return fail("frame data cut short");
    if (fd) {
      ++result.fd_frames;  // well formed, but this bus carries classic frames only
    } else {
      can_frame& f = out[result.frames++];
      f = can_frame{};
      f.can_id = id;
      f.len = static_cast<uint8_t>(len);
      std::memcpy(f.data, data + pos, payload);
    }
    pos += payload;
  }
  if (pos != size) return fail("bytes after the frames its count announces");
  return result;
}

std::unique_ptr<CanBus> OpenUdpBus(const std::string& url, std::string_view rest) {
  std::string_view listen_text, peer_text;
  bool have_listen = false, have_peer = false;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw CanBusError(url, "udp: expected key=value, got '" + std::string(item) + "'" + kUdpSyntax);
    }
    const std::string_view key = item.substr(0, eq), value = item.substr(eq + 1);
    bool* seen = key == "listen" ? &have_listen : key == "peer" ? &have_peer : nullptr;
    if (seen == nullptr) {
      throw CanBusError(url, "udp: unknown key '" + std::string(key) + "' (known: listen, peer)" + kUdpSyntax);
    }
    if (*seen) throw CanBusError(url, "udp: '" + std::string(key) + "' given twice");
    *seen = true;
    (key == "listen" ? listen_text : peer_text) = value;
  }
  if (!have_listen) throw CanBusError(url, std::string("udp: missing 'listen=HOST:PORT'") + kUdpSyntax);
  if (!have_peer) throw CanBusError(url, std::string("udp: missing 'peer=HOST:PORT'") + kUdpSyntax);
  const sockaddr_in listen = ParseEndpoint(url, "listen", listen_text);
  const sockaddr_in peer = ParseEndpoint(url, "peer", peer_text);
  return std::make_unique<UdpBus>(url, listen, std::string(listen_text), peer);
}

}  // namespace velbench::can::detail
