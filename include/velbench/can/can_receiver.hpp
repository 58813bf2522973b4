// SPDX-License-Identifier: Apache-2.0
#pragma once
// From the bus to the real-time loop: a CanReceiver thread waits on the bus and hands frames
// over through a lock-free queue, so the loop never makes a system call for CAN; a
// SignalMailbox then decodes the frames the loop cares about into fixed slots.
//
// Usage:
//   std::unique_ptr<CanBus> bus = OpenCanBus(url);
//   CanReceiver receiver(*bus);                           // starts the thread
//   SignalMailbox mailbox(LoadDbc(ConfigPath("can/vehicle.dbc")),
//                         {{"VCU_Pedal", "AccelPedalPos"}, {"VCU_Motor", "MotorSpeed"}});
//   // in the loop (no locks, no allocation, no exception):
//   TimedFrame rx[64];
//   for (int i = 0, n = receiver.Drain(rx, 64); i < n; ++i) mailbox.Update(rx[i].frame, rx[i].time_s);
//   const SignalSample& pedal = mailbox[0];              // in the order given
//   if (pedal.valid) ...
//   // after the loop
//   receiver.Stop();                                      // also done by the destructor
//   if (receiver.failed()) std::cerr << receiver.error();

#include <atomic>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "velbench/can/can_bus.hpp"
#include "velbench/core/spsc_queue.hpp"
#include "velbench/io/dbc.hpp"

namespace velbench::can {

/// Owns a thread that calls bus.Receive in a loop and queues what arrives for one consumer
/// thread. The bus must outlive the receiver; nobody else may call bus.Receive meanwhile
/// (Send from the loop is fine).
class CanReceiver {
 public:
  static constexpr std::size_t kQueueCapacity = 1024;
  /// How long one Receive waits: the latency of Stop(), not of the frames (they are queued as
  /// soon as the bus returns them).
  static constexpr double kReceiveTimeout_s = 0.005;

  explicit CanReceiver(CanBus& bus);
  ~CanReceiver();
  CanReceiver(const CanReceiver&) = delete;
  CanReceiver& operator=(const CanReceiver&) = delete;

  /// Ends the thread and joins it (within about kReceiveTimeout_s); idempotent. Frames still
  /// queued can be drained afterwards.
  void Stop();

  /// Consumer side: moves up to `max` queued frames to `out`, in order of reception; no locks,
  /// no allocation, no system call.
  int Drain(TimedFrame* out, int max);

  /// Frames the bus returned, the dropped ones included.
  long long received() const { return received_.load(std::memory_order_relaxed); }
  /// Frames lost because the queue was full (the consumer drained too rarely).
  long long dropped() const { return dropped_.load(std::memory_order_relaxed); }
  /// The bus threw (e.g. its interface went down): the thread has ended; error() says why.
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  /// The exception's message once failed() is true; empty before.
  std::string error() const { return failed() ? error_ : std::string(); }

 private:
  void Loop();

  CanBus& bus_;
  core::SpscQueue<TimedFrame, kQueueCapacity> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<long long> received_{0};
  std::atomic<long long> dropped_{0};
  std::atomic<bool> failed_{false};
  std::string error_;   // written by the thread before failed_ is released, read after
  std::thread thread_;  // last: starts after every member above exists
};

/// A signal to look up in the DBC: message and signal names as written there.
struct SignalName {
  std::string message;
  std::string signal;
};

/// The latest value of one signal.
struct SignalSample {
  double value = 0.0;                                        ///< physical value, clamped into the DBC's [min|max]
  double time_s = std::numeric_limits<double>::quiet_NaN();  ///< of the frame it came from; NaN: none yet
  bool valid = false;    ///< the last decode was finite and within [min|max]; false before the first
  bool clamped = false;  ///< the last decode was NaN or out of range and `value` was substituted
};

/// A message or signal named for a SignalMailbox is not in the database.
class SignalLookupError : public std::runtime_error {
 public:
  SignalLookupError(const std::string& source, const SignalName& name, const std::string& message);
  const std::string& source() const { return source_; }  ///< the DBC file
  const SignalName& name() const { return name_; }

 private:
  std::string source_;
  SignalName name_;
};

/// Decodes the named signals out of the frames given to Update. Looks every name up once, at
/// construction (copies what it needs: the database may go away). Update and the accessors
/// belong to one thread (the loop's).
///
/// Substitutions, counted so that a misbehaving ECU shows in the statistics rather than as a
/// wild set point: a value outside the DBC's [min|max] is clamped to it (out_of_range()); a NaN
/// (only possible with a database built by hand or a non-finite scale) becomes the in-range
/// value nearest 0, the neutral request for pedals and torques (nan_count()). Both leave
/// `valid` false and `clamped` true. A signal with min >= max (the DBC's "[0|0]": no range
/// given) is not clamped. A frame too short for a signal is not decoded and counts in
/// malformed(), once per frame. Remote and error frames are ignored. Multiplexed signals are
/// decoded only from frames whose multiplexor has their value.
class SignalMailbox {
 public:
  /// Throws SignalLookupError naming the missing message or signal and what the DBC has instead.
  SignalMailbox(const io::DbcDatabase& db, const std::vector<SignalName>& names);

  /// Decodes `frame` into the slots of the signals it carries; no allocation, no exception.
  void Update(const can_frame& frame, double time_s);

  std::size_t size() const { return slots_.size(); }
  /// The slot of the i-th name given to the constructor.
  const SignalSample& operator[](std::size_t i) const { return slots_[i].sample; }
  const SignalName& name(std::size_t i) const { return slots_[i].name; }

  /// Forgets every signal's value (as before the first frame); the counts stay. No allocation.
  void Clear() {
    for (Slot& s : slots_) s.sample = {};
  }

  long long out_of_range() const { return out_of_range_; }
  long long nan_count() const { return nan_count_; }
  long long malformed() const { return malformed_; }

 private:
  struct Slot {
    SignalName name;
    canid_t key = 0;  ///< can_id with CAN_EFF_FLAG for extended ids, as frames carry it
    io::DbcSignal signal;
    bool multiplexed = false;
    io::DbcSignal multiplexor;  ///< when multiplexed
    double lo = 0.0, hi = 0.0;  ///< clamp range; lo >= hi: none
    double nan_value = 0.0;
    SignalSample sample;
  };

  std::vector<Slot> slots_;
  long long out_of_range_ = 0;
  long long nan_count_ = 0;
  long long malformed_ = 0;
};

}  // namespace velbench::can
