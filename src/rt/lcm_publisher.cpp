// SPDX-License-Identifier: Apache-2.0
#include "velbench/rt/lcm_publisher.hpp"

#include <arpa/inet.h>
#include <lcm/lcm.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/can_inputs_t.hpp"
#include "velbench/controller_status_t.hpp"
#include "velbench/energy_state_t.hpp"
#include "velbench/io/lcm_channels.hpp"
#include "velbench/io/lcm_log_writer.hpp"
#include "velbench/loop_stats_t.hpp"
#include "velbench/run_summary_t.hpp"
#include "velbench/bench_command_ack_t.hpp"
#include "velbench/core/errno_text.hpp"

namespace velbench::rt {
namespace {

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The URL the user gave cannot be opened: bad input (exit 2), like a bad CAN URL.
[[noreturn]] void Fail(const std::string& url, const std::string& reason) {
  throw std::invalid_argument("LCM: cannot open '" + url + "': " + reason);
}

bool ParseInt(std::string_view s, long long& out) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && end == s.data() + s.size();
}

// udpm://ADDR:PORT?ttl=N&recv_buf_size=N, as LCM 1.3.1 parses it (either ADDR or PORT may be
// left out for LCM's defaults 239.255.76.67 and 7667). Rejects what LCM would reject with only a
// stderr line, and what it would silently accept but never deliver (see the header).
void CheckUdpmUrl(const std::string& url, std::string_view rest) {
  const std::size_t q = rest.find('?');
  const std::string_view network = rest.substr(0, q);
  std::string_view query = q == std::string_view::npos ? std::string_view{} : rest.substr(q + 1);
  std::string address = "239.255.76.67";
  long long port = 7667;
  if (!network.empty()) {
    const std::size_t colon = network.find(':');
    if (colon != 0) address = std::string(network.substr(0, colon));
    if (colon != std::string_view::npos) {
      const std::string_view p = network.substr(colon + 1);
      if (!ParseInt(p, port) || port < 1 || port > 65535) {
        Fail(url, "bad port '" + std::string(p) + "' (1..65535)");
      }
    }
  }
  in_addr group{};
  if (inet_pton(AF_INET, address.c_str(), &group) != 1) Fail(url, "'" + address + "' is not an IPv4 address");
  if (!IN_MULTICAST(ntohl(group.s_addr))) {
    Fail(url, "'" + address + "' is not a multicast address (224.0.0.0 - 239.255.255.255)");
  }
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    const std::size_t eq = item.find('=');
    const std::string_view key = item.substr(0, eq);
    const std::string_view value = eq == std::string_view::npos ? std::string_view{} : item.substr(eq + 1);
    long long v = 0;
    if (key == "ttl") {
      if (!ParseInt(value, v) || v < 0 || v > 255) Fail(url, "bad ttl '" + std::string(value) + "' (0..255)");
    } else if (key == "recv_buf_size") {
      if (!ParseInt(value, v) || v < 1) Fail(url, "bad recv_buf_size '" + std::string(value) + "' (bytes > 0)");
    } else {
      Fail(url, "unknown udpm option '" + std::string(key) + "' (LCM 1.3.1 knows ttl and recv_buf_size)");
    }
  }
  // A connected UDP socket only looks up the route, it sends nothing.
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) Fail(url, "socket: " + core::ErrnoText(errno));
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr = group;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  const int rc = connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  const int err = errno;
  close(fd);
  if (rc != 0) {
    Fail(url, "no route to multicast group " + address + " (" + core::ErrnoText(err) +
                  "); add one, e.g. `ip route add 224.0.0.0/4 dev lo` for local use");
  }
}

void CheckUrl(const std::string& url) {
  if (url.empty()) return;  // LCM's default
  const std::size_t sep = url.find("://");
  if (sep == std::string::npos) Fail(url, "not of the form provider://network?options");
  const std::string provider = url.substr(0, sep);
  if (provider == "udpm") {
    CheckUdpmUrl(url, std::string_view(url).substr(sep + 3));
  } else if (provider != "tcpq" && provider != "file" && provider != "memq") {
    Fail(url, "unknown provider '" + provider + "' (LCM 1.3.1 has udpm, tcpq, file, memq)");
  }
}

double Us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

}  // namespace

LoopLatencies ToLatencies(const LoopStatistics& s) {
  LoopLatencies l;
  l.wakeup_p50_us = Us(s.wakeup.p50_ns);
  l.wakeup_p99_us = Us(s.wakeup.p99_ns);
  l.wakeup_p999_us = Us(s.wakeup.p999_ns);
  l.wakeup_max_us = Us(s.wakeup.max_ns);
  l.compute_p50_us = Us(s.compute.p50_ns);
  l.compute_p99_us = Us(s.compute.p99_ns);
  l.compute_p999_us = Us(s.compute.p999_ns);
  l.compute_max_us = Us(s.compute.max_ns);
  return l;
}

LoopStats MakeLoopStats(std::int64_t utime_us, const LoopStatistics& s, std::int64_t lcm_dropped) {
  LoopStats m;
  m.utime = utime_us;
  m.steps = s.steps;
  m.overruns = s.overruns;
  m.latency = ToLatencies(s);
  m.lcm_dropped = lcm_dropped;
  return m;
}

LcmPublisher::LcmPublisher(const LcmPublisherOptions& options) : options_(options) {
  if (!(options.poll_interval_s > 0.0)) throw std::invalid_argument("LcmPublisher: poll_interval_s must be > 0");
  if (!(options.log_flush_interval_s > 0.0)) {
    throw std::invalid_argument("LcmPublisher: log_flush_interval_s must be > 0");
  }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    channels_[c] = options.channel_prefix + DefaultChannelName(static_cast<Channel>(c));
  }
  CheckUrl(options.url);
  errno = 0;
  lcm_ = lcm_create(options.url.empty() ? nullptr : options.url.c_str());
  if (lcm_ == nullptr) {
    const int err = errno;
    Fail(options.url, "lcm_create failed" + (err != 0 ? " (" + core::ErrnoText(err) + ")" : std::string()) +
                          "; LCM printed the reason on stderr");
  }
  try {
    if (!options.log_path.empty()) log_ = std::make_unique<io::LcmLogWriter>(options.log_path);
    queue_ = std::make_unique<Queue>();
    last_flush_ns_ = SteadyNs();
    thread_ = std::thread([this] { ThreadMain(); });
  } catch (...) {
    lcm_destroy(lcm_);
    throw;
  }
}

LcmPublisher::~LcmPublisher() {
  try {
    Stop();
  } catch (const std::exception& e) {  // a destructor must not throw: say what is incomplete
    std::fprintf(stderr, "velbench: LCM publisher did not stop cleanly: %s\n", e.what());
  }
  lcm_destroy(lcm_);
}

void LcmPublisher::Stop() {
  if (stopped_) return;
  stopped_ = true;
  accepting_.store(false, std::memory_order_relaxed);
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  Drain();  // whatever was posted between the thread's last drain and `accepting_` going false
  CloseLog(maneuver_log_);
  CloseLog(log_);
}

void LcmPublisher::ThreadMain() {
  const auto idle = std::chrono::duration<double>(options_.poll_interval_s);
  for (;;) {
    // Read the flag before draining: everything posted before Stop() set it is then drained.
    const bool stopping = stop_.load(std::memory_order_acquire);
    const bool had_messages = Drain() > 0;
    MaybeFlushLog(false);
    if (stopping) return;
    if (!had_messages) std::this_thread::sleep_for(idle);
  }
}

std::size_t LcmPublisher::Drain() {
  std::size_t n = 0;
  OutMessage m;
  while (queue_->TryPop(m)) {
    const std::size_t channel = m.index();
    const auto* status = std::get_if<telemetry::BenchStatus>(&m);
    const auto mark = status != nullptr ? status->maneuver_log : telemetry::BenchStatus::ManeuverLog::kKeep;
    if (mark == telemetry::BenchStatus::ManeuverLog::kOpen) OpenManeuverLog(status->maneuver_log_token);
    std::visit(
        [&](const auto& x) {
          auto msg = ToLcm(x);
          Send(channel, x.utime, msg);
        },
        m);
    if (mark == telemetry::BenchStatus::ManeuverLog::kClose) CloseLog(maneuver_log_);
    ++n;
  }
  return n;
}

template <class Lcm>
void LcmPublisher::Send(std::size_t channel, std::int64_t utime, Lcm& msg) {
  msg.seq = seq_[channel]++;
  const int size = msg.getEncodedSize();
  if (buffer_.size() < static_cast<std::size_t>(size)) buffer_.resize(static_cast<std::size_t>(size));
  if (size < 0 || msg.encode(buffer_.data(), 0, size) != size) {
    errors_[channel].fetch_add(1, std::memory_order_relaxed);
    std::lock_guard lock(error_mutex_);
    last_error_ = "cannot encode a message for " + channels_[channel];
    return;
  }
  PublishEncoded(channel, utime, size);
}

void LcmPublisher::PublishEncoded(std::size_t channel, std::int64_t utime, int size) {
  errno = 0;
  if (lcm_publish(lcm_, channels_[channel].c_str(), buffer_.data(), static_cast<unsigned int>(size)) == 0) {
    published_[channel].fetch_add(1, std::memory_order_relaxed);
  } else {
    const int err = errno;
    errors_[channel].fetch_add(1, std::memory_order_relaxed);
    std::lock_guard lock(error_mutex_);
    last_error_ =
        "lcm_publish on " + channels_[channel] + " failed" + (err != 0 ? ": " + core::ErrnoText(err) : std::string());
  }
  for (std::unique_ptr<io::LcmLogWriter>* log : {&log_, &maneuver_log_}) {
    if (*log) {
      OnLog(*log, [&](io::LcmLogWriter& w) { w.WriteEncoded(channels_[channel], utime, buffer_.data(), size); });
      log_events_.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

template <class Op>
void LcmPublisher::OnLog(std::unique_ptr<io::LcmLogWriter>& log, Op&& op) {
  try {
    op(*log);
  } catch (const std::exception& e) {
    RecordFailure(*log, e.what());
    // Logging ends here, at the log's last complete event (LcmLogWriter); publishing goes on.
    try {
      log->Close();
    } catch (...) {
    }
    log.reset();
  }
}

void LcmPublisher::RecordFailure(const io::LcmLogWriter& log, const std::string& error) {
  std::lock_guard lock(error_mutex_);
  log_error_ = error;
  failed_logs_.push_back({log.path(), log.events(), log.last_utime_us(), error});
}

void LcmPublisher::MaybeFlushLog(bool force) {
  const std::int64_t now = SteadyNs();
  if (!force && static_cast<double>(now - last_flush_ns_) < options_.log_flush_interval_s * 1e9) return;
  last_flush_ns_ = now;
  for (std::unique_ptr<io::LcmLogWriter>* log : {&log_, &maneuver_log_}) {
    if (*log) OnLog(*log, [](io::LcmLogWriter& w) { w.Flush(); });
  }
}

void LcmPublisher::CloseLog(std::unique_ptr<io::LcmLogWriter>& log) {
  if (!log) return;
  try {
    log->Close();
  } catch (const std::exception& e) {
    RecordFailure(*log, e.what());
  }
  log.reset();
}

void LcmPublisher::PrepareManeuverLog(std::int64_t token, const std::string& path) {
  std::lock_guard lock(error_mutex_);
  pending_maneuver_logs_[token] = path;
}

void LcmPublisher::OpenManeuverLog(std::int64_t token) {
  std::string path;
  {
    std::lock_guard lock(error_mutex_);
    const auto it = pending_maneuver_logs_.find(token);
    if (it != pending_maneuver_logs_.end()) path = it->second;
    pending_maneuver_logs_.erase(pending_maneuver_logs_.begin(), pending_maneuver_logs_.upper_bound(token));
  }
  CloseLog(maneuver_log_);
  if (path.empty()) return;
  try {
    maneuver_log_ = std::make_unique<io::LcmLogWriter>(path);
  } catch (const std::exception& e) {  // a maneuver log that cannot be opened is one with no event
    std::lock_guard lock(error_mutex_);
    log_error_ = e.what();
    failed_logs_.push_back({path, 0, -1, e.what()});
  }
}

LcmPublisherStats LcmPublisher::Stats() const {
  LcmPublisherStats s;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    ChannelStats& ch = s.channels[c];
    ch.channel = channels_[c];
    ch.published = published_[c].load(std::memory_order_relaxed);
    ch.dropped = dropped_[c].load(std::memory_order_relaxed);
    ch.errors = errors_[c].load(std::memory_order_relaxed);
    s.published += ch.published;
    s.dropped += ch.dropped;
    s.errors += ch.errors;
  }
  s.log_events = log_events_.load(std::memory_order_relaxed);
  std::lock_guard lock(error_mutex_);
  s.last_error = last_error_;
  s.log_error = log_error_;
  s.failed_logs = failed_logs_;
  return s;
}

std::int64_t LcmPublisher::dropped() const {
  std::int64_t n = 0;
  for (const auto& d : dropped_) n += d.load(std::memory_order_relaxed);
  return n;
}

}  // namespace velbench::rt
