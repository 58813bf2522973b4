// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/care.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <complex>
#include <stdexcept>
#include <vector>

namespace velbench::control {
namespace {

using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using CMatL = Eigen::Matrix<std::complex<long double>, Eigen::Dynamic, Eigen::Dynamic>;

MatL Residual(const MatL& a, const MatL& s, const MatL& q, const MatL& p) {
  return a.transpose() * p + p * a - p * s * p + q;
}

// Solves Acl' P + P Acl = -W via the Kronecker form (n <= ~10 here, so n^2 unknowns is cheap).
MatL SolveLyapunov(const MatL& acl, const MatL& w) {
  const Eigen::Index n = acl.rows();
  MatL big = MatL::Zero(n * n, n * n);
  const MatL at = acl.transpose();
  // vec(At P + P Acl) = (I kron At + Acl' kron I) vec(P), column-major vec.
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index row = j * n + i;
      for (Eigen::Index k = 0; k < n; ++k) {
        big(row, j * n + k) += at(i, k);   // (At P)_{ij} = sum_k At_ik P_kj
        big(row, k * n + i) += acl(k, j);  // (P Acl)_{ij} = sum_k P_ik Acl_kj
      }
    }
  }
  Eigen::Matrix<long double, Eigen::Dynamic, 1> rhs(n * n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) rhs(j * n + i) = -w(i, j);
  const Eigen::Matrix<long double, Eigen::Dynamic, 1> v = big.fullPivLu().solve(rhs);
  MatL p(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) p(i, j) = v(j * n + i);
  return (p + p.transpose()) / 2.0L;
}

}  // namespace

Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R, CareSummary* summary) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != B.cols() ||
      R.cols() != B.cols()) {
    throw std::invalid_argument("SolveCare: inconsistent matrix sizes");
  }
  const MatL a = A.cast<long double>();
  const MatL b = B.cast<long double>();
  const MatL q = Q.cast<long double>();
  const MatL r_inv = R.cast<long double>().inverse();
  const MatL s = b * r_inv * b.transpose();

  MatL h(2 * n, 2 * n);
  h << a, -s, -q, -a.transpose();
  Eigen::ComplexEigenSolver<CMatL> eig(h.cast<std::complex<long double>>());
  if (eig.info() != Eigen::Success) throw std::runtime_error("SolveCare: eigen-decomposition failed");
  std::vector<Eigen::Index> stable;
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (eig.eigenvalues()(i).real() < 0) stable.push_back(i);
  if (static_cast<Eigen::Index>(stable.size()) != n) {
    throw std::runtime_error(
        "SolveCare: Hamiltonian has eigenvalues on the imaginary axis "
        "(is (A, B) stabilisable and (A, Q) detectable?)");
  }
  CMatL x1(n, n), x2(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    x1.col(k) = eig.eigenvectors().col(stable[static_cast<std::size_t>(k)]).head(n);
    x2.col(k) = eig.eigenvectors().col(stable[static_cast<std::size_t>(k)]).tail(n);
  }
  MatL p = (x2 * x1.inverse()).real();
  p = (p + p.transpose()) / 2.0L;

  // Newton-Kleinman polishing: P_{k+1} solves (A - S P_k)' P + P (A - S P_k) = -(Q + P_k S P_k).
  const long double q_norm = std::max(q.norm(), 1e-300L);
  long double res = Residual(a, s, q, p).norm() / q_norm;
  int iterations = 0;
  for (; iterations < 20 && res > 1e-17L; ++iterations) {
    const MatL acl = a - s * p;
    const MatL next = SolveLyapunov(acl, q + p * s * p);
    const long double next_res = Residual(a, s, q, next).norm() / q_norm;
    if (!(next_res < res)) break;
    p = next;
    res = next_res;
  }
  if (summary != nullptr) {
    summary->newton_iterations = iterations;
    summary->relative_residual = static_cast<double>(res);
  }
  return p.cast<double>();
}

Eigen::MatrixXd LqrGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R, CareSummary* summary) {
  const Eigen::MatrixXd p = SolveCare(A, B, Q, R, summary);
  return R.inverse() * B.transpose() * p;
}

}  // namespace velbench::control
