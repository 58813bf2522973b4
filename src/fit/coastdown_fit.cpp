// SPDX-License-Identifier: Apache-2.0
// Coast-down road-load fit (model and method: coastdown_fit.hpp).
#include "velbench/fit/coastdown_fit.hpp"
#include "ceres_solve.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace velbench::fit {
namespace {

// Central differences over ±1 s for the regression start: short enough for the curvature of v(t)
// (time constant ~ m lambda / (2 F2 v) ~ 1 min), long enough to average the speed noise.
constexpr double kDifferenceHalfWindow_s = 1.0;

template <typename T>
T Decel(const T* f, const T& v, double m_eff) {
  return -(f[0] + f[1] * v + f[2] * v * v) / T(m_eff);
}

template <typename T>
T Rk4Speed(const T* f, const T& v, double m_eff, double h) {
  const T k1 = Decel(f, v, m_eff);
  const T k2 = Decel(f, T(v + T(0.5 * h) * k1), m_eff);
  const T k3 = Decel(f, T(v + T(0.5 * h) * k2), m_eff);
  const T k4 = Decel(f, T(v + T(h) * k3), m_eff);
  return v + T(h / 6.0) * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

// Coordinates c_i = F_i v_m^i / F_mean (coastdown_fit.hpp): F_i = c_i · unit_i.
struct CoastdownResidual {
  const CoastdownLog* log;
  double m_eff;
  std::array<double, 3> unit;

  template <typename T>
  bool operator()(const T* c, const T* v0, T* r) const {
    const T f[3] = {c[0] * T(unit[0]), c[1] * T(unit[1]), c[2] * T(unit[2])};
    T v = v0[0];
    for (std::size_t k = 0; k < log->size(); ++k) {
      r[k] = v - T(log->speed_m_s[k]);
      v = Rk4Speed(f, v, m_eff, log->step_s);
    }
    return true;
  }
};

}  // namespace

std::vector<double> SimulateCoastdown(const RoadLoadCoefficients& f, double mass_kg, double rotational_mass_factor,
                                      double v0_m_s, double step_s, std::size_t samples, int substeps) {
  const double coef[3] = {f.F0_n, f.F1_n_per_m_s, f.F2_n_per_m2_s2};
  const double m_eff = mass_kg * rotational_mass_factor;
  const double h = step_s / substeps;
  std::vector<double> v(samples);
  double x = v0_m_s;
  for (std::size_t k = 0; k < samples; ++k) {
    v[k] = x;
    for (int s = 0; s < substeps; ++s) x = Rk4Speed(coef, x, m_eff, h);
  }
  return v;
}

namespace {

// The test mass and rotational mass factor: the options over the log's metadata, checked.
void ResolveMass(const CoastdownLog& log, const CoastdownFitOptions& options, CoastdownFitSummary& out) {
  const std::optional<double> mass = options.mass_kg ? options.mass_kg : log.mass_kg;
  const std::optional<double> lambda =
      options.rotational_mass_factor ? options.rotational_mass_factor : log.rotational_mass_factor;
  if (!mass)
    throw IdentificationError(log.source + ": the test mass is unknown: give '# mass_kg: M' in the log or --mass-kg");
  if (!lambda) {
    throw IdentificationError(log.source +
                              ": the rotational mass factor is unknown: give '# rotational_mass_factor: L' in the log "
                              "or --rotational-mass-factor");
  }
  if (!(*mass > 0.0)) throw IdentificationError(log.source + ": mass_kg must be positive");
  if (!(*lambda >= 1.0)) throw IdentificationError(log.source + ": rotational_mass_factor must be >= 1 (eq. 2.5)");
  out.mass_kg = *mass;
  out.rotational_mass_factor = *lambda;
}

void CheckSpeedRange(const CoastdownLog& log, const CoastdownFitOptions& options) {
  const auto [v_lo, v_hi] = std::minmax_element(log.speed_m_s.begin(), log.speed_m_s.end());
  if (!(*v_lo > 0.0)) {
    throw IdentificationError(log.source + ": the speed reaches " + std::to_string(*v_lo) +
                              " m/s: cut the log above standstill (rolling resistance changes sign there)");
  }
  if (!(log.speed_m_s.front() - log.speed_m_s.back() > 0.0)) {
    throw IdentificationError(log.source + ": no deceleration: the speed does not fall over the log; not a coast-down");
  }
  if (*v_hi / *v_lo < options.min_speed_ratio) {
    throw IdentificationError(log.source + ": speed range " + std::to_string(*v_lo) + " .. " + std::to_string(*v_hi) +
                              " m/s is too narrow (ratio < " + std::to_string(options.min_speed_ratio) +
                              ") to separate F0, F1 and F2");
  }
}

// Regression start: -m_eff dv/dt on [1, v, v²], and the mean |F| of the differenced samples.
struct RegressionStart {
  Eigen::Vector3d coefficients;
  double mean_force_n = 0.0;
};

RegressionStart Regress(const CoastdownLog& log, double m_eff) {
  const std::size_t n = log.size();
  const double h = log.step_s;
  const auto half = static_cast<std::size_t>(std::max(1.0, std::round(kDifferenceHalfWindow_s / h)));
  if (n < 2 * half + 10) throw IdentificationError(log.source + ": log too short for a coast-down fit");
  const std::size_t rows = n - 2 * half;
  Eigen::MatrixXd a(rows, 3);
  Eigen::VectorXd b(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t k = r + half;
    const double v = log.speed_m_s[k];
    a.row(static_cast<Eigen::Index>(r)) << 1.0, v, v * v;
    b[static_cast<Eigen::Index>(r)] =
        -m_eff * (log.speed_m_s[k + half] - log.speed_m_s[k - half]) / (2.0 * static_cast<double>(half) * h);
  }
  return {a.colPivHouseholderQr().solve(b), b.mean()};
}

void ReportParameters(const Eigen::Vector3d& reg, CoastdownFitSummary& out) {
  const double value[3] = {out.coefficients.F0_n, out.coefficients.F1_n_per_m_s, out.coefficients.F2_n_per_m2_s2};
  const char* names[3] = {"F0", "F1", "F2"};
  const char* units[3] = {"N", "N·s/m", "N·s²/m²"};
  for (int i = 0; i < 3; ++i) {
    out.parameters.push_back({names[i], units[i], value[i], std::numeric_limits<double>::quiet_NaN(), reg[i]});
  }
}

void EstimateUncertainty(ceres::Problem& problem, std::array<double, 3>& c, const std::array<double, 3>& unit,
                         double s2, const CoastdownFitOptions& options, CoastdownFitSummary& out) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> pairs = {{c.data(), c.data()}};
  if (!covariance.Compute(pairs, &problem)) {
    out.conditioning = RankDeficient("ceres::Covariance, dense SVD");
    return;
  }
  Eigen::Matrix3d cov;
  covariance.GetCovarianceBlock(c.data(), c.data(), cov.data());  // symmetric: layout irrelevant
  cov *= s2;
  for (int i = 0; i < 3; ++i)
    out.parameters[static_cast<std::size_t>(i)].std_dev =
        std::sqrt(std::max(cov(i, i), 0.0)) * unit[static_cast<std::size_t>(i)];
  out.conditioning = JudgeCovariance(cov, out.parameters, options.conditioning);
}

}  // namespace

CoastdownFitSummary FitCoastdown(const CoastdownLog& log, const CoastdownFitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CoastdownFitSummary out;
  ResolveMass(log, options, out);
  const double mass = out.mass_kg, lambda = out.rotational_mass_factor;
  const double m_eff = mass * lambda;
  const std::size_t n = log.size();
  const double h = log.step_s;
  CheckSpeedRange(log, options);

  const RegressionStart regression = Regress(log, m_eff);
  const Eigen::Vector3d& reg = regression.coefficients;
  out.regression = {reg[0], reg[1], reg[2]};

  double v_mean = 0.0;
  for (double v : log.speed_m_s) v_mean += v;
  v_mean /= static_cast<double>(n);
  const double f_mean = std::max(std::abs(regression.mean_force_n), 1e-9);
  const std::array<double, 3> unit = {f_mean, f_mean / v_mean, f_mean / (v_mean * v_mean)};
  std::array<double, 3> c = {reg[0] / unit[0], reg[1] / unit[1], reg[2] / unit[2]};
  double v0 = log.speed_m_s.front();

  ceres::Problem problem;
  auto* cost = new ceres::AutoDiffCostFunction<CoastdownResidual, ceres::DYNAMIC, 3, 1>(
      new CoastdownResidual{&log, m_eff, unit}, static_cast<int>(n));
  problem.AddResidualBlock(cost, nullptr, c.data(), &v0);
  const ceres::Solver::Options so = internal::DenseSolverOptions(options.max_iterations, options.verbose);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  internal::CopySolverSummary(summary, out.solver);
  if (summary.termination_type == ceres::FAILURE)
    throw IdentificationError(log.source + ": the coast-down fit failed: " + summary.message);

  out.coefficients = {c[0] * unit[0], c[1] * unit[1], c[2] * unit[2]};
  out.initial_speed_m_s = v0;
  const std::vector<double> pred = SimulateCoastdown(out.coefficients, mass, lambda, v0, h, n);
  out.speed = Quality(log.speed_m_s, pred);
  out.noise_estimate_m_s =
      out.speed.rmse * std::sqrt(static_cast<double>(n) / std::max(1.0, static_cast<double>(n) - 4.0));
  const double s2 = out.noise_estimate_m_s * out.noise_estimate_m_s;
  ReportParameters(reg, out);
  EstimateUncertainty(problem, c, unit, s2, options, out);
  out.solver.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace velbench::fit
