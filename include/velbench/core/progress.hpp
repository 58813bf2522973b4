// SPDX-License-Identifier: Apache-2.0
#pragma once
// Progress of a long run, reported by the run loops (every 2^16 steps; cheap) to whoever wants
// to show it. The CLI shows a bar on stderr for interactive runs longer than a second.
//
// Usage:
//   options.progress = &sink;          // sink.Update(fraction) is called with 0..1

namespace velbench::core {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void Update(double fraction_done) = 0;
};

/// Calls sink->Update every 65536 steps (a mask test, no division in the loop).
inline void ReportProgress(ProgressSink* sink, long long step, long long steps) {
  if (sink != nullptr && (step & 0xFFFF) == 0 && steps > 0)
    sink->Update(static_cast<double>(step) / static_cast<double>(steps));
}

}  // namespace velbench::core
