// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/pole_placement.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace velbench::control {

Eigen::RowVectorXd PlaceSingleInput(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXcd& poles) {
  using CL = std::complex<long double>;
  using CMatL = Eigen::Matrix<CL, Eigen::Dynamic, Eigen::Dynamic>;
  using CVecL = Eigen::Matrix<CL, Eigen::Dynamic, 1>;
  const Eigen::Index n = A.rows();
  if (A.cols() != n || b.size() != n || poles.size() != n) {
    throw std::invalid_argument("PlaceSingleInput: need n x n A, n-vector b and n poles");
  }
  const CMatL a = A.cast<long double>().cast<CL>();
  const CVecL bl = b.cast<long double>().cast<CL>();
  CMatL x(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const CL p(static_cast<long double>(poles(i).real()), static_cast<long double>(poles(i).imag()));
    CMatL shifted = a;
    shifted.diagonal().array() -= p;
    auto lu = shifted.fullPivLu();
    if (!lu.isInvertible()) {
      throw std::invalid_argument("PlaceSingleInput: a desired pole equals an eigenvalue of A");
    }
    x.col(i) = lu.solve(bl);
  }
  // K X = 1'  <=>  X' K' = 1
  const CVecL ones = CVecL::Ones(n);
  const CVecL k = x.transpose().fullPivLu().solve(ones);
  Eigen::RowVectorXd out(n);
  for (Eigen::Index i = 0; i < n; ++i) out(i) = static_cast<double>(k(i).real());
  return out;
}

Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& M) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(M, false);
  std::vector<std::complex<double>> v(solver.eigenvalues().data(),
                                      solver.eigenvalues().data() + solver.eigenvalues().size());
  std::sort(v.begin(), v.end(), [](auto x, auto y) {
    if (x.real() != y.real()) return x.real() > y.real();
    return x.imag() < y.imag();
  });
  Eigen::VectorXcd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}

}  // namespace velbench::control
