// SPDX-License-Identifier: Apache-2.0
#pragma once
// Model level 3 (ch. 5 §4, Fig. 5.25): the street model's physical pedal map replaced by the
// identified NARX model: the driver's pedal SD, the vehicle speed Vx and the driven-wheel speed w
// go in every 10 ms, the motor moment M_e comes out (free run: only SD, Vx, w are known).
//
// Usage:
//   NarxMotorModel narx = LoadNarxMotorModel("pedal.narx", vehicle::StreetOptions{}.load_step_s);
//   BenchReferences refs = StreetReferences(vehicle, cycle, 1e-3, nullptr, nullptr, nullptr, &narx);

#include <cmath>
#include <string>

#include "velbench/io/text_fields.hpp"
#include "velbench/narx/narx_evaluator.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::replay {

/// Step throws narx::NarxFileError (naming `source`, the model's file) when the moment leaves
/// +-narx::kNarxMaxMoment_nm: a model whose numbers pass the file checks can still diverge in the
/// closed loop with the street vehicle (a NARX with its sigmoid units cut: 1e76 N*m references),
/// and such references must not reach the bench.
class NarxMotorModel final : public vehicle::MotorMomentModel {
 public:
  explicit NarxMotorModel(narx::NarxModel model, std::string source = "NARX model")
      : evaluator_(std::move(model)), source_(std::move(source)) {
    evaluator_.Reset(0.0);
  }
  double sample_period_s() const override { return evaluator_.model().sample_period_s; }
  double Step(double pedal, double speed_m_s, double wheel_speed_rad_s) override {
    const double moment_nm = evaluator_.Step(speed_m_s, 100.0 * pedal, wheel_speed_rad_s);
    ++steps_;
    if (!(std::abs(moment_nm) <= narx::kNarxMaxMoment_nm)) Diverged(moment_nm);
    return moment_nm;
  }

 private:
  [[noreturn]] void Diverged(double moment_nm) const {
    const double t_s = static_cast<double>(steps_) * sample_period_s();
    throw narx::NarxFileError(source_, 0,
                              "the model's motor moment reached " + io::FormatShortest(moment_nm) + " N*m after " +
                                  io::FormatShortest(t_s) + " s, beyond +-" +
                                  io::FormatShortest(narx::kNarxMaxMoment_nm) +
                                  " N*m (narx_model.hpp): it diverges in the closed loop with the street vehicle and "
                                  "cannot drive a level-3 run (check it with velbench narx eval)");
  }

  narx::NarxEvaluator evaluator_;
  std::string source_;
  long long steps_ = 0;
};

/// The NARX model of `path` for a level-3 run whose street model steps its loads every
/// `load_step_s` (StreetOptions::load_step_s, 0.01 s). Throws narx::NarxFileError naming the file
/// when the model's sample period differs: its lags would be spaced wrongly. Checked here, before
/// the run, because only here is the file known.
inline NarxMotorModel LoadNarxMotorModel(const std::string& path, double load_step_s) {
  narx::NarxModel model = narx::LoadNarxModel(path);
  // The street model's own check, |period - load step| <= 1e-12 s, with the file named.
  if (!(std::abs(model.sample_period_s - load_step_s) <= 1e-12)) {
    throw narx::NarxFileError(path, 0,
                              "sample_period_s " + io::FormatShortest(model.sample_period_s) +
                                  " s differs from the street model's load step " + io::FormatShortest(load_step_s) +
                                  " s: a NARX model runs only at the rate it was trained at (retrain it at " +
                                  io::FormatShortest(load_step_s) + " s)");
  }
  return NarxMotorModel(std::move(model), path);
}

}  // namespace velbench::replay
