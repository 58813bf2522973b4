// SPDX-License-Identifier: Apache-2.0
#pragma once
// LCM telemetry out of the real-time loop. The loop thread only copies a small POD message into a
// lock-free SPSC queue (Post: no lock, no allocation, no system call, never blocks; a full queue
// drops the message and counts it). A separate, normal-priority publisher thread drains the
// queue, converts each message to its lcmtypes/velbench type, assigns the channel's `seq`,
// encodes and publishes it, and optionally appends it to an LCM log (io::LcmLogWriter).
//
// Usage:
//   LcmPublisherOptions o;  o.url = "udpm://239.255.76.67:7667?ttl=0";  o.log_path = "run.lcmlog";
//   LcmPublisher pub(o);                        // throws std::runtime_error naming the URL
//   RT thread:   BenchState s{};  s.utime = t_us;  ...;  pub.Post(s);   // false: dropped (counted)
//   any thread:  LcmPublisherStats st = pub.Stats();
//   pub.Stop();  // after the RT thread stopped posting: publishes what is queued, closes the log
//
// Messages: one POD struct per lcm type, the same fields minus `seq` (assigned by the publisher
// thread per channel: 0, 1, 2, ... in publish order, so a subscriber sees a network loss as a gap;
// queue drops never get a seq, they are counted in dropped() / loop_stats_t.lcm_dropped). Strings
// (status message, trip reason, exit reason) are FixedText, 63 characters at most. Each struct
// goes on its own channel: the io/lcm_channels.hpp name, after `channel_prefix`.
//
// Logs: written on the publisher thread (never the RT thread) through io::LcmLogWriter, flushed
// every log_flush_interval_s (0.1 s) of wall time and whenever 64 KiB are buffered, so a crash
// loses at most the last 0.1 s. An I/O error ends that log at its last complete event
// (Stats().failed_logs says where) and nothing else: publishing and the loop go on.
//
// Delivery: the publisher thread polls the queue (sleeping poll_interval_s when it is empty)
// rather than being woken, because waking it would cost the RT thread a futex system call per
// message. Messages are therefore published up to poll_interval_s (1 ms) late; order is kept.
// A failed lcm_publish (e.g. no route) is counted in `errors`, its seq is used up (receivers see
// a gap) and the last error text is kept; the message still goes to the log.
//
// What LCM 1.3.1 does with bad URLs (checked here, so the error names the problem):
//   - unknown provider ("bogus://"): lcm_create prints 'LCM provider "bogus" not found', NULL;
//   - udpm port outside 1..65535 or not a number, or an address that is not IPv4: NULL with
//     'Bad multicast port/IP address' on stderr; a unicast address (1.2.3.4) fails in
//     IP_ADD_MEMBERSHIP; port 0 is accepted by lcm_create and only fails when publishing (EINVAL);
//   - unknown udpm options and a non-numeric ttl are only warnings, LCM goes on with defaults;
//   - "busy port": a udpm publisher does not bind at all, so it never sees one. Only a subscriber
//     binds, with SO_REUSEADDR/SO_REUSEPORT, so many LCM processes share one multicast port by
//     design; a non-LCM socket holding the port without SO_REUSEADDR makes lcm_subscribe fail
//     ("bind: Address already in use", NULL) while lcm_create and publishing still work. tcpq://
//     to a closed port returns a valid lcm_t (it retries the connection when publishing).
//   - subscribers: LCM queues at most 30 received messages per subscription by default and
//     silently drops the rest while the handler lags; a subscriber of the 10 kHz state channel
//     should raise it (lcm_subscription_set_queue_capacity, Python set_queue_capacity);
//     below that, the kernel drops datagrams that overflow the socket's receive buffer while the
//     subscriber is descheduled. `?recv_buf_size=N` asks for more, capped at net.core.rmem_max
//     (212992 bytes by default, about 100 datagrams on loopback): raise it with
//     `sysctl -w net.core.rmem_max=4194304` on a host that subscribes to every 10 kHz state.
// This constructor rejects all of the above for udpm (ttl 0..255, recv_buf_size > 0) and, for
// udpm, also checks that the kernel has a route to the group (a UDP connect, nothing is sent):
// without one every publish would fail with ENETUNREACH.
//
// Threads: Post from one producer thread only (single-producer queue); Stats, dropped and
// channel from any thread; Stop from the owning thread.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "velbench/core/spsc_queue.hpp"
#include "velbench/rt/rt_loop.hpp"
#include "velbench/telemetry/messages.hpp"

struct _lcm_t;  // lcm/lcm.h, kept out of this header

namespace velbench::io {
class LcmLogWriter;
}

namespace velbench::rt {

inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

using telemetry::Channel;
using telemetry::kChannelCount;
using telemetry::LoopLatencies;
using telemetry::LoopStats;
using telemetry::OutMessage;

/// LoopStatistics (ns) as the µs fields of loop_stats_t / run_summary_t.
LoopLatencies ToLatencies(const LoopStatistics& s);
LoopStats MakeLoopStats(std::int64_t utime_us, const LoopStatistics& s, std::int64_t lcm_dropped);

struct LcmPublisherOptions {
  std::string url = kDefaultLcmUrl;   ///< empty: LCM's default ($LCM_DEFAULT_URL, else its built-in)
  std::string channel_prefix;         ///< e.g. "BENCH2_" -> "BENCH2_VELBENCH_STATE"
  std::string log_path;               ///< non-empty: also write every message to this LCM log
  double poll_interval_s = 1e-3;      ///< publisher thread sleep when the queue is empty
  double log_flush_interval_s = 0.1;  ///< wall time between log flushes (a crash loses at most this)
};

/// A log that an I/O error (a full disk, a file-size limit) ended early: it keeps its complete
/// events, the last at last_utime_us; publishing and the loop went on without it.
struct LogFailure {
  std::string path;
  std::int64_t events = 0;          ///< complete events the file keeps
  std::int64_t last_utime_us = -1;  ///< the time of the last of them (-1: none)
  std::string error;
};

struct ChannelStats {
  std::string channel;         ///< with prefix
  std::int64_t published = 0;  ///< handed to LCM successfully
  std::int64_t dropped = 0;    ///< Post found the queue full (or the publisher stopped)
  std::int64_t errors = 0;     ///< lcm_publish failed
};

struct LcmPublisherStats {
  std::array<ChannelStats, kChannelCount> channels;
  std::int64_t published = 0, dropped = 0, errors = 0;  ///< sums over the channels
  std::int64_t log_events = 0;
  std::string last_error;               ///< last lcm_publish failure; empty if none
  std::string log_error;                ///< the log write/close failure that ended logging; empty if none
  std::vector<LogFailure> failed_logs;  ///< the run's log and maneuver logs that ended early
};

class LcmPublisher {
 public:
  static constexpr std::size_t kQueueCapacity = 16384;  ///< 0.5 s of 3 messages per 10 kHz step

  /// Validates the URL, opens LCM (and the log), starts the publisher thread. Throws
  /// std::runtime_error "LCM: cannot open '<url>': <reason>" (or the log writer's error), and
  /// std::invalid_argument for poll_interval_s / log_flush_interval_s <= 0.
  explicit LcmPublisher(const LcmPublisherOptions& options = {});
  /// Stop(), then closes LCM.
  ~LcmPublisher();
  LcmPublisher(const LcmPublisher&) = delete;
  LcmPublisher& operator=(const LcmPublisher&) = delete;

  /// Producer thread only. Wait-free, no allocation; false when the queue is full or after Stop()
  /// (the message is dropped and counted on its channel).
  bool Post(const OutMessage& message) {
    if (accepting_.load(std::memory_order_relaxed) && queue_->TryPush(message)) return true;
    dropped_[message.index()].fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  /// Any thread but the producer's (it takes a lock): the log that the status message marked
  /// ManeuverLog::kOpen with this `token` (> 0, increasing) opens; it is closed after the status
  /// marked kClose. Every message between the two also goes to it, besides the run's log_path.
  /// A kOpen forgets the paths of smaller tokens (STARTs that were rejected).
  void PrepareManeuverLog(std::int64_t token, const std::string& path);

  /// Stops accepting, publishes everything still queued, joins the thread, closes the log (an
  /// error is reported in Stats().log_error, not thrown). Idempotent. Stop the producer first:
  /// a message posted while Stop runs may stay unpublished.
  void Stop();

  LcmPublisherStats Stats() const;
  /// Total drops over all channels (cheap: relaxed loads; e.g. for loop_stats_t.lcm_dropped).
  std::int64_t dropped() const;
  const std::string& channel(Channel c) const { return channels_[static_cast<std::size_t>(c)]; }
  const std::string& url() const { return options_.url; }

 private:
  using Queue = core::SpscQueue<OutMessage, kQueueCapacity>;
  void ThreadMain();
  std::size_t Drain();  // publishes everything queued; returns how many
  void PublishEncoded(std::size_t channel, std::int64_t utime, int size);
  template <class Lcm>
  void Send(std::size_t channel, std::int64_t utime, Lcm& msg);
  void MaybeFlushLog(bool force);
  template <class Op>
  void OnLog(std::unique_ptr<io::LcmLogWriter>& log, Op&& op);  // op(*log); a failure ends that log
  void CloseLog(std::unique_ptr<io::LcmLogWriter>& log);
  void RecordFailure(const io::LcmLogWriter& log, const std::string& error);
  void OpenManeuverLog(std::int64_t token);

  LcmPublisherOptions options_;
  std::array<std::string, kChannelCount> channels_;
  _lcm_t* lcm_ = nullptr;
  std::unique_ptr<io::LcmLogWriter> log_, maneuver_log_;
  std::map<std::int64_t, std::string> pending_maneuver_logs_;  // token -> path (error_mutex_)
  std::unique_ptr<Queue> queue_;

  std::atomic<bool> accepting_{true};
  std::atomic<bool> stop_{false};
  bool stopped_ = false;
  std::thread thread_;

  // Publisher side (its thread, then Stop's caller after the join).
  std::array<std::int64_t, kChannelCount> seq_{};
  std::vector<std::uint8_t> buffer_;
  std::int64_t last_flush_ns_ = 0;

  std::array<std::atomic<std::int64_t>, kChannelCount> published_{};
  std::array<std::atomic<std::int64_t>, kChannelCount> errors_{};
  std::array<std::atomic<std::int64_t>, kChannelCount> dropped_{};
  std::atomic<std::int64_t> log_events_{0};
  mutable std::mutex error_mutex_;  // last_error_, log_error_: never taken by the producer
  std::string last_error_, log_error_;
  std::vector<LogFailure> failed_logs_;
};

}  // namespace velbench::rt
