// SPDX-License-Identifier: Apache-2.0
#pragma once
// Records a bench replay as an LCM log, with the lcmtypes the daemon publishes
// (lcmtypes/velbench): bench_state_t on VELBENCH_STATE and energy_state_t on VELBENCH_ENERGY for
// every recorded sample, bench_status_t on VELBENCH_STATUS at the start (RUNNING) and at the end
// (FINISHED, STOPPED or TRIPPED, with the reason). Event times are simulated time since the start.
// The log is flushed once per simulated second, so a crash loses at most that much; a stopped run
// closes it cleanly (Finish), every record complete.
//
// Usage:
//   LcmReplayRecorder log("run.lcmlog");        // throws std::runtime_error naming the path
//   options.recorder = &log;
//   VelReplayResult r = RunVelReplay(setup, vehicle, refs, options);
//   log.Finish(r);                               // status record, flush, close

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

 private:
  std::unique_ptr<io::LcmLogWriter> log_;
  long long last_flush_us_ = 0, last_utime_us_ = 0;
  // Next `seq` per channel (each message type carries its channel's sequence number).
  long long state_seq_ = 0, energy_seq_ = 0, status_seq_ = 0;
};

}  // namespace velbench::replay
