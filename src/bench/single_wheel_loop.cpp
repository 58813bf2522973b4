#include "velbench/bench/single_wheel_loop.hpp"

namespace velbench::bench {

SingleWheelLoop::SingleWheelLoop(const LoopParams& params, control::SpeedController& controller)
    : controller_(controller),
      wheel_(ThreeMassPlant<double>::FromTable(params.plant), params.drive, params.step_s),
      drive_delay_(params.T_d_s, params.step_s),
      measurement_delay_(params.T_m_s, params.step_s),
      encoder_(params.encoder, params.step_s) {}

}  // namespace velbench::bench
