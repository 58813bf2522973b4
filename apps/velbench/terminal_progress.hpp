// SPDX-License-Identifier: Apache-2.0
#pragma once
// A progress bar on stderr: only when stderr is a terminal, not --quiet, and once the run has
// taken more than a second; shows percent, rate and the estimated time left, and clears itself.
// Whatever the terminal and --quiet, a run whose expected wall time (measured over its first
// second) exceeds kLongRunNotice_s says so once on stderr, with how to stop it.

#include <chrono>
#include <string>

#include "velbench/core/progress.hpp"

namespace velbench::app {

class TerminalProgress final : public core::ProgressSink {
 public:
  TerminalProgress(std::string label, bool quiet);
  ~TerminalProgress() override;
  void Update(double fraction_done) override;
  /// With the run's simulated duration the bar also shows the rate (x real time).
  void set_simulated_duration_s(double seconds) { simulated_s_ = seconds; }
  /// Clears the bar (call before printing the summary).
  void Done();

 private:
  static constexpr double kLongRunNotice_s = 180.0;
  std::string label_;
  bool enabled_;
  bool shown_ = false;
  bool estimated_ = false;  // the long-run notice was considered (once)
  double simulated_s_ = 0.0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace velbench::app
