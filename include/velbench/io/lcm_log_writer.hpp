// SPDX-License-Identifier: Apache-2.0
#pragma once
// LCM log files (the lcm-logger format, readable by lcm-logplayer, lcm-spy, lcm.EventLog in
// Python and lcm::LogFile in C++) written directly by the simulator, without a UDP round trip.
//
// Usage:
//   LcmLogWriter log("run.lcmlog");                       // throws std::runtime_error
//   velbench::bench_state_t s{};  s.utime = t_us;  ...     // generated from lcmtypes/velbench
//   log.Write(kStateChannel, t_us, s);                     // one event; any lcm-gen C++ type
//   log.Flush();                                           // e.g. once per second, or on SIGINT
//   log.Close();                                           // also done by the destructor
//
// Event timestamp: `utime_us` is stored as the event's timestamp. LCM documents that field as
// "microseconds since the UNIX epoch" (receive time); velbench passes simulated time since run
// start instead, so tools that print it as a date show 1970. lcm-logplayer only uses the
// differences between events, so such a log plays back at simulated real time (?speed= scales).
// Event numbers are assigned by LCM: 0, 1, 2, ... in write order.
//
// Durability (what LCM 1.3.1 actually gives, lcm_eventlog_t over a buffered stdio FILE*):
//   - After Close() every record is complete: flushed, fsync'ed and closed. Close() throws if
//     flushing failed (e.g. disk full); the destructor closes too but swallows errors.
//   - After Flush() every record written so far is in the kernel (survives a crash of this
//     process, not a power loss) and the file ends on a record boundary.
//   - A crash between flushes can lose the unflushed tail AND can leave the last record torn:
//     stdio writes out its buffer when it is full, at any byte, not at record boundaries. This is
//     harmless for the LCM readers (lcm_eventlog_read_next_event, hence lcm-logplayer,
//     lcm::LogFile and Python lcm.EventLog): a short read is treated as end of log, so every
//     complete record before the torn one is read and the torn bytes are ignored.
//   - A failed Write (I/O error) can also leave a torn record; it throws, and the writer should
//     not be used further except to Close().
//
// Not thread-safe: one writer per thread (or lock around it).

#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "velbench/io/lcm_channels.hpp"

struct _lcm_eventlog_t;  // lcm/eventlog.h, kept out of this header

namespace velbench::io {

/// What lcm-gen's C++ classes provide (the message is encoded with its type fingerprint).
template <class Msg>
concept LcmMessage = requires(const Msg& m, void* buf) {
  { m.getEncodedSize() } -> std::convertible_to<int>;
  { m.encode(buf, 0, 0) } -> std::convertible_to<int>;
};

class LcmLogWriter {
 public:
  /// Creates (truncates) `path`. Throws std::runtime_error naming the path and the errno text.
  explicit LcmLogWriter(std::string path);
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;
  LcmLogWriter(LcmLogWriter&& other) noexcept;
  LcmLogWriter& operator=(LcmLogWriter&& other) noexcept;

  /// Encodes `msg` into a buffer reused across calls (it only grows, so no allocation once it
  /// holds the largest message) and appends one event. `channel` must be 1..999 bytes (LCM's
  /// readers reject anything else): std::invalid_argument. Write after Close(): std::logic_error.
  /// Encoding or I/O failure: std::runtime_error.
  template <LcmMessage Msg>
  void Write(const std::string& channel, std::int64_t utime_us, const Msg& msg) {
    const int size = msg.getEncodedSize();
    if (size < 0) throw std::runtime_error("LcmLogWriter: cannot size message for " + channel);
    if (buffer_.size() < static_cast<std::size_t>(size)) buffer_.resize(static_cast<std::size_t>(size));
    if (msg.encode(buffer_.data(), 0, size) != size) {
      throw std::runtime_error("LcmLogWriter: cannot encode message for " + channel);
    }
    WriteEncoded(channel, utime_us, buffer_.data(), size);
  }

  /// Appends an already encoded message (fingerprint included) as one event.
  void WriteEncoded(const std::string& channel, std::int64_t utime_us, const void* data, int size);

  /// Hands all written events to the kernel (fflush). Throws std::runtime_error on I/O errors.
  void Flush();
  /// Flushes, fsyncs and closes. Idempotent; throws std::runtime_error (once) on I/O errors.
  void Close();

  bool is_open() const { return log_ != nullptr; }
  /// Events written successfully (kept after Close()).
  long long events() const { return events_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  _lcm_eventlog_t* log_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  long long events_ = 0;
};

}  // namespace velbench::io
