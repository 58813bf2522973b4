// SPDX-License-Identifier: Apache-2.0
#include "velbench/loop/bench_setup.hpp"

namespace velbench::loop {

BenchSetup BenchSetup::FromConfig(const BenchConfig& cfg) {
  BenchSetup s;
  s.bench = cfg.TwoWheel();
  s.gains = cfg.Controllers();
  s.limits = cfg.limits;
  s.moment = cfg.moment;
  s.safety = cfg.safety;
  s.step_s = cfg.loop.step_s;
  return s;
}

}  // namespace velbench::loop
