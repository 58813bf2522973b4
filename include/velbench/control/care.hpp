// SPDX-License-Identifier: Apache-2.0
#pragma once
// Continuous algebraic Riccati equation  A'P + PA - P B R^-1 B' P + Q = 0  (eq. 4.11).
//
// Solved from the stable invariant subspace of the Hamiltonian [A -BR^-1B'; -Q -A'] (eigenvector
// method, in long double), then polished by Newton-Kleinman iterations (each a Lyapunov equation
// solved through its Kronecker form). The weights of ch. 4 span 1..1e10, so the polishing step is
// what brings the residual down to rounding level; Summary reports it.
//
// Usage:
//   CareSummary summary;
//   Eigen::MatrixXd P = SolveCare(A, B, Q, R, &summary);
//   Eigen::MatrixXd K = R.inverse() * B.transpose() * P;     // u = -K x  (eq. 4.10)

#include <Eigen/Core>

namespace velbench::control {

struct CareSummary {
  int newton_iterations = 0;
  double relative_residual = 0.0;  ///< ||A'P + PA - PBR^-1B'P + Q|| / ||Q||
};

Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R, CareSummary* summary = nullptr);

/// Optimal state feedback K = R^-1 B' P of the LQR problem (eq. 4.8-4.11).
Eigen::MatrixXd LqrGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R, CareSummary* summary = nullptr);

}  // namespace velbench::control
