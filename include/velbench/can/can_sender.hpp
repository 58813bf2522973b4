// SPDX-License-Identifier: Apache-2.0
#pragma once
// From the real-time loop to the bus: the loop only copies the frame into a lock-free queue
// (Post: no lock, no system call, never blocks; a full queue drops and counts); a sender thread
// polls the queue every `poll_interval_s` and writes the frames. The send system call (and its
// jitter) stays off the loop, at the cost of up to one poll interval of delay — 1 ms against the
// 10 ms of the bench's torque command.
//
// Usage:
//   CanSender sender(*bus);                 // starts the thread
//   sender.Post(frame);                     // in the loop
//   sender.Stop();                          // sends what is queued, joins (also the destructor)

#include <atomic>
#include <string>
#include <thread>

#include "velbench/can/can_bus.hpp"
#include "velbench/core/spsc_queue.hpp"

namespace velbench::can {

class CanSender {
 public:
  explicit CanSender(CanBus& bus, double poll_interval_s = 1e-3);
  ~CanSender();
  CanSender(const CanSender&) = delete;
  CanSender& operator=(const CanSender&) = delete;

  bool Post(const can_frame& frame) {
    if (queue_.TryPush(frame)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  void Stop();
  long long sent() const { return sent_.load(std::memory_order_relaxed); }
  long long dropped() const { return dropped_.load(std::memory_order_relaxed); }
  /// The bus threw: the thread has ended; error() says why.
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  std::string error() const { return failed() ? error_ : std::string(); }

 private:
  void Loop();
  void SendQueued();
  CanBus& bus_;
  double poll_interval_s_;
  core::SpscQueue<can_frame, 256> queue_;
  std::atomic<bool> stop_{false}, failed_{false};
  std::atomic<long long> sent_{0}, dropped_{0};
  std::string error_;
  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace velbench::can
