// SPDX-License-Identifier: Apache-2.0
// Fuzz target: the URLs and endpoints an operator gives (`--can`, `--hardware`, the daemon
// configuration's can.url and hardware.url): every input goes, as text, to
//   io::ParseUdpEndpoint   "HOST:PORT"                     errors: io::UdpEndpointError
//   drive::OpenBenchHardware  sim | udp:listen=..,peer=..[,...]   (drive::ParseUdpDriveUrl)
//                                                              errors: std::invalid_argument
//   can::OpenCanBus        socketcan:IFACE | udp:... | log:FILE[?...]   errors: can::CanBusError
// Nothing may reach the network: this program's socket() fails (EACCES), so OpenCanBus parses a
// udp: or socketcan: URL whole and then reports that it cannot open it, and its getaddrinfo
// resolves only "localhost" (no DNS query). A log: URL is opened only for the file
// "example_pedal.log" (config/maneuvers/, substituted here) or no file at all; other files are
// not read.

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/can/can_bus.hpp"
#include "velbench/drive/hardware_url.hpp"
#include "velbench/io/udp_socket.hpp"

// --- no network: these replace the C library's for this program only ------------------------

extern "C" int socket(int, int, int) noexcept {
  errno = EACCES;
  return -1;
}

// NOLINTNEXTLINE(readability-inconsistent-declaration-parameter-name): glibc's names are reserved
extern "C" int getaddrinfo(const char* name, const char* /*service*/, const addrinfo* /*hints*/, addrinfo** found) {
  if (name == nullptr || std::strcmp(name, "localhost") != 0) return EAI_NONAME;
  auto* addr = new sockaddr_in{};
  addr->sin_family = AF_INET;
  addr->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  *found = new addrinfo{};
  (*found)->ai_family = AF_INET;
  (*found)->ai_socktype = SOCK_DGRAM;
  (*found)->ai_addrlen = sizeof(sockaddr_in);
  (*found)->ai_addr = reinterpret_cast<sockaddr*>(addr);
  return 0;
}

// NOLINTNEXTLINE(readability-inconsistent-declaration-parameter-name): likewise
extern "C" void freeaddrinfo(addrinfo* found) noexcept {
  if (found == nullptr) return;
  delete reinterpret_cast<sockaddr_in*>(found->ai_addr);
  delete found;
}

namespace {

using velbench::fuzz::Require;

void Endpoint(const std::string& text) {
  try {
    const sockaddr_in addr = velbench::io::ParseUdpEndpoint(text, "peer");
    Require(addr.sin_family == AF_INET && ntohs(addr.sin_port) >= 1, "an IPv4 address with a port in 1..65535");
    Require(text.find('\0') == std::string::npos, "a HOST with a NUL byte is not an address nor a name");
  } catch (const velbench::io::UdpEndpointError& e) {
    Require(std::string_view(e.what()).starts_with("'peer="), "the error names the field");
  }
}

void Hardware(const std::string& url) {
  try {
    const std::unique_ptr<velbench::bench::BenchHardware> hw =
        velbench::drive::OpenBenchHardware(url, velbench::bench::TwoWheelParams{}, false);
    Require(hw != nullptr && hw->state() == velbench::bench::HardwareState::kUnconfigured, "unconfigured hardware");
    if (url != "sim") {
      const velbench::drive::UdpDriveOptions o = velbench::drive::ParseUdpDriveUrl(url, true);
      Require(o.lockstep && o.delay_cycles >= 0 && o.delay_cycles <= 1 && o.max_missed_cycles >= 0 &&
                  o.connect_timeout_s > 0.0 && o.lockstep_timeout_s > 0.0,
              "udp: options in range");
    }
  } catch (const std::invalid_argument& e) {
    Require(std::string_view(e.what()).starts_with("bench hardware '"), "the error names the URL");
  }
}

// The log: URL to open, or "" when it names a file other than the one this target may read.
std::string CanUrl(const std::string& url) {
  if (!url.starts_with("log:")) return url;
  const std::string_view rest = std::string_view(url).substr(4);
  const std::string_view path = rest.substr(0, rest.rfind('?'));
  if (path.empty()) return url;
  if (path != "example_pedal.log") return {};
  return "log:" VELBENCH_SOURCE_DIR "/config/maneuvers/example_pedal.log" + std::string(rest.substr(path.size()));
}

void CanBus(const std::string& given) {
  const std::string url = CanUrl(given);
  if (url.empty()) return;
  try {
    const std::unique_ptr<velbench::can::CanBus> bus = velbench::can::OpenCanBus(url);
    Require(bus != nullptr && bus->url() == url && url.starts_with("log:"), "only a log bus opens here");
  } catch (const velbench::can::CanBusError& e) {
    Require(e.url() == url, "the error names the URL");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(velbench::fuzz::AsText(data, size));
  Endpoint(text);
  Hardware(text);
  CanBus(text);
  return 0;
}
