// SPDX-License-Identifier: Apache-2.0
#include "velbench/report/json_format.hpp"

#include <cmath>

namespace velbench::report {

nlohmann::json ComplexToJson(const Eigen::VectorXcd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back({v(i).real(), v(i).imag()});
  return out;
}

nlohmann::json ToJson(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  if (m.rows() == 1 || m.cols() == 1) {
    for (Eigen::Index i = 0; i < m.size(); ++i) out.push_back(m.data()[i]);
    return out;
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(row);
  }
  return out;
}

nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace velbench::report
