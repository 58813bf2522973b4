// SPDX-License-Identifier: Apache-2.0
// The SocketCAN transport (socketcan:IFACE) and SocketCanAvailable.
#include "bus_impl.hpp"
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

namespace velbench::can {
namespace detail {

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

}  // namespace velbench::can
