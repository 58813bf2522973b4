// SPDX-License-Identifier: Apache-2.0
// The helpers of bus_impl.hpp that the transports share: the classic-frame check and the
// readable-or-deadline wait that throws.
#include "bus_impl.hpp"
#include "velbench/core/errno_text.hpp"
#include "velbench/io/udp_socket.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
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

bool WaitReadable(const std::string& url, int fd, double deadline_s) {
  const io::Readable r = io::WaitReadable(fd, deadline_s);
  if (r == io::Readable::kFailed) throw CanBusError(url, "poll: " + core::ErrnoText(errno));
  return r == io::Readable::kYes;
}

}  // namespace velbench::can::detail
