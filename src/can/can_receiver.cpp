// SPDX-License-Identifier: Apache-2.0
#include "velbench/can/can_receiver.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

namespace velbench::can {
namespace {

// What the receiving thread takes from the bus per call: enough for a burst of a bridged bus,
// small enough for the stack.
constexpr int kReceiveBatch = 64;
// How many names an error lists before "...".
constexpr std::size_t kListedNames = 20;

template <class T>
std::string Names(const std::vector<T>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < kListedNames; ++i) out += (i > 0 ? ", " : "") + items[i].name;
  if (items.size() > kListedNames) out += ", ...";
  return out.empty() ? "none" : out;
}

}  // namespace

// --- CanReceiver ----------------------------------------------------------------------------

CanReceiver::CanReceiver(CanBus& bus) : bus_(bus), thread_([this] { Loop(); }) {}

CanReceiver::~CanReceiver() { Stop(); }

void CanReceiver::Stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

int CanReceiver::Drain(TimedFrame* out, int max) {
  int n = 0;
  while (n < max && queue_.TryPop(out[n])) ++n;
  return n;
}

void CanReceiver::Loop() {
  TimedFrame batch[kReceiveBatch];
  try {
    while (!stop_.load(std::memory_order_acquire)) {
      const int n = bus_.Receive(batch, kReceiveBatch, kReceiveTimeout_s);
      for (int i = 0; i < n; ++i) {
        if (!queue_.TryPush(batch[i])) dropped_.fetch_add(1, std::memory_order_relaxed);
      }
      received_.fetch_add(n, std::memory_order_relaxed);
    }
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true, std::memory_order_release);
  } catch (...) {
    error_ = "unknown exception in the CAN receiver thread";
    failed_.store(true, std::memory_order_release);
  }
}

// --- SignalMailbox --------------------------------------------------------------------------

SignalLookupError::SignalLookupError(const std::string& source, const SignalName& name, const std::string& message)
    : std::runtime_error(source + ": " + message), source_(source), name_(name) {}

SignalMailbox::SignalMailbox(const io::DbcDatabase& db, const std::vector<SignalName>& names) {
  slots_.reserve(names.size());
  for (const SignalName& name : names) {
    const io::DbcMessage* msg = db.FindMessage(name.message);
    if (msg == nullptr) {
      throw SignalLookupError(
          db.source, name,
          "no message '" + name.message + "' for signal '" + name.signal + "' (messages: " + Names(db.messages) + ")");
    }
    const io::DbcSignal* sig = msg->FindSignal(name.signal);
    if (sig == nullptr) {
      throw SignalLookupError(
          db.source, name,
          "message '" + name.message + "' has no signal '" + name.signal + "' (signals: " + Names(msg->signals) + ")");
    }
    Slot slot;
    slot.name = name;
    slot.key = msg->id | (msg->extended ? CAN_EFF_FLAG : 0u);
    slot.signal = *sig;
    if (sig->multiplexer_value >= 0) {
      const auto mux = std::find_if(msg->signals.begin(), msg->signals.end(),
                                    [](const io::DbcSignal& s) { return s.is_multiplexor; });
      if (mux == msg->signals.end()) {
        throw SignalLookupError(db.source, name,
                                "signal '" + name.signal + "' of message '" + name.message +
                                    "' is multiplexed, but the message has no multiplexor");
      }
      slot.multiplexed = true;
      slot.multiplexor = *mux;
    }
    slot.lo = sig->minimum;
    slot.hi = sig->maximum;
    slot.nan_value = slot.lo < slot.hi ? std::clamp(0.0, slot.lo, slot.hi) : 0.0;
    slots_.push_back(std::move(slot));
  }
}

void SignalMailbox::Update(const can_frame& frame, double time_s) {
  if ((frame.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return;  // no signal data in them
  const canid_t key = frame.can_id & (CAN_EFF_FLAG | CAN_EFF_MASK);
  const std::size_t len = std::min<std::size_t>(frame.len, CAN_MAX_DLEN);
  bool too_short = false;
  for (Slot& s : slots_) {
    if (s.key != key) continue;
    if (s.multiplexed) {
      if (len < s.multiplexor.BytesNeeded()) {
        too_short = true;
        continue;
      }
      if (s.multiplexor.Decode(frame.data, len) != static_cast<double>(s.signal.multiplexer_value)) continue;
    }
    if (len < s.signal.BytesNeeded()) {
      too_short = true;
      continue;
    }
    double v = s.signal.Decode(frame.data, len);
    bool in_range = true;
    // A millionth of a raw step of slack: raw * factor may land an ulp beyond a limit that the
    // DBC means to include (e.g. 100 % as 1000 * 0.1).
    const double slack = std::abs(s.signal.factor) * 1e-6;
    if (std::isnan(v)) {
      v = s.nan_value;
      ++nan_count_;
      in_range = false;
    } else if (s.lo < s.hi && (v < s.lo - slack || v > s.hi + slack)) {
      v = std::clamp(v, s.lo, s.hi);
      ++out_of_range_;
      in_range = false;
    } else if (!std::isfinite(v)) {  // infinite, and no range to clamp to
      v = s.nan_value;
      ++out_of_range_;
      in_range = false;
    }
    s.sample.value = v;
    s.sample.time_s = time_s;
    s.sample.valid = in_range;
    s.sample.clamped = !in_range;
  }
  if (too_short) ++malformed_;
}

}  // namespace velbench::can
