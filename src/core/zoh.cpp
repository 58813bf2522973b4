// SPDX-License-Identifier: Apache-2.0
#include "velbench/core/zoh.hpp"

#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace velbench::core {

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> ZohDiscretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                          double step_s) {
  if (A.rows() != A.cols() || B.rows() != A.rows()) {
    throw std::invalid_argument("ZohDiscretize: A must be square and B must have as many rows");
  }
  if (!(step_s > 0.0)) throw std::invalid_argument("ZohDiscretize: step must be positive");
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * step_s;
  augmented.topRightCorner(n, m) = B * step_s;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

}  // namespace velbench::core
