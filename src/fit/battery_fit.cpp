// SPDX-License-Identifier: Apache-2.0
// 2-RC equivalent-circuit identification (model and method: battery_fit.hpp).
#include "velbench/fit/battery_fit.hpp"
#include "ceres_solve.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace velbench::fit {
namespace {

constexpr int kRc = 5;  // R0, R1, C1, R2, C2 as log-parameters
// Start time constants of the links (battery_fit.hpp): distinct so the fast/slow roles are set.
constexpr double kTau1Start_s = 10.0;
constexpr double kTau2Start_s = 200.0;

// Knot interval and weight of each sample's SOC, computed once (SOC is an input).
struct Interp {
  int index = 0;
  double weight = 0.0;  // OCV = (1 - w) ocv[index] + w ocv[index + 1]
};

std::vector<Interp> Interpolation(const std::vector<double>& knots, const std::vector<double>& soc) {
  std::vector<Interp> out(soc.size());
  const int last = static_cast<int>(knots.size()) - 2;
  for (std::size_t i = 0; i < soc.size(); ++i) {
    const auto it = std::upper_bound(knots.begin(), knots.end(), soc[i]);
    const int k = std::clamp(static_cast<int>(it - knots.begin()) - 1, 0, last);
    const double w = (soc[i] - knots[k]) / (knots[k + 1] - knots[k]);
    out[i] = {k, std::clamp(w, 0.0, 1.0)};
  }
  return out;
}

struct BatteryResidual {
  const BatteryLog* log;
  const std::vector<Interp>* interp;
  std::array<double, kRc> scale;  // start values: p = scale·exp(θ)

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    using std::exp;
    const T* th = p[0];
    const T* v0 = p[1];
    const T* ocv = p[2];
    const T r0 = T(scale[0]) * exp(th[0]), r1 = T(scale[1]) * exp(th[1]), c1 = T(scale[2]) * exp(th[2]);
    const T r2 = T(scale[3]) * exp(th[3]), c2 = T(scale[4]) * exp(th[4]);
    const double h = log->step_s;
    const T a1 = exp(T(-h) / (r1 * c1)), a2 = exp(T(-h) / (r2 * c2));
    T v1 = v0[0], v2 = v0[1];
    for (std::size_t k = 0; k < log->size(); ++k) {
      const Interp& q = (*interp)[k];
      const T o = T(1.0 - q.weight) * ocv[q.index] + T(q.weight) * ocv[q.index + 1];
      const double i = log->current_a[k];
      r[k] = o - r0 * T(i) - v1 - v2 - T(log->voltage_v[k]);
      // Exact for the current held over the sample period.
      v1 = a1 * v1 + r1 * (T(1) - a1) * T(i);
      v2 = a2 * v2 + r2 * (T(1) - a2) * T(i);
    }
    return true;
  }
};

double MedianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

double EquivalentCircuit::Ocv(double soc) const {
  if (soc <= ocv_soc.front()) return ocv_v.front();
  if (soc >= ocv_soc.back()) return ocv_v.back();
  const auto it = std::upper_bound(ocv_soc.begin(), ocv_soc.end(), soc);
  const std::size_t k = static_cast<std::size_t>(it - ocv_soc.begin()) - 1;
  const double w = (soc - ocv_soc[k]) / (ocv_soc[k + 1] - ocv_soc[k]);
  return (1.0 - w) * ocv_v[k] + w * ocv_v[k + 1];
}

std::vector<double> EquivalentCircuit::Simulate(const BatteryLog& log, double v1_0, double v2_0) const {
  const double a1 = std::exp(-log.step_s / (R1_ohm * C1_f)), a2 = std::exp(-log.step_s / (R2_ohm * C2_f));
  // Sized by the inputs: the synthesiser calls this before the log has voltages.
  std::vector<double> v(log.current_a.size());
  double v1 = v1_0, v2 = v2_0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double i = log.current_a[k];
    v[k] = Ocv(log.soc[k]) - R0_ohm * i - v1 - v2;
    v1 = a1 * v1 + R1_ohm * (1.0 - a1) * i;
    v2 = a2 * v2 + R2_ohm * (1.0 - a2) * i;
  }
  return v;
}

namespace {

// The logged current and SOC ranges (the checks and the start values read them).
struct LogRanges {
  double i_lo_a = 0.0, i_hi_a = 0.0;
  double soc_lo = 0.0, soc_hi = 0.0;
};

LogRanges CheckBatteryLog(const BatteryLog& log, const BatteryFitOptions& options) {
  const std::size_t n = log.size();
  if (log.current_a.size() != n || log.soc.size() != n)
    throw IdentificationError(log.source + ": battery log columns have different lengths");
  const double duration = static_cast<double>(n) * log.step_s;
  if (duration < options.min_duration_s) {
    throw IdentificationError(log.source + ": log too short to identify the battery: " + std::to_string(duration) +
                              " s, need at least " + std::to_string(options.min_duration_s) +
                              " s (the slow RC link and the OCV are otherwise indistinguishable)");
  }
  const auto [i_lo, i_hi] = std::minmax_element(log.current_a.begin(), log.current_a.end());
  if (*i_hi - *i_lo <= 0.0) {
    throw IdentificationError(log.source + ": no excitation: the current is constant, R and C cannot be identified");
  }
  const auto [s_lo, s_hi] = std::minmax_element(log.soc.begin(), log.soc.end());
  if (*s_hi - *s_lo < 0.5 * options.ocv_knot_spacing) {
    throw IdentificationError(log.source + ": SOC range " + std::to_string(*s_hi - *s_lo) +
                              " is too small for an OCV curve with knots every " +
                              std::to_string(options.ocv_knot_spacing));
  }
  return {*i_lo, *i_hi, *s_lo, *s_hi};
}

// Knots: the multiples of ocv_knot_spacing that bracket the logged SOC range (OCV at round
// SOC values, as a datasheet gives it); the 1e-9 keeps 0.9/0.1 = 9.000000000000002 from adding
// an empty knot at 1.0.
std::vector<double> OcvKnots(const LogRanges& range, double dk) {
  const auto k_lo = static_cast<int>(std::floor(range.soc_lo / dk + 1e-9));
  const auto k_hi = std::max(k_lo + 1, static_cast<int>(std::ceil(range.soc_hi / dk - 1e-9)));
  std::vector<double> knots;
  for (int k = k_lo; k <= k_hi; ++k) knots.push_back(std::clamp(k * dk, 0.0, 1.0));
  return knots;
}

// Start values of R and C: options.initial, else R0 from the median voltage jump at the current steps.
EquivalentCircuit StartCircuit(const BatteryLog& log, const BatteryFitOptions& options, const LogRanges& range) {
  EquivalentCircuit init;
  if (options.initial) return *options.initial;
  std::vector<double> jumps;
  const double big = 0.2 * std::max(std::abs(range.i_lo_a), std::abs(range.i_hi_a));
  for (std::size_t k = 1; k < log.size(); ++k) {
    const double di = log.current_a[k] - log.current_a[k - 1];
    if (std::abs(di) > big) jumps.push_back(-(log.voltage_v[k] - log.voltage_v[k - 1]) / di);
  }
  init.R0_ohm = jumps.empty() ? 0.0 : MedianOf(jumps);
  if (!(init.R0_ohm > 0.0))
    throw IdentificationError(log.source + ": no current steps with a voltage response; cannot start the battery fit");
  init.R1_ohm = init.R2_ohm = init.R0_ohm;
  init.C1_f = kTau1Start_s / init.R1_ohm;
  init.C2_f = kTau2Start_s / init.R2_ohm;
  return init;
}

// OCV start: V + R0 I averaged over each knot's samples (weighted by the interpolation).
std::vector<double> OcvStart(const BatteryLog& log, double r0_ohm, const std::vector<Interp>& interp,
                             std::size_t knots) {
  std::vector<double> ocv(knots, 0.0), wsum(knots, 0.0);
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double v = log.voltage_v[k] + r0_ohm * log.current_a[k];
    const auto j = static_cast<std::size_t>(interp[k].index);
    ocv[j] += (1.0 - interp[k].weight) * v;
    wsum[j] += 1.0 - interp[k].weight;
    ocv[j + 1] += interp[k].weight * v;
    wsum[j + 1] += interp[k].weight;
  }
  for (std::size_t j = 0; j < ocv.size(); ++j) {
    if (!(wsum[j] > 0.0))
      throw IdentificationError(log.source + ": an OCV knot has no data; use a larger ocv_knot_spacing");
    ocv[j] /= wsum[j];
  }
  return ocv;
}

// The unknowns Ceres moves: θ (log R, C relative to the start), the RC voltages at t = 0, the OCV knots.
// Member order matters bit for bit: ceres::Covariance orders the blocks by address (the
// covariance's rounding follows), and this order, OCV (heap) < v0 < θ, is the one of the first version.
struct BatteryUnknowns {
  std::array<double, 2> v0{};
  std::array<double, kRc> theta{};
  std::vector<double> ocv;
};

void AddBatteryResidual(ceres::Problem& problem, const BatteryLog& log, const std::vector<Interp>& interp,
                        const std::array<double, kRc>& scale, BatteryUnknowns& x) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<BatteryResidual, 8>(new BatteryResidual{&log, &interp, scale});
  cost->AddParameterBlock(kRc);
  cost->AddParameterBlock(2);
  cost->AddParameterBlock(static_cast<int>(x.ocv.size()));
  cost->SetNumResiduals(static_cast<int>(log.size()));
  problem.AddResidualBlock(cost, nullptr, {x.theta.data(), x.v0.data(), x.ocv.data()});
}

void ReportParameters(const EquivalentCircuit& c, const std::array<double, kRc>& scale,
                      const std::vector<double>& ocv_start, BatteryFitSummary& out) {
  const double rc[kRc] = {c.R0_ohm, c.R1_ohm, c.C1_f, c.R2_ohm, c.C2_f};
  const char* names[kRc] = {"R0", "R1", "C1", "R2", "C2"};
  const char* units[kRc] = {"ohm", "ohm", "F", "ohm", "F"};
  for (int k = 0; k < kRc; ++k)
    out.parameters.push_back({names[k], units[k], rc[k], std::numeric_limits<double>::quiet_NaN(), scale[k]});
  for (std::size_t j = 0; j < c.ocv_v.size(); ++j) {
    char name[32];
    std::snprintf(name, sizeof name, "OCV@%.3f", c.ocv_soc[j]);
    out.parameters.push_back({name, "V", c.ocv_v[j], std::numeric_limits<double>::quiet_NaN(), ocv_start[j]});
  }
}

// Covariance of the reported parameters in scaled coordinates: θ (relative R, C) and OCV/OCV.
void EstimateUncertainty(ceres::Problem& problem, BatteryUnknowns& x, double s2, const BatteryFitOptions& options,
                         BatteryFitSummary& out) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(co);
  const std::vector<double>& ocv = x.ocv;
  const std::vector<std::pair<const double*, const double*>> pairs = {
      {x.theta.data(), x.theta.data()}, {x.theta.data(), ocv.data()}, {ocv.data(), ocv.data()}};
  if (!covariance.Compute(pairs, &problem)) {
    out.conditioning = RankDeficient("ceres::Covariance, dense SVD");
    return;
  }
  const int m = kRc + static_cast<int>(ocv.size());
  Eigen::MatrixXd cov(m, m);
  std::vector<const double*> blocks = {x.theta.data(), ocv.data()};
  covariance.GetCovarianceMatrix(blocks, cov.data());  // row-major == col-major: symmetric
  // Scaled coordinates: θ is already relative (dp/p = dθ); OCV volts are divided by |OCV|.
  Eigen::VectorXd to_rel = Eigen::VectorXd::Ones(m);
  for (std::size_t j = 0; j < ocv.size(); ++j) to_rel[kRc + static_cast<int>(j)] = 1.0 / std::abs(ocv[j]);
  const Eigen::MatrixXd rel = s2 * to_rel.asDiagonal() * cov * to_rel.asDiagonal();
  for (int k = 0; k < m; ++k) {
    const double sd = std::sqrt(std::max(rel(k, k), 0.0));
    out.parameters[static_cast<std::size_t>(k)].std_dev =
        sd * std::abs(out.parameters[static_cast<std::size_t>(k)].value);
  }
  out.conditioning = JudgeCovariance(rel, out.parameters, options.conditioning);
}

}  // namespace

BatteryFitSummary FitBattery(const BatteryLog& log, const BatteryFitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = log.size();
  const LogRanges range = CheckBatteryLog(log, options);
  EquivalentCircuit c;
  c.ocv_soc = OcvKnots(range, options.ocv_knot_spacing);
  const std::vector<Interp> interp = Interpolation(c.ocv_soc, log.soc);

  const EquivalentCircuit init = StartCircuit(log, options, range);
  const std::array<double, kRc> scale = {init.R0_ohm, init.R1_ohm, init.C1_f, init.R2_ohm, init.C2_f};
  for (double s : scale) {
    if (!(s > 0.0) || !std::isfinite(s)) throw IdentificationError("FitBattery: initial R and C must be positive");
  }
  BatteryUnknowns x;
  x.ocv = OcvStart(log, init.R0_ohm, interp, c.ocv_soc.size());
  const std::vector<double> ocv_start = x.ocv;

  ceres::Problem problem;
  AddBatteryResidual(problem, log, interp, scale, x);
  const ceres::Solver::Options so = internal::DenseSolverOptions(options.max_iterations, options.verbose);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  BatteryFitSummary out;
  internal::CopySolverSummary(summary, out.solver);
  if (summary.termination_type == ceres::FAILURE)
    throw IdentificationError(log.source + ": the battery fit failed: " + summary.message);

  c.R0_ohm = scale[0] * std::exp(x.theta[0]);
  c.R1_ohm = scale[1] * std::exp(x.theta[1]);
  c.C1_f = scale[2] * std::exp(x.theta[2]);
  c.R2_ohm = scale[3] * std::exp(x.theta[3]);
  c.C2_f = scale[4] * std::exp(x.theta[4]);
  c.ocv_v = x.ocv;
  out.circuit = c;
  out.v1_0_v = x.v0[0];
  out.v2_0_v = x.v0[1];
  const std::vector<double> pred = c.Simulate(log, x.v0[0], x.v0[1]);
  out.voltage = Quality(log.voltage_v, pred);
  const std::size_t n_params = kRc + 2 + x.ocv.size();
  out.noise_estimate_v =
      out.voltage.rmse * std::sqrt(static_cast<double>(n) / std::max<double>(1.0, static_cast<double>(n - n_params)));
  const double s2 = out.noise_estimate_v * out.noise_estimate_v;
  ReportParameters(c, scale, ocv_start, out);
  EstimateUncertainty(problem, x, s2, options, out);
  out.solver.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace velbench::fit
