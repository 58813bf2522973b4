// SPDX-License-Identifier: Apache-2.0
#include "velbench/replay/lcm_replay_recorder.hpp"

#include <cmath>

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

LcmReplayRecorder::LcmReplayRecorder(const std::string& path) : log_(std::make_unique<io::LcmLogWriter>(path)) {
  WriteStatus(*log_, 0, status_seq_, velbench::bench_status_t::RUNNING, "");
}

LcmReplayRecorder::~LcmReplayRecorder() = default;

long long LcmReplayRecorder::events() const { return log_->events(); }

void LcmReplayRecorder::Record(const loop::BenchSnapshot& snapshot) {
  // The one mapping from the snapshot to the messages (telemetry/snapshot_messages.hpp): a replay's
  // log and the daemon's carry the same fields.
  const telemetry::BenchState b = telemetry::ToBenchState(snapshot);
  const std::int64_t utime = b.utime;
  velbench::bench_state_t s = telemetry::ToLcm(b);
  s.seq = state_seq_++;
  log_->Write(io::kStateChannel, utime, s);
  const telemetry::EnergyState e = telemetry::ToEnergyState(snapshot);
  velbench::energy_state_t m = telemetry::ToLcm(e);
  m.seq = energy_seq_++;
  log_->Write(io::kEnergyChannel, utime, m);
  last_utime_us_ = utime;
  if (utime - last_flush_us_ >= 1000000) {
    log_->Flush();
    last_flush_us_ = utime;
  }
}

void LcmReplayRecorder::Finish(const VelReplayResult& r) {
  const std::int8_t state = r.tripped       ? velbench::bench_status_t::TRIPPED
                            : r.interrupted ? velbench::bench_status_t::STOPPED
                                            : velbench::bench_status_t::FINISHED;
  const std::string message = r.tripped ? "safety trip: " + r.trip_reason : (r.interrupted ? "interrupted" : "");
  WriteStatus(*log_, telemetry::Microseconds(r.duration_s), status_seq_, state, message);
  log_->Close();
}

}  // namespace velbench::replay
