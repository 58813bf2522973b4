// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Ceres settings and the summary copy the small fits share (battery, coast-down: dense
// problems of a few parameters, solved to tight tolerances). Private to src/fit.
#include <ceres/ceres.h>

#include "velbench/fit/fit_types.hpp"

namespace velbench::fit::internal {

inline ceres::Solver::Options DenseSolverOptions(int max_iterations, bool verbose) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.minimizer_progress_to_stdout = verbose;
  so.logging_type = verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return so;
}

inline void CopySolverSummary(const ceres::Solver::Summary& summary, SolverReport& out) {
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
}

}  // namespace velbench::fit::internal
