// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx/narx_training.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <ceres/ceres.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "velbench/core/random.hpp"
#include "velbench/narx/narx_evaluator.hpp"

namespace velbench::narx {

// --- Metrics (eq. 5.6, spec §6.7) -----------------------------------------------------------------

namespace {
void RequireSameSize(const std::vector<double>& y, const std::vector<double>& yhat) {
  if (y.size() != yhat.size() || y.empty())
    throw std::invalid_argument("metrics: signals must have the same, non-zero length");
}
double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
}  // namespace

double FitPercent(const std::vector<double>& y, const std::vector<double>& yhat) {
  RequireSameSize(y, yhat);
  const double m = Mean(y);
  double err = 0.0, dev = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    err += (y[k] - yhat[k]) * (y[k] - yhat[k]);
    dev += (y[k] - m) * (y[k] - m);
  }
  if (dev == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (1.0 - std::sqrt(err) / std::sqrt(dev));
}

double Pearson(const std::vector<double>& y, const std::vector<double>& yhat) {
  RequireSameSize(y, yhat);
  const double my = Mean(y), mh = Mean(yhat);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    sxy += (y[k] - my) * (yhat[k] - mh);
    sxx += (y[k] - my) * (y[k] - my);
    syy += (yhat[k] - mh) * (yhat[k] - mh);
  }
  if (sxx == 0.0 || syy == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

double Rmse(const std::vector<double>& y, const std::vector<double>& yhat) {
  RequireSameSize(y, yhat);
  double s = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) s += (y[k] - yhat[k]) * (y[k] - yhat[k]);
  return std::sqrt(s / static_cast<double>(y.size()));
}

NarxMetrics Metrics(const std::vector<double>& y, const std::vector<double>& yhat) {
  return {FitPercent(y, yhat), Pearson(y, yhat), Rmse(y, yhat)};
}

void CheckSamplePeriod(const NarxModel& model, const NarxData& data, const std::string& data_file) {
  if (std::abs(data.sample_period_s - model.sample_period_s) > 1e-6 * model.sample_period_s)
    throw NarxDataError(data_file, 0,
                        "sample period " + std::to_string(data.sample_period_s) + " s differs from the model's " +
                            std::to_string(model.sample_period_s) + " s (the model must run at its own rate)");
}

std::vector<double> SimulateFreeRun(const NarxModel& model, const NarxData& data) {
  NarxEvaluator ev(model);
  ev.Reset(data.me_nm.empty() ? 0.0 : data.me_nm[0]);
  std::vector<double> out(data.size());
  for (std::size_t k = 0; k < data.size(); ++k)
    out[k] = ev.Step(data.vx_m_s[k], data.pedal_pct[k], data.omega_rad_s[k]);
  return out;
}

std::vector<double> SimulateOneStep(const NarxModel& model, const NarxData& data) {
  NarxEvaluator ev(model);
  ev.Reset(data.me_nm.empty() ? 0.0 : data.me_nm[0]);
  std::vector<double> out(data.size());
  for (std::size_t k = 0; k < data.size(); ++k)
    out[k] = ev.Step(data.vx_m_s[k], data.pedal_pct[k], data.omega_rad_s[k], data.me_nm[k == 0 ? 0 : k - 1]);
  return out;
}

NarxMetrics EvaluateFreeRun(const NarxModel& model, const NarxData& data) {
  return Metrics(data.me_nm, SimulateFreeRun(model, data));
}
NarxMetrics EvaluateOneStep(const NarxModel& model, const NarxData& data) {
  return Metrics(data.me_nm, SimulateOneStep(model, data));
}

Regressors DataRegressors(const NarxData& d, std::size_t t) {
  Regressors r;
  for (int k = 0; k < kInputLags; ++k) {
    const std::size_t s = t >= static_cast<std::size_t>(k) ? t - k : 0;  // first-sample hold
    r[VxIndex(k)] = d.vx_m_s[s];
    r[PedalIndex(k)] = d.pedal_pct[s];
    r[OmegaIndex(k)] = d.omega_rad_s[s];
  }
  for (int k = 1; k <= kOutputLags; ++k) r[MomentIndex(k)] = d.me_nm[t >= static_cast<std::size_t>(k) ? t - k : 0];
  return r;
}

// --- Training ----------------------------------------------------------------------------------

namespace {

// Parameter vector: [y0, L(19), then per unit i: c_i, d_i, s_i(19)].
constexpr int kUnitStride = 2 + kRegressors;
int ParameterCount(int units) { return 1 + kRegressors + units * kUnitStride; }

std::vector<double> Pack(const NarxModel& m) {
  std::vector<double> p(ParameterCount(m.units()));
  p[0] = m.y0;
  for (int j = 0; j < kRegressors; ++j) p[1 + j] = m.linear[j];
  for (int i = 0; i < m.units(); ++i) {
    double* u = &p[1 + kRegressors + i * kUnitStride];
    u[0] = m.translation[i];
    u[1] = m.output_weight[i];
    for (int j = 0; j < kRegressors; ++j) u[2 + j] = m.dilation[i][j];
  }
  return p;
}

void Unpack(const double* p, NarxModel& m) {
  m.y0 = p[0];
  for (int j = 0; j < kRegressors; ++j) m.linear[j] = p[1 + j];
  for (int i = 0; i < m.units(); ++i) {
    const double* u = &p[1 + kRegressors + i * kUnitStride];
    m.translation[i] = u[0];
    m.output_weight[i] = u[1];
    for (int j = 0; j < kRegressors; ++j) m.dilation[i][j] = u[2 + j];
  }
}

// The training data, normalised once: input regressors of every sample and the normalised moment.
struct Normalised {
  int units = 0;
  double y_mean = 0.0, y_scale = 1.0;  // output scaling of the residuals only
  std::vector<double> inputs;          // 15 per sample: z of Vx, SD, w lags
  std::vector<double> me;              // raw M_e
  Regressors mean{}, inv_scale{};
  std::size_t size() const { return me.size(); }
  double MomentZ(double me_raw, int lag) const {
    return (me_raw - mean[MomentIndex(lag)]) * inv_scale[MomentIndex(lag)];
  }
};

constexpr int kInputRegressors = 3 * kInputLags;

// g(z; p) and, when `grad` is set, dg/dp (ParameterCount) and dg/dz of the 4 moment lags.
double Evaluate(const double* p, int units, const Regressors& z, double* grad, double* dz_moment) {
  double y = p[0];
  for (int j = 0; j < kRegressors; ++j) y += p[1 + j] * z[j];
  if (grad) {
    grad[0] = 1.0;
    for (int j = 0; j < kRegressors; ++j) grad[1 + j] = z[j];
  }
  if (dz_moment)
    for (int k = 0; k < kOutputLags; ++k) dz_moment[k] = p[1 + MomentIndex(k + 1)];
  for (int i = 0; i < units; ++i) {
    const double* u = p + 1 + kRegressors + i * kUnitStride;
    double a = u[0];
    for (int j = 0; j < kRegressors; ++j) a += u[2 + j] * z[j];
    const double f = Logistic(a);
    y += u[1] * f;
    if (grad || dz_moment) {
      const double df = u[1] * f * (1.0 - f);
      if (grad) {
        double* g = grad + 1 + kRegressors + i * kUnitStride;
        g[0] = df;
        g[1] = f;
        for (int j = 0; j < kRegressors; ++j) g[2 + j] = df * z[j];
      }
      if (dz_moment)
        for (int k = 0; k < kOutputLags; ++k) dz_moment[k] += df * u[2 + MomentIndex(k + 1)];
    }
  }
  return y;
}

void FillInputs(const Normalised& n, std::size_t t, Regressors& z) {
  const double* in = &n.inputs[t * kInputRegressors];
  for (int j = 0; j < kInputRegressors; ++j) z[j] = in[j];
}

// One-step prediction error over a list of samples (M_e lags from the data).
class OneStepCost final : public ceres::CostFunction {
 public:
  OneStepCost(const Normalised& n, std::vector<std::size_t> samples) : n_(n), samples_(std::move(samples)) {
    set_num_residuals(static_cast<int>(samples_.size()));
    mutable_parameter_block_sizes()->push_back(ParameterCount(n.units));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* p = parameters[0];
    const int np = ParameterCount(n_.units);
    const double inv_y = 1.0 / n_.y_scale;
    Regressors z;
    for (std::size_t r = 0; r < samples_.size(); ++r) {
      const std::size_t t = samples_[r];
      FillInputs(n_, t, z);
      for (int k = 1; k <= kOutputLags; ++k) z[MomentIndex(k)] = n_.MomentZ(n_.me[t - k], k);
      double* g = jacobians && jacobians[0] ? jacobians[0] + r * np : nullptr;
      const double y = narx::Evaluate(p, n_.units, z, g, nullptr);
      residuals[r] = (y - n_.me[t]) * inv_y;
      if (!std::isfinite(residuals[r])) return false;
      if (g)
        for (int c = 0; c < np; ++c) g[c] *= inv_y;
    }
    return true;
  }

 private:
  const Normalised& n_;
  std::vector<std::size_t> samples_;
};

// Free-run (simulation) error over one window that starts from the measured M_e history; the
// Jacobian follows the recursion exactly: dy(t)/dp = dg/dp + sum_k dg/dMe(t-k) * dy(t-k)/dp.
// The recursion (and its sensitivities) runs over every sample, but only every `stride`-th sample
// (always including the window's last, where the drift is largest) is a residual: the cost of LM
// is in J'J, which grows with the rows, so this covers the whole record at a bounded cost.
class FreeRunWindowCost final : public ceres::CostFunction {
 public:
  FreeRunWindowCost(const Normalised& n, std::size_t start, int length, int stride)
      : n_(n), start_(start), length_(length), stride_(stride) {
    set_num_residuals((length + stride - 1) / stride);
    mutable_parameter_block_sizes()->push_back(ParameterCount(n.units));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* p = parameters[0];
    const int np = ParameterCount(n_.units);
    const double inv_y = 1.0 / n_.y_scale;
    double* jac = jacobians && jacobians[0] ? jacobians[0] : nullptr;
    std::vector<double> yhat(length_);
    // Sensitivities dyhat/dp of the last kOutputLags + 1 samples (ring).
    std::vector<double> sens(jac ? static_cast<std::size_t>(kOutputLags + 1) * np : 0);
    Regressors z;
    double dz[kOutputLags];
    const int phase = (length_ - 1) % stride_;
    for (int r = 0; r < length_; ++r) {
      const std::size_t t = start_ + r;
      FillInputs(n_, t, z);
      for (int k = 1; k <= kOutputLags; ++k) {
        const double me = r - k >= 0 ? yhat[r - k] : n_.me[t - k];
        z[MomentIndex(k)] = n_.MomentZ(me, k);
      }
      double* g = jac ? &sens[static_cast<std::size_t>(r % (kOutputLags + 1)) * np] : nullptr;
      yhat[r] = narx::Evaluate(p, n_.units, z, g, jac ? dz : nullptr);
      if (!std::isfinite(yhat[r])) return false;
      if (g) {
        for (int k = 1; k <= kOutputLags && r - k >= 0; ++k) {
          const double w = dz[k - 1] * n_.inv_scale[MomentIndex(k)];
          const double* prev = &sens[static_cast<std::size_t>((r - k) % (kOutputLags + 1)) * np];
          for (int c = 0; c < np; ++c) g[c] += w * prev[c];
        }
      }
      if (r % stride_ == phase) {
        const int row = r / stride_;
        residuals[row] = (yhat[r] - n_.me[t]) * inv_y;
        if (g) {
          double* out = jac + static_cast<std::size_t>(row) * np;
          for (int c = 0; c < np; ++c) {
            out[c] = g[c] * inv_y;
            if (!std::isfinite(out[c])) return false;
          }
        }
      }
    }
    return true;
  }

 private:
  const Normalised& n_;
  std::size_t start_;
  int length_, stride_;
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Per-signal mean and std: the lags of one signal share them (so every M_e lag is normalised the
// same way, which the free-run recursion relies on).
void SetNormalisation(const NarxData& d, NarxModel& m) {
  auto stats = [](const std::vector<double>& v, double& mean, double& scale) {
    double s = 0.0;
    for (double x : v) s += x;
    mean = s / static_cast<double>(v.size());
    double q = 0.0;
    for (double x : v) q += (x - mean) * (x - mean);
    scale = std::sqrt(q / static_cast<double>(v.size()));
    if (!(scale > 1e-9)) scale = 1.0;  // a constant signal: centre only
  };
  double mu, sigma;
  const std::vector<double>* signals[3] = {&d.vx_m_s, &d.pedal_pct, &d.omega_rad_s};
  for (int s = 0; s < 3; ++s) {
    stats(*signals[s], mu, sigma);
    for (int k = 0; k < kInputLags; ++k) {
      m.mean[s * kInputLags + k] = mu;
      m.scale[s * kInputLags + k] = sigma;
    }
  }
  stats(d.me_nm, mu, sigma);
  for (int k = 1; k <= kOutputLags; ++k) {
    m.mean[MomentIndex(k)] = mu;
    m.scale[MomentIndex(k)] = sigma;
  }
}

Normalised Normalise(const NarxData& d, const NarxModel& m) {
  Normalised n;
  n.units = m.units();
  for (int j = 0; j < kRegressors; ++j) {
    n.mean[j] = m.mean[j];
    n.inv_scale[j] = 1.0 / m.scale[j];
  }
  n.y_mean = m.mean[MomentIndex(1)];
  n.y_scale = m.scale[MomentIndex(1)];
  n.me = d.me_nm;
  n.inputs.resize(d.size() * kInputRegressors);
  for (std::size_t t = 0; t < d.size(); ++t) {
    const Regressors r = DataRegressors(d, t);
    for (int j = 0; j < kInputRegressors; ++j) n.inputs[t * kInputRegressors + j] = (r[j] - n.mean[j]) * n.inv_scale[j];
  }
  return n;
}

NarxStageSummary Solve(ceres::Problem& problem, int iterations, const NarxTrainingOptions& o) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // One dense parameter block: the normal equations (J'J is 230 x 230) are the cheap way; J is
  // well conditioned enough after the normalisation.
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = iterations;
  so.num_threads = o.num_threads;
  so.function_tolerance = 1e-9;
  so.parameter_tolerance = 1e-10;
  so.minimizer_progress_to_stdout = o.verbose;
  so.logging_type = o.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  ceres::Solver::Summary s;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(so, &problem, &s);
  NarxStageSummary out;
  out.seconds = Seconds(t0);
  out.iterations = static_cast<int>(s.iterations.size()) - 1;
  out.initial_cost = s.initial_cost;
  out.final_cost = s.final_cost;
  out.termination = s.message;
  return out;
}

}  // namespace

NarxModel FitLinearArx(const NarxData& train) {
  ValidateNarxData(train, train.name.empty() ? "training data" : train.name);
  NarxModel m = NarxModel::Zero(0);
  m.sample_period_s = train.sample_period_s;
  SetNormalisation(train, m);
  // Least squares on the one-step regressors of samples 4.. (full history from the data).
  const std::size_t first = kOutputLags, rows = train.size() - first;
  Eigen::MatrixXd a(rows, 1 + kRegressors);
  Eigen::VectorXd b(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const Regressors x = DataRegressors(train, first + r);
    a(r, 0) = 1.0;
    for (int j = 0; j < kRegressors; ++j) a(r, 1 + j) = (x[j] - m.mean[j]) * (1.0 / m.scale[j]);
    b(r) = train.me_nm[first + r];
  }
  // Column-pivoting QR: the lags of one signal are nearly collinear at 100 Hz.
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  m.y0 = x(0);
  for (int j = 0; j < kRegressors; ++j) m.linear[j] = x(1 + j);
  m.description = "linear ARX, least squares";
  return m;
}

namespace {

// Stage 2's start: the ARX plus small random sigmoid units.
NarxModel StartingNarx(const NarxModel& linear, const NarxTrainingOptions& o) {
  NarxModel m = NarxModel::Zero(o.units);
  m.sample_period_s = linear.sample_period_s;
  m.mean = linear.mean;
  m.scale = linear.scale;
  m.y0 = linear.y0;
  m.linear = linear.linear;
  core::Random rng(o.seed);
  const double a = o.initial_weight_scale;
  const double y_scale = m.scale[MomentIndex(1)];
  for (int i = 0; i < o.units; ++i) {
    // s_i'z has a spread of about a (z has unit variance): the units start in their active range;
    // d_i is small, so the starting model is the ARX model. The M_e-lag entries start at zero
    // (see the one-step stage).
    for (int j = 0; j < kInputRegressors; ++j)
      m.dilation[i][j] = rng.Uniform(-a, a) * std::sqrt(3.0 / kInputRegressors);
    m.translation[i] = rng.Uniform(-a, a);
    m.output_weight[i] = rng.Uniform(-0.01, 0.01) * y_scale;
  }
  return m;
}

// Stage 2: one-step prediction error over (a stride of) the samples, in chunks of residuals.
void TrainOneStep(const NarxData& train, const Normalised& n, const NarxTrainingOptions& o, std::vector<double>& p,
                  NarxTrainingSummary& s) {
  ceres::Problem problem;
  const std::size_t usable = train.size() - kOutputLags;
  const std::size_t stride =
      std::max<std::size_t>(1, (usable + o.max_one_step_samples - 1) / std::max(1, o.max_one_step_samples));
  std::vector<std::size_t> chunk;
  for (std::size_t t = kOutputLags; t < train.size(); t += stride) {
    chunk.push_back(t);
    ++s.one_step_rows;
    if (static_cast<int>(chunk.size()) == o.chunk_samples) {
      problem.AddResidualBlock(new OneStepCost(n, std::move(chunk)), nullptr, p.data());
      chunk.clear();
    }
  }
  if (!chunk.empty()) problem.AddResidualBlock(new OneStepCost(n, std::move(chunk)), nullptr, p.data());
  // In this stage the units see the 15 input regressors only; M_e(t-1..t-4) enter linearly.
  // Why: at 100 Hz the one-step optimum uses the nonlinear M_e feedback to extrapolate the last
  // samples, and that model diverges in free run (seen on the synthetic data: window cost
  // 1e15 at the start of the free-run stage). With linear feedback the recursion's stability is
  // that of the AR part, and the free-run stage below then frees the feedback dilations.
  std::vector<int> held;
  for (int i = 0; i < o.units; ++i)
    for (int k = 1; k <= kOutputLags; ++k) held.push_back(1 + kRegressors + i * kUnitStride + 2 + MomentIndex(k));
  problem.SetManifold(p.data(), new ceres::SubsetManifold(static_cast<int>(p.size()), held));
  s.one_step = Solve(problem, o.one_step_iterations, o);
}

// Stage 3: free-run refinement over windows from the measured history.
void TrainFreeRun(const NarxData& train, const Normalised& n, const NarxTrainingOptions& o, NarxModel& m,
                  std::vector<double>& p, NarxTrainingSummary& s) {
  const int length = std::max(1, static_cast<int>(std::lround(o.window_s / m.sample_period_s)));
  const std::size_t usable = train.size() - kOutputLags;
  if (usable < static_cast<std::size_t>(length)) return;
  // Windows tile the whole record; the residual stride keeps the rows <= max_free_run_rows.
  const std::size_t count = usable / length;
  const std::size_t max_rows = static_cast<std::size_t>(std::max(1, o.max_free_run_rows));
  const int stride = static_cast<int>(std::max<std::size_t>(1, (count * length + max_rows - 1) / max_rows));
  ceres::Problem problem;
  for (std::size_t w = 0; w < count; ++w) {
    problem.AddResidualBlock(new FreeRunWindowCost(n, kOutputLags + w * length, length, stride), nullptr, p.data());
    ++s.windows;
  }
  s.free_run_stride = stride;
  const std::vector<double> before = p;
  Unpack(p.data(), m);
  const double fit_before = EvaluateFreeRun(m, train).fit_pct;
  s.free_run = Solve(problem, o.free_run_iterations, o);
  Unpack(p.data(), m);
  const double fit_after = EvaluateFreeRun(m, train).fit_pct;
  // Windows are a proxy for the whole record: keep the stage only if the full free run agrees.
  if (!(fit_after >= fit_before) && std::isfinite(fit_before)) {
    p = before;
    s.free_run.termination += " [rejected: full-record free-run fit fell from " + std::to_string(fit_before) + " to " +
                              std::to_string(fit_after) + "]";
  }
}

}  // namespace

NarxModel TrainNarx(const NarxData& train, const NarxTrainingOptions& o, NarxTrainingSummary* summary) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.units < 0) throw std::invalid_argument("units must be >= 0");
  NarxTrainingSummary s;
  s.samples = static_cast<int>(train.size());

  // 1. Linear ARX.
  s.linear = FitLinearArx(train);
  s.linear_one_step_fit_pct = EvaluateOneStep(s.linear, train).fit_pct;
  s.linear_free_run_fit_pct = EvaluateFreeRun(s.linear, train).fit_pct;

  // 2. NARX from the ARX plus small random sigmoid units, one-step stage.
  NarxModel m = StartingNarx(s.linear, o);
  const Normalised n = Normalise(train, m);
  std::vector<double> p = Pack(m);
  if (o.units > 0 && o.one_step_iterations > 0) TrainOneStep(train, n, o, p, s);

  // 3. Free-run refinement over windows from the measured history.
  if (o.free_run_iterations > 0) TrainFreeRun(train, n, o, m, p, s);
  Unpack(p.data(), m);
  char desc[256];
  std::snprintf(
      desc, sizeof desc,
      "NARX %d units; trained by velbench (LM one-step %d it, free-run %d windows x %g s, %d it) on %d samples",
      o.units, s.one_step.iterations, s.windows, o.window_s, s.free_run.iterations, s.samples);
  m.description = desc;
  m.Validate();
  s.one_step_fit_pct = EvaluateOneStep(m, train).fit_pct;
  s.free_run_fit_pct = EvaluateFreeRun(m, train).fit_pct;
  s.seconds = Seconds(t_start);
  if (summary) *summary = std::move(s);
  return m;
}

std::string NarxTrainingSummary::Report() const {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "  linear ARX (19 regressors)  fit %.2f %% free run, %.2f %% one step\n"
                "  NARX one-step stage         %d iterations, %d rows, cost %.4g -> %.4g, %.1f s (%s)\n"
                "  NARX free-run stage         %d iterations, %d windows (every %d. sample a residual), cost %.4g -> "
                "%.4g, %.1f s (%s)\n"
                "  NARX on training data       fit %.2f %% free run, %.2f %% one step\n"
                "  training time               %.1f s for %d samples\n",
                linear_free_run_fit_pct, linear_one_step_fit_pct, one_step.iterations, one_step_rows,
                one_step.initial_cost, one_step.final_cost, one_step.seconds, one_step.termination.c_str(),
                free_run.iterations, windows, free_run_stride, free_run.initial_cost, free_run.final_cost,
                free_run.seconds, free_run.termination.c_str(), free_run_fit_pct, one_step_fit_pct, seconds, samples);
  return buf;
}

}  // namespace velbench::narx
