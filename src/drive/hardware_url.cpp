// SPDX-License-Identifier: Apache-2.0
// OpenBenchHardware: the bench hardware by URL (hardware_url.hpp).
#include "velbench/drive/hardware_url.hpp"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/io/text_fields.hpp"

namespace velbench::drive {
namespace {

constexpr const char* kSyntax =
    " (known: sim, udp:listen=HOST:PORT,peer=HOST:PORT[,delay_cycles=0|1][,max_missed=N][,timeout_s=S]"
    "[,lockstep_timeout_s=S])";

[[noreturn]] void Bad(const std::string& url, const std::string& why) {
  throw std::invalid_argument("bench hardware '" + url + "': " + why + kSyntax);
}

// "'key=value'" (built by appending: GCC 12's -Wrestrict misfires on chained operator+ here).
std::string Field(std::string_view key, std::string_view value) {
  std::string s(1, '\'');
  s.append(key).append("=").append(value).append("'");
  return s;
}

std::string Quoted(std::string_view text) {
  std::string s(1, '\'');
  s.append(text).append("'");
  return s;
}

int ParseInt(const std::string& url, std::string_view key, std::string_view value) {
  int v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || end != value.data() + value.size() || v < 0)
    Bad(url, Field(key, value) + " is not a whole number >= 0");
  return v;
}

double ParseSeconds(const std::string& url, std::string_view key, std::string_view value) {
  double v = 0.0;
  if (!io::ParseNumber(value, v) || !std::isfinite(v) || v <= 0.0) Bad(url, Field(key, value) + " is not a time > 0 s");
  return v;
}

constexpr std::string_view kKeys[] = {"listen",     "peer",      "delay_cycles",
                                      "max_missed", "timeout_s", "lockstep_timeout_s"};
constexpr std::size_t kListen = 0, kPeer = 1;

// The index of `key` in kKeys, after setting its option.
std::size_t SetKey(const std::string& url, std::string_view key, std::string_view value, UdpDriveOptions& o) {
  if (key == "listen") {
    o.listen = value;
  } else if (key == "peer") {
    o.peer = value;
  } else if (key == "delay_cycles") {
    o.delay_cycles = ParseInt(url, key, value);
    if (o.delay_cycles > 1) Bad(url, Field(key, value) + ": 0 or 1");
  } else if (key == "max_missed") {
    o.max_missed_cycles = ParseInt(url, key, value);
  } else if (key == "timeout_s") {
    o.connect_timeout_s = ParseSeconds(url, key, value);
  } else if (key == "lockstep_timeout_s") {
    o.lockstep_timeout_s = ParseSeconds(url, key, value);
  } else {
    Bad(url, "unknown key " + Quoted(key));
  }
  return static_cast<std::size_t>(std::find(std::begin(kKeys), std::end(kKeys), key) - std::begin(kKeys));
}

}  // namespace

UdpDriveOptions ParseUdpDriveUrl(const std::string& url, bool lockstep) {
  std::string_view rest = url;
  if (rest.substr(0, 4) != "udp:") Bad(url, "not a udp: URL");
  rest.remove_prefix(4);
  UdpDriveOptions o;
  o.lockstep = lockstep;
  bool seen[std::size(kKeys)] = {};
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos) Bad(url, "expected key=value, got " + Quoted(item));
    const std::string_view key = item.substr(0, eq);
    const std::size_t i = SetKey(url, key, item.substr(eq + 1), o);
    if (seen[i]) Bad(url, Quoted(key) + " given twice");
    seen[i] = true;
  }
  if (!seen[kListen]) Bad(url, "missing 'listen=HOST:PORT'");
  if (!seen[kPeer]) Bad(url, "missing 'peer=HOST:PORT'");
  try {
    ParseEndpoint(o.listen, "listen");
    ParseEndpoint(o.peer, "peer");
  } catch (const DriveLinkError& e) {
    Bad(url, e.what());
  }
  return o;
}

std::unique_ptr<bench::BenchHardware> OpenBenchHardware(const std::string& url,
                                                        const bench::TwoWheelParams& simulated_params, bool lockstep) {
  if (url == "sim") return std::make_unique<bench::SimulatedTwoWheelBench>(simulated_params);
  if (url.rfind("udp:", 0) == 0) return std::make_unique<UdpDriveBench>(ParseUdpDriveUrl(url, lockstep));
  if (url.empty()) Bad(url, "empty URL");
  Bad(url, "unknown hardware " + Quoted(std::string_view(url).substr(0, url.find(':'))));
}

}  // namespace velbench::drive
