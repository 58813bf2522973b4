// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench configuration file (config/bench/*.yaml), parsed and validated once, at the edge.
// Keys and units are documented in docs/configuration.md; every key is required unless the
// documentation gives a default, and unknown keys are errors.
//
// Every number has a physical range (docs/configuration.md); a value outside it is a ConfigError
// naming file, line and key.
//
// Usage:
//   BenchConfig cfg = LoadBenchConfig(DefaultBenchConfigPath());   // throws ConfigError
//   control::BenchControllers gains = cfg.Controllers();           // a failed design: ConfigError

#include <string>

#include "velbench/bench/safety_monitor.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/control/bench_controllers.hpp"
#include "velbench/io/config_reader.hpp"

namespace velbench::loop {

struct BenchConfig {
  std::string source_file;
  std::string name;
  bench::LoopParams loop;
  control::ControlConfig control;
  bench::ThreeMassParams design_plant;     ///< the model inside the controllers (default: = plant)
  bench::DifferentialParams differential;  ///< optional section `differential`
  control::AxleLimits limits;              ///< optional section `limits`
  control::MomentControllerParams moment;  ///< optional section `moment_control`
  bench::SafetyParams safety;              ///< optional section `safety`
  int gains_line = 0;                      ///< line of `control.gains`, for design errors
  /// Both driven sides with this configuration (mirrored design, ch4a §2.1).
  bench::TwoWheelParams TwoWheel() const;
  control::PlantModel PlantModel() const;   ///< the true plant
  control::PlantModel DesignModel() const;  ///< the controllers' design/observer model
  /// control::ResolveControllers on DesignModel(); a design step that fails is a ConfigError at
  /// `control.gains` naming the step, the solver's reason, the design plant and the weights.
  control::BenchControllers Controllers() const;
};

/// `overrides` set keys by dotted path first ("plant.J_W_kgm2"), see io::ConfigOverride.
BenchConfig LoadBenchConfig(const std::string& path, const io::ConfigOverrides& overrides = {});

/// $VELBENCH_CONFIG_DIR (or the source tree's config/) + relative path.
std::string DefaultBenchConfigPath();

}  // namespace velbench::loop
