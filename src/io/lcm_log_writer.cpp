// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/lcm_log_writer.hpp"
#include "velbench/core/errno_text.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <utility>

// The records are encoded here rather than by LCM's lcm_eventlog_write_event: that one writes
// each field through a stdio FILE*, which writes its buffer out at any byte, so after an I/O
// error (a file-size limit, a full disk) the file ends in a torn record and the number of
// complete records is unknown. Encoding the records into our own buffer keeps every record's end
// offset, so a failure truncates the file back to its last complete record and says which it is.
// The format is lcm eventlog's (lcm/eventlog.c, LCM 1.3.1), read back by lcm::LogFile in the tests.

namespace velbench::io {
namespace {

constexpr std::uint32_t kLcmLogMagic = 0xEDA1DA01;

void PutBigEndian(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int shift = 8 * (bytes - 1); shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

std::string EventText(long long events, std::int64_t last_utime_us) {
  if (events == 0) return "the log has no complete event";
  char text[96];
  std::snprintf(text, sizeof text, "the log ends after event %lld (t = %.6f s)", events - 1,
                static_cast<double>(last_utime_us) * 1e-6);
  return text;
}

}  // namespace

LcmLogWriter::LcmLogWriter(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    throw std::runtime_error("LcmLogWriter: cannot open '" + path_ + "' for writing: " + core::ErrnoText(err));
  }
  pending_.reserve(kBufferBytes + 4096);
}

LcmLogWriter::~LcmLogWriter() {
  try {
    Close();
  } catch (...) {  // destructors must not throw; call Close() to see the error
  }
}

LcmLogWriter::LcmLogWriter(LcmLogWriter&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)),
      pending_(std::move(other.pending_)),
      pending_ends_(std::move(other.pending_ends_)),
      events_(other.events_),
      file_events_(other.file_events_),
      last_utime_us_(other.last_utime_us_),
      file_last_utime_us_(other.file_last_utime_us_),
      file_bytes_(other.file_bytes_),
      error_(std::move(other.error_)) {}

LcmLogWriter& LcmLogWriter::operator=(LcmLogWriter&& other) noexcept {
  if (this != &other) {
    try {
      Close();
    } catch (...) {
    }
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
    pending_ = std::move(other.pending_);
    pending_ends_ = std::move(other.pending_ends_);
    events_ = other.events_;
    file_events_ = other.file_events_;
    last_utime_us_ = other.last_utime_us_;
    file_last_utime_us_ = other.file_last_utime_us_;
    file_bytes_ = other.file_bytes_;
    error_ = std::move(other.error_);
  }
  return *this;
}

void LcmLogWriter::WriteEncoded(const std::string& channel, std::int64_t utime_us, const void* data, int size) {
  if (fd_ < 0) throw std::logic_error("LcmLogWriter: write to closed log '" + path_ + "'");
  if (channel.empty() || channel.size() >= 1000) {
    throw std::invalid_argument("LcmLogWriter: channel name must be 1..999 bytes, got " +
                                std::to_string(channel.size()));
  }
  if (size < 0) throw std::invalid_argument("LcmLogWriter: negative message size");
  PutBigEndian(pending_, kLcmLogMagic, 4);
  PutBigEndian(pending_, static_cast<std::uint64_t>(events_), 8);  // the event number: 0, 1, 2, ...
  PutBigEndian(pending_, static_cast<std::uint64_t>(utime_us), 8);
  PutBigEndian(pending_, channel.size(), 4);
  PutBigEndian(pending_, static_cast<std::uint32_t>(size), 4);
  pending_.insert(pending_.end(), channel.begin(), channel.end());
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  pending_.insert(pending_.end(), bytes, bytes + size);
  pending_ends_.push_back({pending_.size(), utime_us});
  ++events_;
  last_utime_us_ = utime_us;
  if (pending_.size() >= kBufferBytes) WriteOut();
}

void LcmLogWriter::WriteOut() {
  std::size_t written = 0;
  while (written < pending_.size()) {
    const ssize_t n = ::write(fd_, pending_.data() + written, pending_.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail("cannot write", n < 0 ? errno : EIO, written);
    written += static_cast<std::size_t>(n);
  }
  file_bytes_ += static_cast<std::int64_t>(written);
  file_events_ = events_;
  file_last_utime_us_ = last_utime_us_;
  pending_.clear();
  pending_ends_.clear();
}

// `written` bytes of pending_ reached the file: cut the file back to the last record they
// complete, close, and remember where the log ends.
void LcmLogWriter::Fail(const std::string& what, int err, std::size_t written) {
  const auto complete = std::upper_bound(pending_ends_.begin(), pending_ends_.end(), written,
                                         [](std::size_t w, const RecordEnd& r) { return w < r.end; });
  const std::size_t kept = complete == pending_ends_.begin() ? 0 : std::prev(complete)->end;
  events_ = file_events_ + (complete - pending_ends_.begin());
  last_utime_us_ = kept == 0 ? file_last_utime_us_ : std::prev(complete)->utime_us;
  std::string truncated;
  if (::ftruncate(fd_, file_bytes_ + static_cast<std::int64_t>(kept)) != 0) {
    truncated = "; cannot cut its torn tail: " + core::ErrnoText(errno);
  }
  ::close(std::exchange(fd_, -1));
  error_ = "LcmLogWriter: " + what + " '" + path_ + "': " + core::ErrnoText(err) + "; " +
           EventText(events_, last_utime_us_) + truncated;
  pending_.clear();
  pending_ends_.clear();
  file_events_ = events_;
  file_last_utime_us_ = last_utime_us_;
  throw std::runtime_error(error_);
}

void LcmLogWriter::Flush() {
  if (fd_ < 0) return;
  WriteOut();
}

void LcmLogWriter::Close() {
  if (fd_ < 0) return;
  WriteOut();
  // fsync also reports deferred write-back errors that close would not; EINVAL: not a file.
  if (::fsync(fd_) != 0 && errno != EINVAL) Fail("cannot sync", errno, pending_.size());
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0 && errno != EINTR) {
    const int err = errno;
    throw std::runtime_error("LcmLogWriter: cannot close '" + path_ + "': " + core::ErrnoText(err));
  }
}

}  // namespace velbench::io
