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
// Durability. The writer encodes records (lcm eventlog format: magic, event number, timestamp,
// channel and data lengths, big-endian, then channel and data) into its own buffer and hands whole
// buffers to the kernel with write(2), at most kBufferBytes at a time:
//   - After Flush() every record written so far is in the kernel (survives a crash of this
//     process, not a power loss) and the file ends on a record boundary.
//   - Between flushes the buffer is written out whenever it holds kBufferBytes (64 KiB); a crash
//     then loses at most the unwritten buffer and the time since the last Flush() (callers flush
//     on a wall-clock interval: LcmPublisher and LcmReplayRecorder every 0.1 s). A kill during a
//     write(2) can leave the last record torn; the LCM readers (lcm_eventlog_read_next_event,
//     hence lcm-logplayer, lcm::LogFile and Python lcm.EventLog) treat a short read as the end
//     of the log, so every complete record before it is read.
//   - After Close() every record is complete: written, fsync'ed and closed.
//   - An I/O failure (EFBIG at a file-size limit, ENOSPC, EIO) ends the log at its last complete
//     record: the file is truncated back to it, the writer closes, failed() is true, error()
//     says why and where, events() and last_utime_us() describe the log as it stays on disk.
//     The failing call throws std::runtime_error once (the same text as error()); later calls
//     are no-ops (Flush, Close) or std::logic_error (Write).
//
// Not thread-safe: one writer per thread (or lock around it).

#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "velbench/io/lcm_channels.hpp"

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

  /// Hands all written events to the kernel. Throws std::runtime_error on I/O errors (above).
  void Flush();
  /// Flushes, fsyncs and closes. Idempotent; throws std::runtime_error (once) on I/O errors.
  void Close();

  static constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

  bool is_open() const { return fd_ >= 0; }
  /// An I/O error ended the log (it keeps its complete records up to events()).
  bool failed() const { return !error_.empty(); }
  /// Why and where the log ended early; empty unless failed().
  const std::string& error() const { return error_; }
  /// Events written successfully (kept after Close()); after a failure, the events in the file.
  long long events() const { return events_; }
  /// The timestamp of the last of those events; -1 before the first.
  std::int64_t last_utime_us() const { return last_utime_us_; }
  const std::string& path() const { return path_; }

 private:
  struct RecordEnd {
    std::size_t end;  // offset in pending_ just after the record
    std::int64_t utime_us;
  };
  void WriteOut();  // pending_ to the file; Fail() on an error
  [[noreturn]] void Fail(const std::string& what, int err, std::size_t written);

  std::string path_;
  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;   // the message being encoded
  std::vector<std::uint8_t> pending_;  // encoded records not yet written to the file
  std::vector<RecordEnd> pending_ends_;
  long long events_ = 0, file_events_ = 0;  // all written / those in the file
  std::int64_t last_utime_us_ = -1, file_last_utime_us_ = -1;
  std::int64_t file_bytes_ = 0;
  std::string error_;
};

}  // namespace velbench::io
