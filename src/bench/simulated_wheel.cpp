// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/simulated_wheel.hpp"

namespace velbench::bench {

SimulatedWheel::SimulatedWheel(const LoopParams& params)
    : wheel_(ThreeMassPlant<double>::FromTable(params.plant), params.drive, params.step_s),
      drive_delay_(params.T_d_s, params.step_s),
      measurement_delay_(params.T_m_s, params.step_s),
      encoder_(params.encoder, params.step_s) {}

}  // namespace velbench::bench
