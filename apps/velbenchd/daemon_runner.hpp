// SPDX-License-Identifier: Apache-2.0
#pragma once
// velbenchd's run: the bench core in a real-time loop, fed from CAN, publishing over LCM.
//
//   CAN bus --(CanReceiver thread, SPSC queue)--> SignalMailbox --> BenchCore (10 kHz, RtLoop)
//     BenchCore --> LcmPublisher (SPSC queue, its own thread) --> LCM
//     BenchCore --> BENCH_TorqueCmd frame --> CAN bus
//
// Clocks: `real` sleeps on the absolute 100 us grid (SCHED_FIFO, mlockall, affinity as
// configured); `sim` (lockstep, for tests) runs as fast as the inputs allow: the loop only
// passes the simulated time the sender has reached — the SIM_Clock frames of `velbench ecu-sim`
// on a UDP bus, or the frame times of a candump log — and each frame is applied at its time.
// Identical inputs give an identical run.
//
// Usage: RunDaemon(options) -> exit status (0: finished or stopped by SIGINT/SIGTERM after a
// controlled ramp-down; 2: bad configuration or start-up failure, with the reason on stderr).

#include <string>

#include "velbench/core/stop_token.hpp"
#include "velbench/daemon/daemon_config.hpp"

namespace velbench::app {

struct DaemonRunOptions {
  daemon::DaemonConfig config;
  bool sim_clock = false;
  bool auto_start = false;          ///< batch: one maneuver from the start, then exit (--duration implies it)
  std::string maneuver;             ///< auto_start: its cycle or maneuver file (its length ends it); may be empty
  double duration_s = 0.0;          ///< auto_start: seconds to run; 0: the maneuver's length, a stop or the input's end
  double sim_idle_timeout_s = 5.0;  ///< sim clock: wall seconds without any frame end the run
  std::string lcm_log;              ///< also write every published message here
  const core::StopFlag* stop = nullptr;
  bool json = false;  ///< summary as JSON
};

int RunDaemon(const DaemonRunOptions& options);

}  // namespace velbench::app
