// SPDX-License-Identifier: Apache-2.0
#include "velbench/can/can_sender.hpp"

#include <chrono>
#include <exception>

namespace velbench::can {

CanSender::CanSender(CanBus& bus, double poll_interval_s)
    : bus_(bus), poll_interval_s_(poll_interval_s), thread_([this] { Loop(); }) {}

CanSender::~CanSender() { Stop(); }

void CanSender::Stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void CanSender::SendQueued() {
  can_frame f;
  while (queue_.TryPop(f)) {
    bus_.Send(f);
    sent_.fetch_add(1, std::memory_order_relaxed);
  }
}

void CanSender::Loop() {
  try {
    while (!stop_.load(std::memory_order_acquire)) {
      SendQueued();
      std::this_thread::sleep_for(std::chrono::duration<double>(poll_interval_s_));
    }
    SendQueued();
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true, std::memory_order_release);
  }
}

}  // namespace velbench::can
