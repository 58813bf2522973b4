// SPDX-License-Identifier: Apache-2.0
// Shared summary pieces of the identification fits (fit_types.hpp).
#include "velbench/fit/fit_types.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

namespace velbench::fit {

Conditioning JudgeCovariance(const Eigen::MatrixXd& scaled_covariance, const std::vector<FittedParameter>& parameters,
                             const ConditioningOptions& options) {
  Conditioning c;
  c.covariance_available = true;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled_covariance, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  c.condition_number = lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
  std::string worst;
  for (const auto& p : parameters) {
    const double rel = p.value != 0.0 ? std::abs(p.std_dev / p.value) : std::numeric_limits<double>::infinity();
    if (!(rel <= c.max_relative_std)) {
      c.max_relative_std = rel;
      worst = p.name;
    }
  }
  char buf[256];
  if (!(c.condition_number <= options.max_condition_number)) {
    c.ill_conditioned = true;
    std::snprintf(buf, sizeof buf, "condition number of the scaled covariance %.3g exceeds %.3g", c.condition_number,
                  options.max_condition_number);
    c.warning = buf;
  }
  if (!(c.max_relative_std <= options.max_relative_std)) {
    c.ill_conditioned = true;
    std::snprintf(buf, sizeof buf, "%s has a relative standard deviation of %.3g (limit %.3g)", worst.c_str(),
                  c.max_relative_std, options.max_relative_std);
    c.warning += (c.warning.empty() ? "" : "; ") + std::string(buf);
  }
  if (c.ill_conditioned)
    c.warning = "ILL-CONDITIONED: " + c.warning + ": the log does not excite these parameters enough";
  return c;
}

Conditioning RankDeficient(const std::string& detail) {
  Conditioning c;
  c.covariance_available = false;
  c.condition_number = std::numeric_limits<double>::infinity();
  c.max_relative_std = std::numeric_limits<double>::infinity();
  c.ill_conditioned = true;
  c.warning = "ILL-CONDITIONED: the Jacobian is rank-deficient, no covariance (" + detail +
              "): the log does not excite all parameters";
  return c;
}

FitQuality Quality(const std::vector<double>& measured, const std::vector<double>& predicted) {
  FitQuality q;
  q.samples = measured.size();
  if (measured.empty()) return q;
  double mean = 0.0;
  for (double y : measured) mean += y;
  mean /= static_cast<double>(measured.size());
  double sse = 0.0, sst = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    sse += (measured[i] - predicted[i]) * (measured[i] - predicted[i]);
    sst += (measured[i] - mean) * (measured[i] - mean);
  }
  q.rmse = std::sqrt(sse / static_cast<double>(measured.size()));
  q.fit_percent = sst > 0.0 ? 100.0 * (1.0 - std::sqrt(sse / sst)) : 0.0;
  return q;
}

}  // namespace velbench::fit
