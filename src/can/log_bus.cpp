// SPDX-License-Identifier: Apache-2.0
// The log transport: a candump log replayed as if it were arriving now.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "bus_impl.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/text_fields.hpp"

namespace velbench::can::detail {
namespace {

constexpr const char* kLogOptions = " (known: speed=X, fast, iface=NAME; e.g. log:drive.log?speed=2&iface=can0)";

class LogBus final : public CanBus {
 public:
  // speed: log seconds per wall-clock second; infinity replays without pacing.
  LogBus(const std::string& url, const io::CandumpReadResult& log, double speed)
      : url_(url), speed_(speed), malformed_(log.malformed_lines + log.fd_frames) {
    frames_.reserve(log.frames.size());
    const double t0 = log.frames.empty() ? 0.0 : log.frames.front().time_s;
    for (const io::CanFrame& f : log.frames) frames_.push_back(TimedFrame{ToLinuxFrame(f), f.time_s - t0});
    at_end_.store(frames_.empty(), std::memory_order_relaxed);
    start_s_ = MonotonicSeconds();
  }

  void Send(const can_frame& frame) override {
    if (const std::string why = CheckClassicFrame(frame); !why.empty()) throw CanBusError(url_, why);
    sent_dropped_.fetch_add(1, std::memory_order_relaxed);  // a log has no one to send to
  }

  int Receive(TimedFrame* out, int max, double timeout_s) override {
    const double deadline = MonotonicSeconds() + std::max(timeout_s, 0.0);
    if (max <= 0) return 0;
    for (;;) {
      if (next_ == frames_.size()) {
        // Nothing will come: wait out the timeout all the same, so that a receive loop that
        // misses at_end() does not spin.
        SleepUntil(deadline);
        return 0;
      }
      const double now = MonotonicSeconds();
      int n = 0;
      while (n < max && next_ < frames_.size() && DueAt(frames_[next_]) <= now) out[n++] = frames_[next_++];
      if (next_ == frames_.size()) at_end_.store(true, std::memory_order_release);
      if (n > 0) return n;
      if (now >= deadline) return 0;
      SleepUntil(std::min(deadline, DueAt(frames_[next_])));
    }
  }

  long long malformed() const override { return malformed_; }
  long long sent_dropped() const override { return sent_dropped_.load(std::memory_order_relaxed); }
  bool at_end() const override { return at_end_.load(std::memory_order_acquire); }
  std::string url() const override { return url_; }

 private:
  // Wall-clock (CLOCK_MONOTONIC) time at which a frame is due.
  double DueAt(const TimedFrame& f) const { return std::isinf(speed_) ? 0.0 : start_s_ + f.time_s / speed_; }

  std::string url_;
  double speed_;
  long long malformed_;
  std::vector<TimedFrame> frames_;
  std::size_t next_ = 0;
  double start_s_ = 0.0;
  std::atomic<bool> at_end_{false};
  std::atomic<long long> sent_dropped_{0};
};

// Why `log` cannot be replayed ("" if it can): no frame to replay, or times that go backwards
// (a bus delivers frames in time order; a reversed log would replay its tail at once).
std::string Unreplayable(const std::string& path, const io::CandumpReadResult& log, const std::string& iface) {
  if (log.frames.empty()) {
    std::string why = "no frame to replay";
    if (!iface.empty() && log.other_interface_frames > 0) {
      why = "no frame of interface '" + iface + "'";
      for (std::size_t i = 0; i < log.interfaces.size(); ++i)
        why += (i == 0 ? " (the log has: " : ", ") + log.interfaces[i];
      why += ")";
    }
    if (log.fd_frames > 0)
      why += "; " + std::to_string(log.fd_frames) + " CAN FD frames, which a classic bus cannot replay";
    if (log.malformed_lines > 0) {
      why += "; " + std::to_string(log.malformed_lines) + " malformed lines, the first " +
             io::ErrorText(path, log.malformed.front().line, log.malformed.front().reason);
    } else if (log.fd_frames == 0 && log.other_interface_frames == 0) {
      why = "empty log: " + why;
    }
    return io::ErrorText(path, 0, why);
  }
  const io::CandumpTimeReversal& r = log.time_reversal;
  if (r.line == 0) return {};
  char text[160];
  std::snprintf(text, sizeof text,
                "time %.6f s goes back from %.6f s (line %d): a log bus replays frames in time order; "
                "sort the log by its timestamps",
                r.time_s, r.previous_time_s, r.previous_line);
  return io::ErrorText(path, r.line, text);
}

}  // namespace

std::unique_ptr<CanBus> OpenLogBus(const std::string& url, std::string_view rest) {
  const auto question = rest.rfind('?');
  const std::string path(rest.substr(0, question));
  if (path.empty()) throw CanBusError(url, "log: no file given (log:FILE[?speed=X|?fast])");
  double speed = 1.0;
  bool have_speed = false, fast = false;
  std::string iface;
  std::string_view options = question == std::string_view::npos ? std::string_view{} : rest.substr(question + 1);
  while (question != std::string_view::npos) {
    const auto amp = options.find('&');
    const std::string_view option = options.substr(0, amp);
    if (option == "fast") {
      fast = true;
    } else if (option.starts_with("speed=")) {
      const std::string_view value = option.substr(6);
      if (!io::ParseNumber(value, speed) || !std::isfinite(speed) || speed <= 0.0) {
        throw CanBusError(url, "log: speed '" + std::string(value) + "' is not a positive number");
      }
      have_speed = true;
    } else if (option.starts_with("iface=") && option.size() > 6) {
      iface = std::string(option.substr(6));
    } else {
      throw CanBusError(url, "log: unknown option '" + std::string(option) + "'" + kLogOptions);
    }
    if (amp == std::string_view::npos) break;
    options = options.substr(amp + 1);
  }
  if (fast && have_speed) throw CanBusError(url, "log: 'fast' and 'speed=' exclude each other");
  io::CandumpReadResult log;
  try {
    log = io::ReadCandumpLog(path, iface);
  } catch (const io::CandumpError& e) {
    throw CanBusError(url, std::string("log: ") + e.what());
  }
  if (const std::string why = Unreplayable(path, log, iface); !why.empty()) throw CanBusError(url, "log: " + why);
  return std::make_unique<LogBus>(url, log, fast ? std::numeric_limits<double>::infinity() : speed);
}

}  // namespace velbench::can::detail
