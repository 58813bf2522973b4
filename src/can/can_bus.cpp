// SPDX-License-Identifier: Apache-2.0
// OpenCanBus and the SocketCAN transport; the shared helpers of bus_impl.hpp.
#include "velbench/can/can_bus.hpp"
#include "velbench/core/errno_text.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "bus_impl.hpp"

namespace velbench::can {

namespace detail {

std::string CheckClassicFrame(const can_frame& frame) {
  char text[128];
  if (frame.len > CAN_MAX_DLEN) {
    std::snprintf(text, sizeof text, "cannot send a frame of %u bytes (classic CAN: 0..8)", unsigned{frame.len});
    return text;
  }
  if ((frame.can_id & CAN_EFF_FLAG) == 0 && (frame.can_id & CAN_EFF_MASK) > CAN_SFF_MASK) {
    std::snprintf(text, sizeof text, "cannot send 11-bit id 0x%X: beyond 0x7FF (CAN_EFF_FLAG marks 29-bit ids)",
                  unsigned{frame.can_id & CAN_EFF_MASK});
    return text;
  }
  return {};
}

void SleepUntil(double until_s) {
  timespec ts{};
  const double whole = std::floor(until_s);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>((until_s - whole) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Waits until `fd` is readable or CLOCK_MONOTONIC passes `deadline_s`; false on timeout.
bool WaitReadable(const std::string& url, int fd, double deadline_s) {
  for (;;) {
    const double left = deadline_s - MonotonicSeconds();
    if (left <= 0.0) return false;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left);
    ts.tv_nsec = static_cast<long>((left - static_cast<double>(ts.tv_sec)) * 1e9);
    pollfd p{fd, POLLIN, 0};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) throw CanBusError(url, "poll: " + core::ErrnoText(errno));
  }
}

namespace {

// Why socket(AF_CAN) failed, in the words OpenCanBus and SocketCanAvailable share.
std::string NoSocketCanReason(int err) {
  std::string call = "socket(AF_CAN): " + core::ErrnoText(err);
  if (err == EAFNOSUPPORT) return "this kernel has no SocketCAN support (" + call + ")";
  return call;
}

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus(const std::string& url, const std::string& iface) : url_(url) {
    fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd_ < 0) throw CanBusError(url, NoSocketCanReason(errno));
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, iface.data(), iface.size());  // length checked by the caller
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
      const int err = errno;
      ::close(fd_);
      std::string reason = "no network interface '" + iface + "' (SIOCGIFINDEX: " + core::ErrnoText(err) + ")";
      if (err == ENODEV)
        reason += "; a virtual one: ip link add dev " + iface + " type vcan && ip link set up " + iface;
      throw CanBusError(url, reason);
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
      const int err = errno;
      ::close(fd_);
      throw CanBusError(url, "cannot bind to '" + iface + "': " + core::ErrnoText(err));
    }
  }
  ~SocketCanBus() override { ::close(fd_); }
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  void Send(const can_frame& frame) override {
    if (const std::string why = CheckClassicFrame(frame); !why.empty()) throw CanBusError(url_, why);
    for (;;) {
      if (::send(fd_, &frame, sizeof frame, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof frame)) return;
      if (errno == EINTR) continue;
      // A full transmit queue (bus off, nobody acknowledging) is a dropped frame, not an error:
      // the loop keeps running and the safety monitor sees the car stop answering.
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
        sent_dropped_.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      throw CanBusError(url_, "write: " + core::ErrnoText(errno));
    }
  }

  int Receive(TimedFrame* out, int max, double timeout_s) override {
    if (max <= 0) return 0;
    const double deadline = MonotonicSeconds() + std::max(timeout_s, 0.0);
    int n = 0;
    while (n < max) {
      can_frame f{};
      const ssize_t r = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
      if (r == static_cast<ssize_t>(sizeof f)) {
        out[n++] = TimedFrame{f, MonotonicSeconds()};
        continue;
      }
      if (r >= 0) {  // not a classic frame (CAN FD frames are not enabled on the socket)
        malformed_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) throw CanBusError(url_, "read: " + core::ErrnoText(errno));
      if (n > 0 || !WaitReadable(url_, fd_, deadline)) break;
    }
    return n;
  }

  long long malformed() const override { return malformed_.load(std::memory_order_relaxed); }
  long long sent_dropped() const override { return sent_dropped_.load(std::memory_order_relaxed); }
  std::string url() const override { return url_; }

 private:
  std::string url_;
  int fd_ = -1;
  std::atomic<long long> malformed_{0};
  std::atomic<long long> sent_dropped_{0};
};

}  // namespace

std::unique_ptr<CanBus> OpenSocketCanBus(const std::string& url, std::string_view rest) {
  if (rest.empty()) throw CanBusError(url, "no interface given (socketcan:IFACE, e.g. socketcan:vcan0)");
  if (rest.size() >= IFNAMSIZ) {
    throw CanBusError(url, "interface name '" + std::string(rest) + "' is longer than " + std::to_string(IFNAMSIZ - 1) +
                               " characters");
  }
  return std::make_unique<SocketCanBus>(url, std::string(rest));
}

}  // namespace detail

namespace {

constexpr const char* kKnownTransports =
    "known: socketcan:IFACE, udp:listen=HOST:PORT,peer=HOST:PORT, log:FILE[?speed=X|?fast]";

}  // namespace

CanBusError::CanBusError(const std::string& url, const std::string& reason)
    : std::runtime_error("CAN bus '" + url + "': " + reason), url_(url), reason_(reason) {}

CanBus::~CanBus() = default;

std::unique_ptr<CanBus> OpenCanBus(const std::string& url) {
  const std::string_view u = url;
  const auto colon = u.find(':');
  const std::string_view transport = u.substr(0, colon);
  const std::string_view rest = colon == std::string_view::npos ? std::string_view{} : u.substr(colon + 1);
  if (colon != std::string_view::npos) {
    if (transport == "socketcan") return detail::OpenSocketCanBus(url, rest);
    if (transport == "udp") return detail::OpenUdpBus(url, rest);
    if (transport == "log") return detail::OpenLogBus(url, rest);
  }
  if (url.empty()) throw CanBusError(url, std::string("empty URL (") + kKnownTransports + ")");
  throw CanBusError(url, "unknown CAN transport '" + std::string(transport) + "' (" + kKnownTransports + ")");
}

bool SocketCanAvailable(std::string* why) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (why != nullptr) *why = detail::NoSocketCanReason(errno);
    return false;
  }
  ::close(fd);
  if (why != nullptr) why->clear();
  return true;
}

double MonotonicSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

can_frame ToLinuxFrame(const io::CanFrame& frame) {
  if (frame.len > CAN_MAX_DLEN) {
    throw std::invalid_argument("CAN frame of " + std::to_string(frame.len) + " bytes: classic CAN carries 0..8");
  }
  const uint32_t max_id = frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  if (frame.id > max_id) {
    throw std::invalid_argument("CAN id " + std::to_string(frame.id) + " beyond " + (frame.extended ? "29" : "11") +
                                " bits");
  }
  can_frame out{};
  out.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u) | (frame.remote ? CAN_RTR_FLAG : 0u);
  out.len = frame.len;
  if (!frame.remote) std::copy_n(frame.data.begin(), frame.len, out.data);
  return out;
}

io::CanFrame FromLinuxFrame(const can_frame& frame, double time_s) {
  io::CanFrame out;
  out.extended = (frame.can_id & CAN_EFF_FLAG) != 0;
  out.remote = (frame.can_id & CAN_RTR_FLAG) != 0;
  out.id = frame.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.len = std::min<uint8_t>(frame.len, CAN_MAX_DLEN);
  if (!out.remote) std::copy_n(frame.data, out.len, out.data.begin());
  out.time_s = time_s;
  return out;
}

}  // namespace velbench::can
