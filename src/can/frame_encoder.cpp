// SPDX-License-Identifier: Apache-2.0
#include "velbench/can/frame_encoder.hpp"

#include <stdexcept>
#include <string>

namespace velbench::can {
namespace {

const io::DbcMessage& RequireMessage(const io::DbcDatabase& db, std::string_view name) {
  const io::DbcMessage* m = db.FindMessage(name);
  if (m == nullptr) throw std::runtime_error(db.source + ": no message " + std::string(name) + " to encode");
  if (m->dlc > CAN_MAX_DLEN) {
    throw std::runtime_error(db.source + ": message " + m->name + " has " + std::to_string(m->dlc) +
                             " bytes, more than a classic CAN frame's 8");
  }
  return *m;
}

}  // namespace

FrameEncoder::FrameEncoder(const io::DbcDatabase& db, std::string_view message)
    : message_(RequireMessage(db, message)), source_(db.source) {}

const io::DbcSignal& FrameEncoder::RequireSignal(std::string_view signal) const {
  const io::DbcSignal* s = message_.FindSignal(signal);
  if (s == nullptr) {
    throw std::runtime_error(source_ + ": message " + message_.name + " has no signal " + std::string(signal));
  }
  return *s;
}

bool FrameEncoder::UseRollingCounter(std::string_view signal) {
  counter_ = message_.FindSignal(signal);
  count_ = 0;
  count_mask_ = 0;
  if (counter_ == nullptr) return false;
  count_mask_ = counter_->length >= 32 ? 0xFFFFFFFFu : (std::uint32_t{1} << counter_->length) - 1u;
  return true;
}

can_frame FrameEncoder::Take() {
  if (counter_ != nullptr) {
    counter_->Encode(static_cast<double>(count_), frame_.data);
    count_ = (count_ + 1u) & count_mask_;
  }
  frame_.can_id = message_.id | (message_.extended ? CAN_EFF_FLAG : 0u);
  frame_.len = static_cast<std::uint8_t>(message_.dlc);
  const can_frame f = frame_;
  frame_ = can_frame{};
  return f;
}

}  // namespace velbench::can
