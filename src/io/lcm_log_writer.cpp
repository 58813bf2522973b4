// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/lcm_log_writer.hpp"
#include "velbench/core/errno_text.hpp"

#include <lcm/eventlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

// lcm_eventlog_t (C API) rather than lcm::LogFile: LogFile has no close() (only its destructor)
// and does not expose errno; its writeEvent also copies the channel into a std::string member
// per event. With the C API Close() is explicit, errors are checked (fflush/fsync on its FILE*)
// before lcm_eventlog_destroy, which ignores them, and the header needs no LCM include.

namespace velbench::io {
namespace {}  // namespace

LcmLogWriter::LcmLogWriter(std::string path) : path_(std::move(path)) {
  errno = 0;
  log_ = lcm_eventlog_create(path_.c_str(), "w");  // fopen(path, "wb") inside
  if (log_ == nullptr) {
    const int err = errno;
    throw std::runtime_error("LcmLogWriter: cannot open '" + path_ + "' for writing: " + core::ErrnoText(err));
  }
}

LcmLogWriter::~LcmLogWriter() {
  try {
    Close();
  } catch (...) {  // destructors must not throw; call Close() to see the error
  }
}

LcmLogWriter::LcmLogWriter(LcmLogWriter&& other) noexcept
    : path_(std::move(other.path_)),
      log_(std::exchange(other.log_, nullptr)),
      buffer_(std::move(other.buffer_)),
      events_(other.events_) {}

LcmLogWriter& LcmLogWriter::operator=(LcmLogWriter&& other) noexcept {
  if (this != &other) {
    try {
      Close();
    } catch (...) {
    }
    path_ = std::move(other.path_);
    log_ = std::exchange(other.log_, nullptr);
    buffer_ = std::move(other.buffer_);
    events_ = other.events_;
  }
  return *this;
}

void LcmLogWriter::WriteEncoded(const std::string& channel, std::int64_t utime_us, const void* data, int size) {
  if (log_ == nullptr) throw std::logic_error("LcmLogWriter: write to closed log '" + path_ + "'");
  if (channel.empty() || channel.size() >= 1000) {
    throw std::invalid_argument("LcmLogWriter: channel name must be 1..999 bytes, got " +
                                std::to_string(channel.size()));
  }
  if (size < 0) throw std::invalid_argument("LcmLogWriter: negative message size");
  lcm_eventlog_event_t event{};
  event.timestamp = utime_us;
  event.channellen = static_cast<std::int32_t>(channel.size());
  event.datalen = size;
  event.channel = const_cast<char*>(channel.data());  // LCM only reads these
  event.data = const_cast<void*>(data);
  errno = 0;
  if (lcm_eventlog_write_event(log_, &event) != 0) {
    const int err = errno;
    throw std::runtime_error("LcmLogWriter: cannot write event " + std::to_string(events_) + " to '" + path_ +
                             "': " + core::ErrnoText(err));
  }
  ++events_;
}

void LcmLogWriter::Flush() {
  if (log_ == nullptr) return;
  if (std::fflush(log_->f) != 0) {
    const int err = errno;
    throw std::runtime_error("LcmLogWriter: cannot flush '" + path_ + "': " + core::ErrnoText(err));
  }
}

void LcmLogWriter::Close() {
  if (log_ == nullptr) return;
  lcm_eventlog_t* log = std::exchange(log_, nullptr);
  int err = 0;
  errno = 0;
  if (std::fflush(log->f) != 0 || std::ferror(log->f) != 0) err = errno != 0 ? errno : EIO;
  if (err == 0 && ::fsync(::fileno(log->f)) != 0 && errno != EINVAL) err = errno;  // EINVAL: not a file
  // lcm_eventlog_destroy = fflush + fclose + free, results ignored: the checks above are what
  // reports errors (fsync also reports deferred write-back errors that fclose would).
  lcm_eventlog_destroy(log);
  if (err != 0) throw std::runtime_error("LcmLogWriter: cannot close '" + path_ + "': " + core::ErrnoText(err));
}

}  // namespace velbench::io
