// SPDX-License-Identifier: Apache-2.0
#pragma once
// Lockstep input for a loop on simulated time (velbenchd --clock sim): frames wait here until the
// loop's time reaches their stamp, so a run depends on the inputs only, not on how fast the
// sender or the loop happen to be. On a live bus (UDP from `velbench ecu-sim --clock sim`) the
// stamp of a frame is the time of the next SIM_Clock frame: the sender sends a tick's frames,
// then the clock frame with the tick's SimTimeUs (and EndOfManeuver on the last one). From a
// candump log (a log: bus) the stamp is the frame's own time.
//
// Usage:
//   LockstepInput input(*bus, LockstepClock::Find(dbc), {.from_log = false, .idle_timeout_s = 5.0});
//   // every period, t_s = k h:
//   const bool more = input.AdvanceTo(t_s, [&](const can_frame& f, double stamp) { mailbox.Update(f, stamp); });
//   if (!more) ... input.end_of_maneuver() / input.idle_timeout() / else the log's end
//
// AdvanceTo blocks on bus.Receive until the sender's time reaches t_s (or the input ends: the
// last SIM_Clock, the log's end, or `idle_timeout_s` wall seconds without a frame), then hands
// every frame stamped at or before t_s to `apply`, oldest first. Fixed capacity, no allocation:
// frames beyond kCapacity waiting (or kUnstampedCapacity between two clock frames) are dropped
// and counted in overflowed(). A clock frame whose time does not decode (too short) is skipped.

#include <linux/can.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <limits>

#include "velbench/can/can_bus.hpp"
#include "velbench/io/dbc.hpp"

namespace velbench::can {

/// The DBC's SIM_Clock message and its signals; nullptr where the DBC has none.
struct LockstepClock {
  const io::DbcMessage* message = nullptr;
  const io::DbcSignal* time_us = nullptr;          ///< SimTimeUs: the sender's time, µs
  const io::DbcSignal* end_of_maneuver = nullptr;  ///< EndOfManeuver: 1 on the last clock frame
  /// SIM_Clock.SimTimeUs and .EndOfManeuver of `db` (pointers into it: it must outlive them).
  static LockstepClock Find(const io::DbcDatabase& db);
};

struct LockstepInputOptions {
  bool from_log = false;        ///< stamps are the frames' own times (a log: bus)
  double idle_timeout_s = 5.0;  ///< wall seconds without any frame end the input
};

class LockstepInput {
 public:
  static constexpr std::size_t kCapacity = 1024;          ///< stamped frames waiting for the loop
  static constexpr std::size_t kUnstampedCapacity = 256;  ///< frames between two clock frames

  /// On a live bus `clock.time_us` must be set (the caller checks it, naming its DBC).
  LockstepInput(CanBus& bus, const LockstepClock& clock, const LockstepInputOptions& options);

  /// Reads until the sender's time reaches t_s (or the input ends), then hands every frame due
  /// by t_s to `apply(frame, stamp)`. False once the input has ended before t_s.
  template <class Apply>
  bool AdvanceTo(double t_s, Apply&& apply) {
    return Poll(t_s, std::numeric_limits<double>::infinity(), apply) != Progress::kWaiting && !ended_before(t_s);
  }
  enum class Progress { kReached, kWaiting, kEnded };
  /// AdvanceTo that waits at most `max_wait_s` wall seconds: kWaiting when the sender has not
  /// reached t_s by then (nothing applied: call again), so that the caller's loop stays
  /// responsive (an operator's E-stop) while the sender is slow or not there yet. The idle
  /// timeout counts across the calls.
  template <class Apply>
  Progress Poll(double t_s, double max_wait_s, Apply&& apply) {
    if (!ReceiveUntil(t_s, max_wait_s)) return Progress::kWaiting;
    waiting_ = false;
    while (count_ > 0 && ring_[head_].time_s <= t_s + 1e-9) {
      apply(ring_[head_].frame, ring_[head_].time_s);
      head_ = (head_ + 1) % ring_.size();
      --count_;
    }
    return ended_before(t_s) ? Progress::kEnded : Progress::kReached;
  }

  /// A new sender run (the next maneuver on a daemon that outlives it): its time starts at 0
  /// again. Forgets the frames waiting and the end of the last run; the counts stay.
  void Restart() {
    sender_time_s_ = -1.0;
    ended_ = idle_ = end_flag_ = waiting_ = false;
    head_ = count_ = unstamped_count_ = 0;
  }
  /// Between maneuvers: reads and drops whatever the bus has now (never blocks), so that a
  /// sender still running after a maneuver ended early does not feed the next one. Returns the
  /// number of frames dropped (not counted in overflowed()).
  int Discard();
  bool idle_timeout() const { return idle_; }           ///< ended: no frame for idle_timeout_s
  bool end_of_maneuver() const { return end_flag_; }    ///< ended: the SIM_Clock said so
  long long overflowed() const { return overflowed_; }  ///< frames dropped (capacity)
  std::size_t waiting() const { return count_; }        ///< stamped frames not yet due

 private:
  bool ended_before(double t_s) const { return ended_ && sender_time_s_ < t_s; }
  bool ReceiveUntil(double t_s, double max_wait_s);  // false: still waiting after max_wait_s
  void Take(const TimedFrame& f);
  void Push(const can_frame& frame, double t);

  CanBus& bus_;
  LockstepClock clock_;
  LockstepInputOptions o_;
  double sender_time_s_ = -1.0;
  bool ended_ = false, idle_ = false, end_flag_ = false, waiting_ = false;
  std::chrono::steady_clock::time_point last_frame_wall_{};
  std::array<TimedFrame, kCapacity> ring_{};
  std::size_t head_ = 0, count_ = 0;
  std::array<can_frame, kUnstampedCapacity> unstamped_{};
  std::size_t unstamped_count_ = 0;
  long long overflowed_ = 0;
};

}  // namespace velbench::can
