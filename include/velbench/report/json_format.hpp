// SPDX-License-Identifier: Apache-2.0
#pragma once
// JSON helpers of the --json summaries (report/, the velbench subcommands; nlohmann::json).
// Complex numbers are [re, im]; infinite margins are null.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace velbench::report {

nlohmann::json ComplexToJson(const Eigen::VectorXcd& v);
nlohmann::json ToJson(const Eigen::MatrixXd& m);  ///< row-major list of rows (vectors: flat)
nlohmann::json FiniteOrNull(double v);

}  // namespace velbench::report
