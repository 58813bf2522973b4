// SPDX-License-Identifier: Apache-2.0
#pragma once
// Records a bench replay as an LCM log, with the lcmtypes the daemon publishes
// (lcmtypes/velbench): bench_state_t on VELBENCH_STATE and energy_state_t on VELBENCH_ENERGY for
// every recorded sample, bench_status_t on VELBENCH_STATUS at the start (RUNNING) and at the end
// (FINISHED, STOPPED or TRIPPED, with the reason). Event times are simulated time since the start.
// The log is flushed every 0.1 s of wall time (and whenever 64 KiB are buffered), so a crash
// loses at most the last 0.1 s of the run; a stopped run closes it cleanly (Finish), every record
// complete. An I/O failure (a full disk, a file-size limit) ends the log at its last complete
// record and the replay goes on without it: failed(), error(), events() and last_utime_us() say
// where it ends (velbench replay reports it and exits core::kExitLogIncomplete).
//
// Usage:
//   LcmReplayRecorder log("run.lcmlog");        // throws std::runtime_error naming the path
//   options.recorder = &log;
//   VelReplayResult r = RunVelReplay(setup, vehicle, refs, options);
//   log.Finish(r);                               // status record, flush, close

#include <cstdint>
#include <memory>
#include <string>

#include "velbench/replay/vel_replay.hpp"

namespace velbench::io {
class LcmLogWriter;
}

namespace velbench::replay {

class LcmReplayRecorder : public ReplayRecorder {
 public:
  explicit LcmReplayRecorder(const std::string& path);
  ~LcmReplayRecorder() override;
  void Record(const loop::BenchSnapshot& snapshot) override;
  /// Writes the final status from the result, then flushes and closes.
  void Finish(const VelReplayResult& result);
  long long events() const;
  /// An I/O error ended the log early (it keeps its complete events up to events()).
  bool failed() const;
  /// Why and where; empty unless failed().
  const std::string& error() const;
  /// The time of the log's last event (simulated us since the start); -1 for none.
  std::int64_t last_utime_us() const;

  static constexpr double kFlushInterval_s = 0.1;  ///< wall time between flushes

 private:
  template <class Op>
  void Logged(Op&& op);  // op(*log_) unless the log failed; a failure ends the log, not the run
  std::unique_ptr<io::LcmLogWriter> log_;
  std::int64_t last_flush_ns_ = 0;
  // Next `seq` per channel (each message type carries its channel's sequence number).
  long long state_seq_ = 0, energy_seq_ = 0, status_seq_ = 0;
};

}  // namespace velbench::replay
