// SPDX-License-Identifier: Apache-2.0
#pragma once
// One driven side of the bench as the loop sees it: drive lag + three-mass plant, discretised
// exactly (zero-order hold of the combined 6-state system) at the loop step.
//
//   u (moment reference after the drive dead time T_d) --> alpha_t/(s + alpha_t) --> M_M --> plant
//
// The drive lag (eq. 4.5, alpha_t = 1800 rad/s) and the plant are discretised together, so a
// piecewise-constant reference gives the exact continuous response at the sample instants (the lag
// output M_M is not constant within a step, so discretising the two separately would not be).
// The dead times sit outside this block (core::DeadTime), as in the loop of ch4a §3.6.
//
// Usage:
//   DrivenWheel wheel(ThreeMassPlant<double>::FromTable(params), DriveLagParams{}, 1e-4);
//   wheel.Step(moment_ref_delayed, side_moment, friction_moment);
//   double w_M = wheel.state().omega_machine();

#include <Eigen/Core>

#include "velbench/bench/three_mass_plant.hpp"

namespace velbench::bench {

struct DriveLagParams {
  double alpha_t_rad_s = 1800.0;  ///< FOC drive moment bandwidth (ch4a §3.6)
};

class DrivenWheel {
 public:
  static constexpr int kStates = 6;  // [M_M, x_plant(5)]
  using State = Eigen::Matrix<double, kStates, 1>;

  DrivenWheel(const ThreeMassPlant<double>& plant, const DriveLagParams& lag, double step_s);

  /// Advances one step with the three inputs held: u_ref (moment reference reaching the drive),
  /// M_Sx and M_F (N·m).
  void Step(double moment_ref_nm, double side_moment_nm, double friction_moment_nm) {
    const Eigen::Vector3d u(moment_ref_nm, side_moment_nm, friction_moment_nm);
    x_ = phi_ * x_ + gamma_ * u;
  }

  void Reset(const State& x = State::Zero()) { x_ = x; }
  const State& state() const { return x_; }
  double machine_moment_nm() const { return x_[0]; }
  double omega_machine_rad_s() const { return x_[1 + kOmegaM]; }
  double omega_hub_rad_s() const { return x_[1 + kOmegaW]; }
  double omega_side_shaft_rad_s() const { return x_[1 + kOmegaSx]; }
  Eigen::Matrix<double, 5, 1> plant_state() const { return x_.tail<5>(); }
  double hub_moment_nm() const { return plant_.HubMoment(plant_state()); }
  /// Axle (side-shaft) moment K_Ax(th_W - th_Sx) + D_Ax(w_W - w_Sx).
  double axle_moment_nm() const {
    return plant_.K_Ax * x_[1 + kTwistAx] + plant_.D_Ax * (x_[1 + kOmegaW] - x_[1 + kOmegaSx]);
  }

  const ThreeMassPlant<double>& plant() const { return plant_; }
  double step_s() const { return step_s_; }
  /// Continuous 6-state model [A_c, B_c] (lag + plant) that this block discretises.
  static std::pair<Eigen::MatrixXd, Eigen::MatrixXd> ContinuousModel(const ThreeMassPlant<double>& plant,
                                                                     const DriveLagParams& lag);

 private:
  ThreeMassPlant<double> plant_;
  double step_s_;
  Eigen::Matrix<double, kStates, kStates> phi_;
  Eigen::Matrix<double, kStates, 3> gamma_;
  State x_ = State::Zero();
};

}  // namespace velbench::bench
