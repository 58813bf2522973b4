// SPDX-License-Identifier: Apache-2.0
#pragma once
// Exact zero-order-hold discretisation of dx/dt = A x + B u with u held over one step:
//   x[k+1] = Phi x[k] + Gamma u[k],   [Phi Gamma; 0 I] = expm([A B; 0 0] * step_s).
// Uses Eigen's MatrixExponential (Pade approximant with scaling and squaring).
//
// Usage:
//   auto [phi, gamma] = velbench::core::ZohDiscretize(A, B, 1e-4);

#include <Eigen/Core>
#include <utility>

namespace velbench::core {

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> ZohDiscretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                          double step_s);

}  // namespace velbench::core
