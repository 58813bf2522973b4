// SPDX-License-Identifier: Apache-2.0
// The helpers of bus_impl.hpp that the transports share: the classic-frame check and the
// readable-or-deadline wait; and the public monotonic sleep (can_bus.hpp) they pace with.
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

namespace velbench::can::detail {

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

}  // namespace velbench::can::detail

namespace velbench::can {

void SleepUntil(double until_s) {
  timespec ts{};
  const double whole = std::floor(until_s);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>((until_s - whole) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace velbench::can
