// SPDX-License-Identifier: Apache-2.0
// Three-mass plant identification by multiple shooting (method and choices: plant_fit.hpp).
#include "velbench/fit/plant_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

namespace velbench::fit {
namespace {

using bench::ThreeMassPlant;

constexpr int kParams = 7;
constexpr int kStates = 5;
constexpr int kJetSize = kParams + kStates;  // derivatives w.r.t. θ and the segment's own x0
// Twist gaps weighted like speed gaps times this rate: a twist error e lets the shaft moment
// ring at about the fast mode, ~1000 rad/s, so e·1000 is the speed error it causes.
constexpr double kContinuityTwistRate = 1000.0;
// At least this many samples per segment: fewer makes the states barely determined by data.
constexpr int kMinSegmentSamples = 20;

template <typename T>
using State = Eigen::Matrix<T, kStates, 1>;

template <typename T>
ThreeMassPlant<T> PlantFromTheta(const T* theta, const std::array<double, kParams>& scale) {
  using std::exp;
  return {T(scale[0]) * exp(theta[0]), T(scale[1]) * exp(theta[1]), T(scale[2]) * exp(theta[2]),
          T(scale[3]) * exp(theta[3]), T(scale[4]) * exp(theta[4]), T(scale[5]) * exp(theta[5]),
          T(scale[6]) * exp(theta[6])};
}

std::array<double, kParams> PlantArray(const ThreeMassPlant<double>& p) {
  return {p.J_T, p.J_W, p.J_Pt2W, p.K_S, p.D_S, p.K_Ax, p.D_Ax};
}

// Classical RK4 with the inputs held over the step (the log's zero-order hold).
template <typename T>
State<T> Rk4(const ThreeMassPlant<T>& plant, const State<T>& x, const Eigen::Matrix<T, 3, 1>& u, double h) {
  const T hh(h), half(0.5 * h), sixth(h / 6.0);
  const State<T> k1 = plant.Derivatives(x, u);
  const State<T> k2 = plant.Derivatives(x + half * k1, u);
  const State<T> k3 = plant.Derivatives(x + half * k2, u);
  const State<T> k4 = plant.Derivatives(x + hh * k3, u);
  return x + sixth * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

double ContinuityWeight(int state, double w) {
  return (state == bench::kTwistS || state == bench::kTwistAx) ? w * kContinuityTwistRate : w;
}

struct Segment {
  int begin = 0, size = 0;  // sample indices [begin, begin + size)
  bool has_next = false;
};

// One segment: data residuals (omega_M and, if used, omega_W at each sample) and, except for the
// last segment, the continuity residual w·(x(end) - x0_next). A hand-written CostFunction around
// a Jet<12> evaluation: autodiff over θ and this segment's x0 only, since the continuity
// residual is linear in x0_next with the constant Jacobian -w·I (a Jet<17> would cost ~40 % more).
class SegmentCost final : public ceres::CostFunction {
 public:
  SegmentCost(const PlantLog& log, bool hub, const Segment& seg, const std::array<double, kParams>& scale,
              const double* w)
      : log_(log), hub_(hub), seg_(seg), scale_(scale), w_(w) {
    set_num_residuals(seg.size * (hub ? 2 : 1) + (seg.has_next ? kStates : 0));
    mutable_parameter_block_sizes()->push_back(kParams);
    mutable_parameter_block_sizes()->push_back(kStates);
    if (seg.has_next) mutable_parameter_block_sizes()->push_back(kStates);
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const double* next = seg_.has_next ? p[2] : nullptr;
    if (jacobians == nullptr) {
      Compute<double>(p[0], p[1], next, residuals);
      return true;
    }
    using Jet = ceres::Jet<double, kJetSize>;
    std::array<Jet, kParams> theta;
    std::array<Jet, kStates> x0;
    for (int i = 0; i < kParams; ++i) theta[i] = Jet(p[0][i], i);
    for (int i = 0; i < kStates; ++i) x0[i] = Jet(p[1][i], kParams + i);
    std::vector<Jet> r(static_cast<std::size_t>(num_residuals()));
    Compute<Jet>(theta.data(), x0.data(), next, r.data());
    const int n = num_residuals();
    for (int i = 0; i < n; ++i) {
      residuals[i] = r[i].a;
      if (jacobians[0])
        for (int j = 0; j < kParams; ++j) jacobians[0][i * kParams + j] = r[i].v[j];
      if (jacobians[1])
        for (int j = 0; j < kStates; ++j) jacobians[1][i * kStates + j] = r[i].v[kParams + j];
    }
    if (seg_.has_next && jacobians[2]) {
      std::fill(jacobians[2], jacobians[2] + n * kStates, 0.0);
      const int first = n - kStates;
      for (int s = 0; s < kStates; ++s) jacobians[2][(first + s) * kStates + s] = -ContinuityWeight(s, *w_);
    }
    return true;
  }

  template <typename T>
  void Compute(const T* theta, const T* x0, const double* next, T* r) const {
    const ThreeMassPlant<T> plant = PlantFromTheta(theta, scale_);
    State<T> x;
    for (int i = 0; i < kStates; ++i) x[i] = x0[i];
    Eigen::Matrix<T, 3, 1> u(T(0), T(0), T(0));  // M_F is inside side_moment_nm (fit_log.hpp)
    const double h = log_.step_s;
    const auto b = static_cast<std::size_t>(seg_.begin);
    int j = 0;
    for (int k = 0; k < seg_.size; ++k) {
      const std::size_t i = b + static_cast<std::size_t>(k);
      r[j++] = x[bench::kOmegaM] - T(log_.omega_machine_rad_s[i]);
      if (hub_) r[j++] = x[bench::kOmegaW] - T(log_.omega_hub_rad_s[i]);
      if (k + 1 < seg_.size || seg_.has_next) {
        u[bench::kMachineMoment] = T(log_.machine_moment_nm[i]);
        u[bench::kSideMoment] = T(log_.side_moment_nm[i]);
        x = Rk4(plant, x, u, h);
      }
    }
    if (next) {
      for (int s = 0; s < kStates; ++s) r[j++] = T(ContinuityWeight(s, *w_)) * (x[s] - T(next[s]));
    }
  }

 private:
  const PlantLog& log_;
  bool hub_;
  Segment seg_;
  std::array<double, kParams> scale_;
  const double* w_;  // shared: the continuation raises it between solves
};

double StdDev(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size()));
}

void CheckLog(const PlantLog& log, const PlantFitOptions& o, bool hub) {
  const std::size_t n = log.size();
  if (log.machine_moment_nm.size() != n || log.side_moment_nm.size() != n || (hub && log.omega_hub_rad_s.size() != n)) {
    throw IdentificationError(log.source + ": plant log columns have different lengths");
  }
  if (!(log.step_s > 0.0) || !std::isfinite(log.step_s))
    throw IdentificationError(log.source + ": step_s must be positive");
  const double duration = static_cast<double>(n) * log.step_s;
  if (duration < o.min_duration_s) {
    throw IdentificationError(log.source + ": log too short to identify the plant: " + std::to_string(duration) +
                              " s, need at least " + std::to_string(o.min_duration_s) +
                              " s (several periods of the 17 Hz mode and of the excitation)");
  }
  if (o.segment_s / log.step_s < kMinSegmentSamples) {
    throw IdentificationError(log.source + ": segment_s gives fewer than " + std::to_string(kMinSegmentSamples) +
                              " samples per segment");
  }
  // No machine-moment variation: omega_M/M_M (which carries J_T and the CV-shaft mode) is not
  // excited at all; the side moment alone cannot separate the seven parameters.
  const double s_mm = StdDev(log.machine_moment_nm);
  const double s_ms = StdDev(log.side_moment_nm);
  if (!(s_mm > 0.0)) {
    throw IdentificationError(log.source + ": no excitation: the machine moment is constant (std 0 N·m" +
                              std::string(s_ms > 0.0 ? "" : ", and so is the side moment") +
                              "); the plant parameters cannot be identified from this log");
  }
}

std::vector<Segment> MakeSegments(std::size_t n, double step_s, double segment_s) {
  const int len = static_cast<int>(std::lround(segment_s / step_s));
  std::vector<Segment> segs;
  for (int b = 0; b < static_cast<int>(n); b += len) segs.push_back({b, std::min(len, static_cast<int>(n) - b), true});
  // A short tail joins the previous segment instead of being a weakly determined one.
  if (segs.size() > 1 && segs.back().size < len / 2) {
    segs[segs.size() - 2].size += segs.back().size;
    segs.pop_back();
  }
  segs.back().has_next = false;
  return segs;
}

using SegmentStates = std::vector<std::array<double, kStates>>;

// Start values of the segments' states: measured speeds, twists from the quasi-static moment
// balance with the segment's mean acceleration (stage 1 corrects them; this only keeps it short).
SegmentStates InitialStates(const PlantLog& log, const std::vector<Segment>& segs, const PlantFitOptions& options,
                            bool hub) {
  SegmentStates x0(segs.size());
  const auto& ym = log.omega_machine_rad_s;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const auto b = static_cast<std::size_t>(segs[s].begin), e = b + static_cast<std::size_t>(segs[s].size) - 1;
    const double w_w = hub ? log.omega_hub_rad_s[b] : ym[b];
    const double accel = (ym[e] - ym[b]) / (static_cast<double>(e - b) * log.step_s);
    x0[s][bench::kOmegaM] = ym[b];
    x0[s][bench::kOmegaW] = w_w;
    x0[s][bench::kOmegaSx] = w_w;
    x0[s][bench::kTwistS] = (log.machine_moment_nm[b] - options.initial.J_T * accel) / options.initial.K_S;
    x0[s][bench::kTwistAx] = (log.side_moment_nm[b] + options.initial.J_Pt2W * accel) / options.initial.K_Ax;
  }
  return x0;
}

ceres::Solver::Options SolverOptions(const PlantFitOptions& options) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // J is ~1e5 rows x (7 + 5 segments) columns with 12-17 non-zeros a row: sparse normal
  // equations (SuiteSparse CHOLMOD).
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.num_threads = options.num_threads;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  so.gradient_tolerance = 1e-14;
  so.minimizer_progress_to_stdout = options.verbose;
  so.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return so;
}

// Stage 1: states only (θ held), at the start weight; stage 2: everything at the start weight;
// stage 3: the same from there at the final weight. A soft start converges in ~15 iterations
// where the stiff final weight alone needs ~80 from a ±30 % start (continuity locks the
// segments together before the resonances have moved to the data); the final weight then
// closes the gaps to a fraction of the noise in a few more. `weight` is the one the costs read.
SolverReport SolveInStages(ceres::Problem& problem, double* theta, const PlantFitOptions& options, double& weight,
                           const std::string& source) {
  const ceres::Solver::Options so = SolverOptions(options);
  SolverReport report;
  problem.SetParameterBlockConstant(theta);
  ceres::Solver::Summary stage1;
  ceres::Solve(so, &problem, &stage1);
  problem.SetParameterBlockVariable(theta);
  ceres::Solver::Summary stage2;
  ceres::Solve(so, &problem, &stage2);
  report.iterations = static_cast<int>(stage1.iterations.size() + stage2.iterations.size());
  if (options.continuity_weight != weight && stage2.termination_type != ceres::FAILURE) {
    weight = options.continuity_weight;
    ceres::Solve(so, &problem, &stage2);
    report.iterations += static_cast<int>(stage2.iterations.size());
  }
  report.initial_cost = stage2.initial_cost;
  report.final_cost = stage2.final_cost;
  report.converged = stage2.termination_type == ceres::CONVERGENCE;
  report.message = stage2.message;
  if (stage2.termination_type == ceres::FAILURE) {
    throw IdentificationError(source + ": the plant fit failed: " + stage2.message);
  }
  return report;
}

// Predictions at the solution: quality, the noise estimate and the continuity gaps. Returns s².
double PredictionQuality(const PlantLog& log, bool hub, const std::vector<Segment>& segs,
                         const std::array<double, kParams>& scale, const std::array<double, kParams>& theta,
                         const SegmentStates& x0, const double& weight, PlantFitSummary& out) {
  const auto& ym = log.omega_machine_rad_s;
  std::vector<double> pred_m, meas_m, pred_w, meas_w;
  double ssr = 0.0, max_gap = 0.0;
  std::size_t n_data = 0;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    SegmentCost cost(log, hub, segs[s], scale, &weight);
    std::vector<double> r(static_cast<std::size_t>(cost.num_residuals()));
    cost.Compute<double>(theta.data(), x0[s].data(), segs[s].has_next ? x0[s + 1].data() : nullptr, r.data());
    const int per = hub ? 2 : 1;
    for (int k = 0; k < segs[s].size; ++k) {
      const auto i = static_cast<std::size_t>(segs[s].begin) + static_cast<std::size_t>(k);
      const double rm = r[static_cast<std::size_t>(k) * static_cast<std::size_t>(per)];
      pred_m.push_back(ym[i] + rm);
      meas_m.push_back(ym[i]);
      ssr += rm * rm;
      if (hub) {
        const double rw = r[static_cast<std::size_t>(k) * static_cast<std::size_t>(per) + 1];
        pred_w.push_back(log.omega_hub_rad_s[i] + rw);
        meas_w.push_back(log.omega_hub_rad_s[i]);
        ssr += rw * rw;
      }
    }
    n_data += static_cast<std::size_t>(segs[s].size * per);
    if (segs[s].has_next) {
      for (int c = 0; c < kStates; ++c) {
        max_gap = std::max(max_gap, std::abs(r[r.size() - kStates + static_cast<std::size_t>(c)]) / weight);
      }
    }
  }
  // Degrees of freedom: 7 parameters and, with continuity, effectively one initial state.
  const double dof = static_cast<double>(n_data) - kParams - kStates;
  const double s2 = ssr / std::max(dof, 1.0);
  out.noise_estimate_rad_s = std::sqrt(s2);
  out.max_continuity_gap = out.noise_estimate_rad_s > 0.0 ? max_gap / out.noise_estimate_rad_s : 0.0;
  out.machine_speed = Quality(meas_m, pred_m);
  if (hub) out.hub_speed = Quality(meas_w, pred_w);
  return s2;
}

// Free run: one simulation over the whole log from the first segment's state.
double FreeRunRmse(const PlantLog& log, const bench::ThreeMassPlant<double>& plant,
                   const std::array<double, kStates>& x_start) {
  State<double> x;
  for (int i = 0; i < kStates; ++i) x[i] = x_start[static_cast<std::size_t>(i)];
  double sse = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double e = x[bench::kOmegaM] - log.omega_machine_rad_s[i];
    sse += e * e;
    x = Rk4(plant, x, Eigen::Vector3d(log.machine_moment_nm[i], log.side_moment_nm[i], 0.0), log.step_s);
  }
  return std::sqrt(sse / static_cast<double>(log.size()));
}

// Covariance of θ (sparse QR over the whole problem: marginal over the segment states), scaled
// by s², mapped to the parameters p = p0·exp(θ).
void ParameterCovariance(ceres::Problem& problem, const double* theta, double s2, const PlantFitOptions& options,
                         PlantFitSummary& out) {
  out.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  co.num_threads = options.num_threads;
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> pairs = {{theta, theta}};
  if (!covariance.Compute(pairs, &problem)) {
    out.conditioning = RankDeficient("ceres::Covariance, sparse QR");
    return;
  }
  Eigen::Matrix<double, kParams, kParams, Eigen::RowMajor> c_theta;
  covariance.GetCovarianceBlock(theta, theta, c_theta.data());
  c_theta *= s2;
  Eigen::Matrix<double, kParams, 1> p;
  for (int i = 0; i < kParams; ++i) p[i] = out.parameters[i].value;
  out.covariance = p.asDiagonal() * c_theta * p.asDiagonal();
  for (int i = 0; i < kParams; ++i) out.parameters[i].std_dev = std::sqrt(std::max(out.covariance(i, i), 0.0));
  out.conditioning = JudgeCovariance(c_theta, out.parameters, options.conditioning);
}

}  // namespace

std::vector<FittedParameter> PlantParameters(const ThreeMassPlant<double>& plant) {
  const auto v = PlantArray(plant);
  const char* names[kParams] = {"J_T", "J_W", "J_Pt2W", "K_S", "D_S", "K_Ax", "D_Ax"};
  const char* units[kParams] = {"kg·m²", "kg·m²", "kg·m²", "N·m/rad", "N·m·s/rad", "N·m/rad", "N·m·s/rad"};
  std::vector<FittedParameter> out;
  out.reserve(kParams);
  for (int i = 0; i < kParams; ++i)
    out.push_back({names[i], units[i], v[i], std::numeric_limits<double>::quiet_NaN(), v[i]});
  return out;
}

PlantFitSummary FitPlant(const PlantLog& log, const PlantFitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const bool hub = options.use_hub_speed && !log.omega_hub_rad_s.empty();
  CheckLog(log, options, hub);
  const auto scale = PlantArray(options.initial);
  for (double s : scale) {
    if (!(s > 0.0) || !std::isfinite(s)) throw IdentificationError("FitPlant: initial parameters must be positive");
  }
  const std::vector<Segment> segs = MakeSegments(log.size(), log.step_s, options.segment_s);
  std::array<double, kParams> theta{};  // p = p0·exp(θ): start at θ = 0
  SegmentStates x0 = InitialStates(log, segs, options, hub);

  double weight = std::min(options.continuity_weight_start, options.continuity_weight);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddParameterBlock(theta.data(), kParams);
  for (auto& x : x0) problem.AddParameterBlock(x.data(), kStates);
  for (std::size_t s = 0; s < segs.size(); ++s) {
    auto* cost = new SegmentCost(log, hub, segs[s], scale, &weight);
    std::vector<double*> blocks = {theta.data(), x0[s].data()};
    if (segs[s].has_next) blocks.push_back(x0[s + 1].data());
    problem.AddResidualBlock(cost, nullptr, blocks);
  }

  PlantFitSummary out;
  out.solver = SolveInStages(problem, theta.data(), options, weight, log.source);
  out.plant = PlantFromTheta(theta.data(), scale);
  out.segments = static_cast<int>(segs.size());
  out.parameters = PlantParameters(out.plant);
  for (int i = 0; i < kParams; ++i) out.parameters[i].initial = scale[i];
  const double s2 = PredictionQuality(log, hub, segs, scale, theta, x0, weight, out);
  out.free_run_rmse_rad_s = FreeRunRmse(log, out.plant, x0[0]);
  ParameterCovariance(problem, theta.data(), s2, options, out);
  out.solver.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace velbench::fit
