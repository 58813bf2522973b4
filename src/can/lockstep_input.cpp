// SPDX-License-Identifier: Apache-2.0
#include "velbench/can/lockstep_input.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace velbench::can {

LockstepClock LockstepClock::Find(const io::DbcDatabase& db) {
  LockstepClock c;
  c.message = db.FindMessage("SIM_Clock");
  if (c.message != nullptr) {
    c.time_us = c.message->FindSignal("SimTimeUs");
    c.end_of_maneuver = c.message->FindSignal("EndOfManeuver");
  }
  return c;
}

LockstepInput::LockstepInput(CanBus& bus, const LockstepClock& clock, const LockstepInputOptions& options)
    : bus_(bus), clock_(clock), o_(options) {}

int LockstepInput::Discard() {
  std::array<TimedFrame, 64> rx;
  int total = 0;
  for (int n = bus_.Receive(rx.data(), static_cast<int>(rx.size()), 0.0); n > 0;
       n = bus_.Receive(rx.data(), static_cast<int>(rx.size()), 0.0)) {
    total += n;
  }
  return total;
}

bool LockstepInput::ReceiveUntil(double t_s, double max_wait_s) {
  // Most periods of a tick find the sender ahead: no clock read then (a clock_gettime each period
  // was a tenth of the daemon's per-period work).
  if (sender_time_s_ >= t_s || ended_) return true;
  const auto start = std::chrono::steady_clock::now();
  if (!waiting_) last_frame_wall_ = start;  // the idle timeout counts from the first wait
  waiting_ = true;
  while (sender_time_s_ < t_s && !ended_) {
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (waited >= max_wait_s) return false;
    std::array<TimedFrame, 64> rx;
    const int n = bus_.Receive(rx.data(), static_cast<int>(rx.size()), std::min(0.2, max_wait_s - waited));
    if (n == 0) {
      if (bus_.at_end()) ended_ = true;
      const double idle = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame_wall_).count();
      if (idle > o_.idle_timeout_s) {
        ended_ = true;
        idle_ = true;
      }
      continue;
    }
    last_frame_wall_ = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) Take(rx[static_cast<std::size_t>(i)]);
  }
  return true;
}

void LockstepInput::Take(const TimedFrame& f) {
  const bool is_clock =
      clock_.message != nullptr && clock_.time_us != nullptr && (f.frame.can_id & CAN_EFF_MASK) == clock_.message->id;
  if (o_.from_log) {
    Push(f.frame, f.time_s);
    sender_time_s_ = f.time_s;
    return;
  }
  if (!is_clock) {
    if (unstamped_count_ < unstamped_.size()) {
      unstamped_[unstamped_count_++] = f.frame;
    } else {
      ++overflowed_;
    }
    return;
  }
  const double t = clock_.time_us->Decode(f.frame.data, f.frame.len) * 1e-6;
  if (!std::isfinite(t)) return;
  for (std::size_t i = 0; i < unstamped_count_; ++i) Push(unstamped_[i], t);
  unstamped_count_ = 0;
  sender_time_s_ = t;
  if (clock_.end_of_maneuver != nullptr && clock_.end_of_maneuver->Decode(f.frame.data, f.frame.len) > 0.5) {
    end_flag_ = true;
    ended_ = true;
  }
}

void LockstepInput::Push(const can_frame& frame, double t) {
  if (count_ == ring_.size()) {
    ++overflowed_;
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = {frame, t};
  ++count_;
}

}  // namespace velbench::can
