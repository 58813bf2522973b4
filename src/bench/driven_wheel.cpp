// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/driven_wheel.hpp"

#include <stdexcept>

#include "velbench/core/zoh.hpp"

namespace velbench::bench {

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> DrivenWheel::ContinuousModel(const ThreeMassPlant<double>& plant,
                                                                         const DriveLagParams& lag) {
  if (!(lag.alpha_t_rad_s > 0.0)) throw std::invalid_argument("drive lag alpha_t must be > 0");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kStates, kStates);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(kStates, 3);
  a(0, 0) = -lag.alpha_t_rad_s;  // dM_M/dt = alpha_t (u - M_M)
  b(0, 0) = lag.alpha_t_rad_s;
  const auto plant_b = plant.B();
  a.block(1, 1, 5, 5) = plant.A();
  a.block(1, 0, 5, 1) = plant_b.col(kMachineMoment);
  b.block(1, 1, 5, 2) = plant_b.rightCols<2>();
  return {a, b};
}

DrivenWheel::DrivenWheel(const ThreeMassPlant<double>& plant, const DriveLagParams& lag, double step_s)
    : plant_(plant), step_s_(step_s) {
  const auto [a, b] = ContinuousModel(plant, lag);
  const auto [phi, gamma] = core::ZohDiscretize(a, b, step_s);
  phi_ = phi;
  gamma_ = gamma;
}

}  // namespace velbench::bench
