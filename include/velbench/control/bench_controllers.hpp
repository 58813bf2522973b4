// SPDX-License-Identifier: Apache-2.0
#pragma once
// The controller settings of a bench configuration and the gains they resolve to.
// `GainSource::kDesign` designs LQ/LQI from Q and R on the configured plant (so plant and
// controller always share J_W, ch4a §3.3); `kFixed` uses the given gains as they are (default:
// the published ones of eq. 4.19/4.22), e.g. to check published gains against another plant.
//
// Usage:
//   BenchControllers c = ResolveControllers(plant_model, control_config);
//   LqiSpeedController lqi(c.model, c.lqi, step_s);

#include <stdexcept>
#include <string>

#include "velbench/control/design.hpp"
#include "velbench/control/loop_analysis.hpp"

namespace velbench::control {

enum class GainSource { kDesign, kFixed };

struct ControlConfig {
  GainSource source = GainSource::kDesign;
  LqWeights lq_weights;
  LqiWeights lqi_weights;
  PiGains pi;
  LqDesign fixed_lq = PublishedLq();
  LqiDesign fixed_lqi = PublishedLqi();
};

struct BenchControllers {
  PlantModel model;  ///< the controllers' design (observer) model
  PiGains pi;
  LqDesign lq;
  LqiDesign lqi;
  DesignSummary lq_summary, lqi_summary;  ///< zero when the gains are fixed
};

/// A design step that failed: "LQ design" or "LQI design", and the solver's reason
/// (what() reads "LQ design: SolveCare: Hamiltonian has eigenvalues on the imaginary axis ...").
class DesignError : public std::runtime_error {
 public:
  DesignError(const std::string& step, const std::string& reason)
      : std::runtime_error(step + ": " + reason), step_(step) {}
  const std::string& step() const { return step_; }

 private:
  std::string step_;
};

/// `design_model`: the plant the gains belong to (the observer's model). Throws DesignError.
BenchControllers ResolveControllers(const PlantModel& design_model, const ControlConfig& config);

}  // namespace velbench::control
