// SPDX-License-Identifier: Apache-2.0
// OpenCanBus, the factory that picks a transport by URL, and the frame conversions of can_bus.hpp.
#include "velbench/can/can_bus.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bus_impl.hpp"

namespace velbench::can {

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
