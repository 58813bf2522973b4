// SPDX-License-Identifier: Apache-2.0
#pragma once
// Single-input pole placement: the unique K with eig(A - b K) = poles.
//
// With x_i = (A - p_i I)^-1 b the closed-loop eigenvectors, K x_i = 1 for every i, so
// K = [1 ... 1] X^-1. Computed in long double: the observability matrix of the ch. 4 plant has a
// condition number near 1e14 (ch4a §6), which makes Ackermann's formula useless in double.
// Poles must be closed under conjugation and must not coincide with eigenvalues of A.
// An observer gain is the dual: L = PlaceSingleInput(A', C', poles)'.
//
// Usage:
//   Eigen::RowVectorXd K = PlaceSingleInput(A, B1, desired_poles);
//   Eigen::VectorXd L = PlaceSingleInput(A.transpose(), C.transpose(), poles).transpose();

#include <Eigen/Core>
#include <complex>

namespace velbench::control {

Eigen::RowVectorXd PlaceSingleInput(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXcd& poles);

/// Eigenvalues sorted by real part, then imaginary part (for stable printing and comparisons).
Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& M);

}  // namespace velbench::control
