// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/design.hpp"

#include <Eigen/Dense>

#include "velbench/control/care.hpp"
#include "velbench/control/pole_placement.hpp"

namespace velbench::control {
namespace {

// Places eig(A - L C) at `poles` and reports the relative placement error.
Vector5d PlaceObserver(const PlantModel& m, const Eigen::VectorXcd& poles, double* error) {
  const Eigen::RowVectorXd lt = PlaceSingleInput(m.A.transpose(), m.C.transpose(), poles);
  Vector5d l = lt.transpose();
  if (error != nullptr) {
    const Eigen::VectorXcd got = SortedEigenvalues(m.A - l * m.C);
    const Eigen::VectorXcd& want = poles;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < want.size(); ++i) {
      double best = 1e300;
      for (Eigen::Index j = 0; j < got.size(); ++j) best = std::min(best, std::abs(got(j) - want(i)));
      worst = std::max(worst, best / std::abs(want(i)));
    }
    *error = worst;
  }
  return l;
}

}  // namespace

LqDesign PublishedLq() {
  LqDesign d;
  d.K << 250.75, -1211.20, 12.07, 612.79, 14.07;
  d.L << 401.65, 0.01, 97.35, -0.08, 3.38;
  d.F = 277.0;
  return d;
}

LqiDesign PublishedLqi() {
  LqiDesign d;
  d.K_x << 256.1, -1602.7, 13.1, 328.9, 51.3;
  d.K_xi = 2582.0;
  d.L << 410.29, 0.01, 105.91, -0.04, 12.31;
  d.F = 320.5;
  return d;
}

double Precompensator(const PlantModel& model, const RowVector5d& K) {
  const Matrix5d closed = -model.A + model.B1 * K;
  return 1.0 / (model.C * closed.fullPivLu().solve(model.B1))(0, 0);
}

LqDesign DesignLq(const PlantModel& model, const LqWeights& weights, DesignSummary* summary) {
  CareSummary care;
  const Eigen::MatrixXd q = weights.Q_diag.asDiagonal();
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, weights.R);
  LqDesign d;
  d.K = LqrGain(model.A, model.B1, q, r, &care);
  double obs_error = 0.0;
  d.L = PlaceObserver(model, SortedEigenvalues(model.A - model.B1 * d.K), &obs_error);
  d.F = Precompensator(model, d.K);
  if (summary != nullptr) *summary = {care.relative_residual, obs_error};
  return d;
}

LqiDesign DesignLqi(const PlantModel& model, const LqiWeights& weights, DesignSummary* summary) {
  // Augmented plant d/dt [x; xi] = [A 0; C 0][x; xi] + [B1; 0] u (eq. 4.20).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(6, 6);
  a.topLeftCorner<5, 5>() = model.A;
  a.block<1, 5>(5, 0) = model.C;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(6, 1);
  b.topRows<5>() = model.B1;
  CareSummary care;
  const Eigen::MatrixXd q = weights.Q_diag.asDiagonal();
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, weights.R);
  const Eigen::MatrixXd k = LqrGain(a, b, q, r, &care);
  LqiDesign d;
  d.K_x = k.leftCols<5>();
  d.K_xi = k(0, 5);
  double obs_error = 0.0;
  d.L = PlaceObserver(model, SortedEigenvalues(model.A - model.B1 * d.K_x), &obs_error);
  d.F = Precompensator(model, d.K_x);
  if (summary != nullptr) *summary = {care.relative_residual, obs_error};
  return d;
}

}  // namespace velbench::control
