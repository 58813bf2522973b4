// SPDX-License-Identifier: Apache-2.0
#include "velbench/terminal_progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace velbench::app {

TerminalProgress::TerminalProgress(std::string label, bool quiet)
    : label_(std::move(label)),
      enabled_(!quiet && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

TerminalProgress::~TerminalProgress() { Done(); }

void TerminalProgress::Done() {
  if (shown_) {
    std::fprintf(stderr, "\r%*s\r", 100, "");
    std::fflush(stderr);
  }
  shown_ = false;
  enabled_ = false;
}

void TerminalProgress::Update(double f) {
  if (!enabled_ && estimated_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < 1.0 || f <= 0.0) return;
  if (!estimated_) {
    estimated_ = true;
    const double total_s = elapsed / f;
    if (total_s > kLongRunNotice_s) {
      char rate[64] = "";
      if (simulated_s_ > 0.0)
        std::snprintf(rate, sizeof rate, " (%.3g s simulated at %.0fx real time)", simulated_s_,
                      simulated_s_ / total_s);
      std::fprintf(stderr,
                   "%svelbench: %s: expected wall time about %.1f %s%s; Ctrl-C stops it with complete outputs and a "
                   "partial summary\n",
                   shown_ ? "\n" : "", label_.c_str(), total_s >= 7200.0 ? total_s / 3600.0 : total_s / 60.0,
                   total_s >= 7200.0 ? "h" : "min", rate);
    }
  }
  if (!enabled_) return;
  const int width = 30;
  const int filled = static_cast<int>(f * width);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  const double eta = elapsed * (1.0 - f) / f;
  char rate[32] = "";
  if (simulated_s_ > 0.0) std::snprintf(rate, sizeof rate, ", %.0fx real time", f * simulated_s_ / elapsed);
  std::fprintf(stderr, "\r%s [%s] %5.1f %%  %.0f s elapsed, ~%.0f s left%s ", label_.c_str(), bar, 100.0 * f, elapsed,
               eta, rate);
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace velbench::app
