// SPDX-License-Identifier: Apache-2.0
#include "velbench/replay/lcm_replay_recorder.hpp"

#include <cmath>
#include <stdexcept>

#include "velbench/core/monotonic_clock.hpp"

#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/energy_state_t.hpp"
#include "velbench/io/lcm_log_writer.hpp"
#include "velbench/telemetry/messages.hpp"
#include "velbench/telemetry/snapshot_messages.hpp"

namespace velbench::replay {
namespace {

void WriteStatus(io::LcmLogWriter& log, std::int64_t utime, long long& seq, std::int8_t state,
                 const std::string& message) {
  telemetry::BenchStatus st;
  st.utime = utime;
  st.state = state;
  st.message.Set(message);
  velbench::bench_status_t s = telemetry::ToLcm(st);
  s.seq = seq++;
  log.Write(io::kStatusChannel, utime, s);
}

}  // namespace

LcmReplayRecorder::LcmReplayRecorder(const std::string& path)
    : log_(std::make_unique<io::LcmLogWriter>(path)), last_flush_ns_(core::MonotonicNanos()) {
  Logged([&](io::LcmLogWriter& log) { WriteStatus(log, 0, status_seq_, velbench::bench_status_t::RUNNING, ""); });
}

LcmReplayRecorder::~LcmReplayRecorder() = default;

long long LcmReplayRecorder::events() const { return log_->events(); }
bool LcmReplayRecorder::failed() const { return log_->failed(); }
const std::string& LcmReplayRecorder::error() const { return log_->error(); }
std::int64_t LcmReplayRecorder::last_utime_us() const { return log_->last_utime_us(); }

template <class Op>
void LcmReplayRecorder::Logged(Op&& op) {
  if (log_->failed()) return;
  try {
    op(*log_);
  } catch (const std::runtime_error&) {  // the writer failed: it keeps the error and its last record
    if (!log_->failed()) throw;
  }
}

void LcmReplayRecorder::Record(const loop::BenchSnapshot& snapshot) {
  // The one mapping from the snapshot to the messages (telemetry/snapshot_messages.hpp): a replay's
  // log and the daemon's carry the same fields.
  if (log_->failed()) return;
  const telemetry::BenchState b = telemetry::ToBenchState(snapshot);
  const std::int64_t utime = b.utime;
  velbench::bench_state_t s = telemetry::ToLcm(b);
  s.seq = state_seq_++;
  const telemetry::EnergyState e = telemetry::ToEnergyState(snapshot);
  velbench::energy_state_t m = telemetry::ToLcm(e);
  m.seq = energy_seq_++;
  const std::int64_t now_ns = core::MonotonicNanos();
  const bool flush = static_cast<double>(now_ns - last_flush_ns_) >= kFlushInterval_s * 1e9;
  if (flush) last_flush_ns_ = now_ns;
  Logged([&](io::LcmLogWriter& log) {
    log.Write(io::kStateChannel, utime, s);
    log.Write(io::kEnergyChannel, utime, m);
    if (flush) log.Flush();
  });
}

void LcmReplayRecorder::Finish(const VelReplayResult& r) {
  const std::int8_t state = r.tripped       ? velbench::bench_status_t::TRIPPED
                            : r.interrupted ? velbench::bench_status_t::STOPPED
                                            : velbench::bench_status_t::FINISHED;
  const std::string message = r.tripped ? "safety trip: " + r.trip_reason : (r.interrupted ? "interrupted" : "");
  Logged([&](io::LcmLogWriter& log) {
    WriteStatus(log, telemetry::Microseconds(r.duration_s), status_seq_, state, message);
    log.Close();
  });
}

}  // namespace velbench::replay
