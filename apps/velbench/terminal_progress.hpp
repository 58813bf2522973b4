#pragma once
// A progress bar on stderr: only when stderr is a terminal, not --quiet, and once the run has
// taken more than a second; shows percent, rate and the estimated time left, and clears itself.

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
  std::string label_;
  bool enabled_;
  bool shown_ = false;
  double simulated_s_ = 0.0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace velbench::app
