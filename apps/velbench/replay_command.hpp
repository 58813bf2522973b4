#pragma once
#include <string>

#include "velbench/core/stop_token.hpp"

namespace CLI { class App; }

namespace velbench::app {

struct ReplayOptions {
  std::string model = "street";
  std::string bench;        ///< "vel": replay on the VEL bench (level 2)
  int level = 2;
  std::string config;       ///< bench configuration (default config/bench/default.yaml)
  std::string cycle;
  std::string vehicle;      ///< empty: config/vehicles/a_class_research_ev.yaml
  std::string csv;
  std::string mode = "backward";
  std::string integrator = "fixed";
  double step_s = 1e-3;
  double rate_hz = 10.0;
  bool json = false;
  bool quiet = false;  ///< no progress bar
  const core::StopFlag* stop = nullptr;  ///< SIGINT/SIGTERM
};

/// `velbench replay --model street`: a drive cycle through the street vehicle model (ch. 2).
int RunReplay(const ReplayOptions& options);
CLI::App* AddReplayCommand(CLI::App& app, ReplayOptions& options);

}  // namespace velbench::app
