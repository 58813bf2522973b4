// SPDX-License-Identifier: Apache-2.0
#pragma once
// Speed-controller designs of ch. 4.3.2 for one driven side, in continuous time:
//   LQ  (eq. 4.8-4.19): u = -K x_hat + F w_ref, Luenberger observer, precompensator F (eq. 4.15)
//   LQI (eq. 4.20-4.22): u = -K_x x_hat - K_xi xi + F w_ref, xi' = y - w_ref (note +F, ch4a §4.3)
//   PI  (4.3.2.3):       u = k_p e + k_i int(e), e = w_ref - y
// Observer poles are placed at the state-feedback poles eig(A - B1 K_x) (ch4a §4.2/4.3: this is
// what reproduces the published L; the printed eq. 4.12 is garbled).
//
// Usage:
//   PlantModel model = PlantModel::FromPlant(ThreeMassPlant<double>::FromTable(params));
//   LqDesign lq = DesignLq(model, LqWeights{});
//   LqiDesign lqi = DesignLqi(model, LqiWeights{});

#include <Eigen/Core>

#include "velbench/bench/three_mass_plant.hpp"

namespace velbench::control {

using Vector5d = Eigen::Matrix<double, 5, 1>;
using RowVector5d = Eigen::Matrix<double, 1, 5>;
using Matrix5d = Eigen::Matrix<double, 5, 5>;

/// The design model: (A, B1, C) of eq. 4.4 as rebuilt in ch4a §3.2.
struct PlantModel {
  Matrix5d A;
  Vector5d B1;
  RowVector5d C;
  static PlantModel FromPlant(const bench::ThreeMassPlant<double>& plant) {
    return {plant.A(), plant.B().col(bench::kMachineMoment), plant.C()};
  }
};

struct LqWeights {
  Vector5d Q_diag = (Vector5d() << 1e8, 1, 5e6, 1, 1e7).finished();  // eq. 4.18
  double R = 1500.0;
};

struct LqiWeights {
  Eigen::Matrix<double, 6, 1> Q_diag =
      (Eigen::Matrix<double, 6, 1>() << 1e8, 1, 5e6, 1, 1e7, 1e10).finished();  // eq. 4.21
  double R = 1500.0;
};

struct LqDesign {
  RowVector5d K;  ///< state feedback, N·m per state unit
  Vector5d L;     ///< observer gain
  double F = 0;   ///< precompensator, N·m·s/rad
};

struct LqiDesign {
  RowVector5d K_x;
  double K_xi = 0;  ///< integral gain, N·m/rad
  Vector5d L;
  double F = 0;
};

struct PiGains {
  double kp = 260.0;   ///< N·m·s/rad
  double ki = 2050.0;  ///< N·m/rad
};

/// The published gains of eq. 4.19 and 4.22 (used with `control.gains: fixed`).
LqDesign PublishedLq();
LqiDesign PublishedLqi();

struct DesignSummary {
  double care_relative_residual = 0.0;
  double observer_pole_error = 0.0;  ///< max |eig(A - LC) - target| / |target|
};

LqDesign DesignLq(const PlantModel& model, const LqWeights& weights, DesignSummary* summary = nullptr);
LqiDesign DesignLqi(const PlantModel& model, const LqiWeights& weights, DesignSummary* summary = nullptr);

/// F = (C (-A + B1 K)^-1 B1)^-1: unit DC gain from w_ref to y (eq. 4.15).
double Precompensator(const PlantModel& model, const RowVector5d& K);

}  // namespace velbench::control
