// SPDX-License-Identifier: Apache-2.0
#pragma once
// Builds the frames of one DBC message: set its signals by value, take the frame (id with
// CAN_EFF_FLAG for a 29-bit id, len = the message's DLC). The one encoder of the senders: the
// daemon's BENCH_TorqueCmd (with its rolling counter) and the car's frames of `velbench ecu-sim`.
//
// Usage:
//   FrameEncoder pedal(dbc, "VCU_Pedal");                       // throws if the DBC lacks it
//   bus->Send(pedal.Set("AccelPedalPos", 42.0).Set("BrakePressure", 0.0).Take());
//
//   // in a real-time loop: look the signal up before, then no lookup and no allocation
//   FrameEncoder torque(dbc, "BENCH_TorqueCmd");
//   const io::DbcSignal& cmd = torque.RequireSignal("DriveTorqueCmd");
//   torque.UseRollingCounter("Counter");                        // if the message has one
//   sender.Post(torque.Set(cmd, m_nm).Take());                  // Counter 0, 1, .., 15, 0, ..
//
// Take() hands the frame over and starts the next one with all data bits zero: a signal not set
// again is sent as raw 0. Signals are encoded as io::DbcSignal::Encode does (rounded, clamped to
// the raw range). The encoder copies the message: the database may go away.

#include <linux/can.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "velbench/io/dbc.hpp"

namespace velbench::can {

class FrameEncoder {
 public:
  /// Looks `message` up. Throws std::runtime_error naming the DBC file when it is not there, or
  /// when its DLC is more than a classic frame's 8 bytes.
  FrameEncoder(const io::DbcDatabase& db, std::string_view message);
  // Moves keep the signals where they are (RequireSignal's references stay valid); a copy would not.
  FrameEncoder(const FrameEncoder&) = delete;
  FrameEncoder& operator=(const FrameEncoder&) = delete;
  FrameEncoder(FrameEncoder&&) noexcept = default;
  FrameEncoder& operator=(FrameEncoder&&) noexcept = default;
  ~FrameEncoder() = default;

  /// A signal of the message, to keep for Set(const DbcSignal&, ...) (valid while the encoder
  /// lives, moves included); throws std::runtime_error
  /// naming the DBC file, message and signal when the message has no such signal.
  const io::DbcSignal& RequireSignal(std::string_view signal) const;

  /// Encodes `value` into the named signal of the frame being built; throws as RequireSignal.
  FrameEncoder& Set(std::string_view signal, double value) { return Set(RequireSignal(signal), value); }
  /// The same for a signal from RequireSignal: no lookup, no allocation, no exception.
  FrameEncoder& Set(const io::DbcSignal& signal, double value) {
    signal.Encode(value, frame_.data);
    return *this;
  }

  /// From now on Take() writes a rolling counter into `signal`: 0 in the first frame, then one
  /// more per frame, modulo 2^length (a 4-bit counter: 0..15). False, and no counter, when the
  /// message has no such signal (a counter is optional for the receiver).
  bool UseRollingCounter(std::string_view signal);

  /// The frame built so far, with the counter if any; then the next frame starts empty and the
  /// counter advances. No allocation.
  can_frame Take();

  const io::DbcMessage& message() const { return message_; }

 private:
  io::DbcMessage message_;
  std::string source_;  // the DBC file, for errors
  can_frame frame_{};
  const io::DbcSignal* counter_ = nullptr;  // into message_.signals
  std::uint32_t count_ = 0, count_mask_ = 0;
};

}  // namespace velbench::can
