// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/loop_analysis.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "velbench/control/pole_placement.hpp"

namespace velbench::control {
namespace {

using cd = std::complex<double>;
constexpr cd kJ(0.0, 1.0);

// SISO state space with a direct term, for composing the closed loop.
using Siso = SisoStateSpace;

// second(first(u)).
Siso Series(const Siso& first, const Siso& second) {
  const Eigen::Index n1 = first.A.rows(), n2 = second.A.rows();
  Siso out;
  out.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  out.A.topLeftCorner(n1, n1) = first.A;
  out.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  out.A.bottomRightCorner(n2, n2) = second.A;
  out.B.resize(n1 + n2);
  out.B << first.B, second.B * first.D;
  out.C.resize(n1 + n2);
  out.C << second.D * first.C, second.C;
  out.D = second.D * first.D;
  return out;
}

Siso Gain(double k) { return {Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), Eigen::RowVectorXd(0), k}; }

// e^(-sT) as N cascaded (2,2) Pade sections of T/N each; in p = s*tau the section is
// (p^2 - 6p + 12)/(p^2 + 6p + 12) = 1 - 12p/(p^2 + 6p + 12).
Siso PadeDelay(double delay_s, double max_section_s) {
  if (delay_s <= 0.0) return Gain(1.0);
  const int sections = std::max(1, static_cast<int>(std::ceil(delay_s / max_section_s - 1e-9)));
  const double tau = delay_s / sections;
  Siso section;
  section.A.resize(2, 2);
  section.A << 0.0, 1.0 / tau, -12.0 / tau, -6.0 / tau;
  section.B.resize(2);
  section.B << 0.0, 1.0 / tau;
  section.C.resize(2);
  section.C << 0.0, -12.0;
  section.D = 1.0;
  Siso out = section;
  for (int i = 1; i < sections; ++i) out = Series(out, section);
  return out;
}

// --- The forms of the three speed controllers of ch. 4.3.2 (ch4a §5.2) ----------------------

// u = k_p e + k_i int(e), e = w_ref - y.
class PiForms final : public ControllerForms {
 public:
  Siso Feedback(const LoopController& c) const override {  // xi' = -y, u = ki xi - kp y
    Siso k;
    k.A = Eigen::MatrixXd::Zero(1, 1);
    k.B = Eigen::VectorXd::Constant(1, -1.0);
    k.C = Eigen::RowVectorXd::Constant(1, c.pi.ki);
    k.D = -c.pi.kp;
    return k;
  }
  std::optional<ObserverGains> Observer(const LoopController& /*c*/) const override { return std::nullopt; }
  cd FeedbackPart(const LoopController& c, const cd& s, const cd& /*observer_y*/) const override {
    return c.pi.kp + c.pi.ki / s;
  }
  cd LoopGain(const LoopController& c, const cd& s, const cd& g, const cd& /*observer_y*/,
              const cd& /*observer_u*/) const override {
    return g * (c.pi.kp + c.pi.ki / s);
  }
  cd Forward(const LoopController& c, const cd& s) const override { return c.pi.kp + c.pi.ki / s; }
  std::vector<NamedGain> Gains(const LoopController& c) const override {
    return {{"kp", Eigen::MatrixXd::Constant(1, 1, c.pi.kp)}, {"ki", Eigen::MatrixXd::Constant(1, 1, c.pi.ki)}};
  }
};

// u = -K x_hat + F w_ref.
class LqForms final : public ControllerForms {
 public:
  Siso Feedback(const LoopController& c) const override {
    const PlantModel& m = c.model;
    Siso k;
    k.A = m.A - c.lq.L * m.C - m.B1 * c.lq.K;
    k.B = c.lq.L;
    k.C = -c.lq.K;
    return k;
  }
  std::optional<ObserverGains> Observer(const LoopController& c) const override {
    return ObserverGains{c.lq.K, c.lq.L};
  }
  cd FeedbackPart(const LoopController& /*c*/, const cd& /*s*/, const cd& observer_y) const override {
    return observer_y;
  }
  cd LoopGain(const LoopController& /*c*/, const cd& /*s*/, const cd& g, const cd& observer_y,
              const cd& observer_u) const override {
    return observer_y * g + observer_u;
  }
  cd Forward(const LoopController& c, const cd& /*s*/) const override { return c.lq.F; }
  std::vector<NamedGain> Gains(const LoopController& c) const override {
    return {
        {"K", Eigen::MatrixXd(c.lq.K)}, {"L", Eigen::MatrixXd(c.lq.L)}, {"F", Eigen::MatrixXd::Constant(1, 1, c.lq.F)}};
  }
};

// u = -K_x x_hat - K_xi xi + F w_ref, xi' = y - w_ref.
class LqiForms final : public ControllerForms {
 public:
  Siso Feedback(const LoopController& c) const override {
    const PlantModel& m = c.model;
    Siso k;
    k.A = Eigen::MatrixXd::Zero(6, 6);
    k.A.topLeftCorner<5, 5>() = m.A - c.lqi.L * m.C - m.B1 * c.lqi.K_x;
    k.A.block<5, 1>(0, 5) = -m.B1 * c.lqi.K_xi;
    k.B.resize(6);
    k.B << c.lqi.L, 1.0;
    k.C.resize(6);
    k.C << -c.lqi.K_x, -c.lqi.K_xi;
    return k;
  }
  std::optional<ObserverGains> Observer(const LoopController& c) const override {
    return ObserverGains{c.lqi.K_x, c.lqi.L};
  }
  cd FeedbackPart(const LoopController& c, const cd& s, const cd& observer_y) const override {
    return observer_y + c.lqi.K_xi / s;
  }
  cd LoopGain(const LoopController& c, const cd& s, const cd& g, const cd& observer_y,
              const cd& observer_u) const override {
    return observer_y * g + observer_u + c.lqi.K_xi / s * g;
  }
  cd Forward(const LoopController& c, const cd& s) const override { return c.lqi.F + c.lqi.K_xi / s; }
  std::vector<NamedGain> Gains(const LoopController& c) const override {
    Eigen::MatrixXd k(1, 6);
    k << c.lqi.K_x, c.lqi.K_xi;
    return {{"K", k}, {"L", Eigen::MatrixXd(c.lqi.L)}, {"F", Eigen::MatrixXd::Constant(1, 1, c.lqi.F)}};
  }
};

const PiForms kPiForms;
const LqForms kLqForms;
const LqiForms kLqiForms;

const ControllerForms& FormsOf(const LoopController& c) {
  if (c.forms == nullptr)
    throw std::invalid_argument("loop analysis: a LoopController without forms (use its factory)");
  return *c.forms;
}

// Bisection on log(omega) for a sign change of f between a and b.
double Refine(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(a * b);
    const double fm = f(mid);
    if ((fm > 0) == (fa > 0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
  }
  return std::sqrt(a * b);
}

// Golden-section maximisation of g on [a, b] (log scale).
double Maximise(const std::function<double(double)>& g, double a, double b) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double la = std::log(a), lb = std::log(b);
  for (int i = 0; i < 80; ++i) {
    const double l1 = lb - r * (lb - la), l2 = la + r * (lb - la);
    if (g(std::exp(l1)) > g(std::exp(l2)))
      lb = l2;
    else
      la = l1;
  }
  return std::exp((la + lb) / 2.0);
}

}  // namespace

LoopController LoopController::Pi(const PiGains& g) {
  LoopController c;
  c.kind = AxleControllerKind::kPi;
  c.pi = g;
  c.forms = &kPiForms;
  return c;
}

LoopController LoopController::Lq(const LqDesign& d, const PlantModel& m) {
  LoopController c;
  c.kind = AxleControllerKind::kLq;
  c.lq = d;
  c.model = m;
  c.forms = &kLqForms;
  return c;
}

LoopController LoopController::Lqi(const LqiDesign& d, const PlantModel& m) {
  LoopController c;
  c.kind = AxleControllerKind::kLqi;
  c.lqi = d;
  c.model = m;
  c.forms = &kLqiForms;
  return c;
}

cd LoopFrequencyResponse::Residues::operator()(cd s) const {
  cd sum = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) sum += residues(i) / (s - poles(i));
  return sum;
}

LoopFrequencyResponse::Residues LoopFrequencyResponse::Decompose(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                                                 const Eigen::RowVectorXd& c) {
  Eigen::EigenSolver<Eigen::MatrixXd> eig(a);
  if (eig.info() != Eigen::Success) throw std::runtime_error("loop analysis: eigen-decomposition failed");
  const Eigen::MatrixXcd v = eig.eigenvectors();
  const Eigen::VectorXcd vinv_b = v.fullPivLu().solve(b.cast<cd>());
  const Eigen::RowVectorXcd c_v = c.cast<cd>() * v;
  Residues r;
  r.poles = eig.eigenvalues();
  r.residues = (c_v.transpose().array() * vinv_b.array()).matrix();
  return r;
}

LoopFrequencyResponse::LoopFrequencyResponse(const PlantModel& plant, const LoopController& controller,
                                             const LoopDelays& delays)
    : controller_(controller), delays_(delays) {
  plant_ = Decompose(plant.A, plant.B1, plant.C);
  const PlantModel& model = controller.model;  // the observer's model
  if (const std::optional<ObserverGains> o = FormsOf(controller).Observer(controller)) {
    const Matrix5d a_obs = model.A - o->L * model.C;
    observer_y_ = Decompose(a_obs, o->L, o->K);
    observer_u_ = Decompose(a_obs, model.B1, o->K);
    open_observer_y_ = Decompose(model.A, o->L, o->K);
  }
}

cd LoopFrequencyResponse::Plant(double omega) const { return plant_(kJ * omega); }

cd LoopFrequencyResponse::Actuator(double omega) const {
  if (delays_.ideal) return 1.0;
  const cd s = kJ * omega;
  return delays_.alpha_t_rad_s / (s + delays_.alpha_t_rad_s) * std::exp(-s * delays_.T_d_s);
}

cd LoopFrequencyResponse::FeedbackPart(double omega) const {
  const cd s = kJ * omega;
  return controller_.forms->FeedbackPart(controller_, s, observer_y_(s));
}

cd LoopFrequencyResponse::LoopGain(double omega) const {
  const cd s = kJ * omega;
  const cd measurement = delays_.ideal ? cd(1.0) : std::exp(-s * delays_.T_m_s);
  const cd g = Plant(omega) * Actuator(omega) * measurement;
  return controller_.forms->LoopGain(controller_, s, g, observer_y_(s), observer_u_(s));
}

cd LoopFrequencyResponse::ReferenceToSpeed(double omega) const {
  const cd s = kJ * omega;
  const cd forward = controller_.forms->Forward(controller_, s);
  return Plant(omega) * Actuator(omega) * forward / (1.0 + LoopGain(omega));
}

cd LoopFrequencyResponse::NoiseToMomentPrinted(double omega) const {
  const cd s = kJ * omega;
  return -Actuator(omega) * controller_.forms->FeedbackPart(controller_, s, open_observer_y_(s));
}

cd LoopFrequencyResponse::NoiseToMoment(double omega) const {
  return -Actuator(omega) * FeedbackPart(omega) / (1.0 + LoopGain(omega));
}

FrequencyReport AnalyzeFrequency(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays,
                                 const FrequencyOptions& options) {
  if (!(options.omega_min_rad_s > 0.0) || !(options.omega_max_rad_s > options.omega_min_rad_s) || options.points < 10) {
    throw std::invalid_argument("AnalyzeFrequency: bad frequency grid");
  }
  const LoopFrequencyResponse f(plant, controller, delays);
  FrequencyReport r;
  const double l0 = std::log(options.omega_min_rad_s);
  const double dl = (std::log(options.omega_max_rad_s) - l0) / (options.points - 1);
  auto omega_at = [&](int i) { return std::exp(l0 + dl * i); };
  auto mag_minus_one = [&](double w) { return std::abs(f.LoopGain(w)) - 1.0; };
  auto imag_h = [&](double w) { return f.LoopGain(w).imag(); };
  auto abs_s = [&](double w) { return std::abs(f.Sensitivity(w)); };
  auto abs_t = [&](double w) { return std::abs(f.ReferenceToSpeed(w)); };
  auto abs_n = [&](double w) { return std::abs(f.NoiseToMoment(w)); };

  cd h_prev = f.LoopGain(omega_at(0));
  int ms_i = 0, t_i = 0, n_i = 0;
  double ms = abs_s(omega_at(0)), tp = abs_t(omega_at(0)), np = abs_n(omega_at(0));
  bool bandwidth_found = false;
  double t_prev = tp;
  const double t_dc = std::abs(f.ReferenceToSpeed(options.omega_min_rad_s));
  for (int i = 1; i < options.points; ++i) {
    const double w = omega_at(i);
    const cd h = f.LoopGain(w);
    if ((std::abs(h) > 1.0) != (std::abs(h_prev) > 1.0)) {
      const double wc = Refine(mag_minus_one, omega_at(i - 1), w);
      // Phase margin as the angular distance of H(j w_c) from -1: 180 - |arg H| (a crossover
      // with phase lead counts by its distance too, as in ch4a §7.2's table).
      r.gain_crossovers.push_back({wc, 180.0 - std::abs(std::arg(f.LoopGain(wc))) * 180.0 / std::numbers::pi});
    }
    if ((h.imag() > 0.0) != (h_prev.imag() > 0.0) && (h.real() < 0.0 || h_prev.real() < 0.0)) {
      const double wp = Refine(imag_h, omega_at(i - 1), w);
      const cd hp = f.LoopGain(wp);
      if (hp.real() < 0.0) r.phase_crossovers.push_back({wp, -20.0 * std::log10(std::abs(hp))});
    }
    const double s_abs = 1.0 / std::abs(1.0 + h);
    if (s_abs > ms) {
      ms = s_abs;
      ms_i = i;
    }
    const double t_abs = abs_t(w);
    if (t_abs > tp) {
      tp = t_abs;
      t_i = i;
    }
    if (!bandwidth_found && t_abs < t_dc / std::sqrt(2.0) && t_prev >= t_dc / std::sqrt(2.0)) {
      r.bandwidth_rad_s = Refine([&](double x) { return abs_t(x) - t_dc / std::sqrt(2.0); }, omega_at(i - 1), w);
      bandwidth_found = true;
    }
    t_prev = t_abs;
    const double n_abs = abs_n(w);
    if (n_abs > np) {
      np = n_abs;
      n_i = i;
    }
    h_prev = h;
  }
  auto peak = [&](const std::function<double(double)>& g, int i, double* value, double* where) {
    const double lo = omega_at(std::max(0, i - 1)), hi = omega_at(std::min(options.points - 1, i + 1));
    *where = Maximise(g, lo, hi);
    *value = g(*where);
  };
  peak(abs_s, ms_i, &r.Ms, &r.Ms_omega_rad_s);
  peak(abs_t, t_i, &r.T_peak, &r.T_peak_omega_rad_s);
  peak(abs_n, n_i, &r.noise_cl_peak, &r.noise_cl_peak_omega_rad_s);
  for (const auto& c : r.gain_crossovers) {
    if (c.margin < r.phase_margin_deg) {
      r.phase_margin_deg = c.margin;
      r.phase_margin_omega_rad_s = c.omega_rad_s;
    }
  }
  for (const auto& c : r.phase_crossovers) {
    if (c.margin < r.gain_margin_db) {
      r.gain_margin_db = c.margin;
      r.gain_margin_omega_rad_s = c.omega_rad_s;
    }
  }
  r.noise_gain_at_1e5 = std::abs(f.NoiseToMomentPrinted(1e5));
  return r;
}

Eigen::MatrixXd ClosedLoopMatrix(const PlantModel& plant_model, const LoopController& controller,
                                 const LoopDelays& delays, double pade_section_s) {
  Siso plant{plant_model.A, plant_model.B1, plant_model.C, 0.0};
  Siso path = plant;
  if (!delays.ideal) {
    Siso lag{Eigen::MatrixXd::Constant(1, 1, -delays.alpha_t_rad_s), Eigen::VectorXd::Constant(1, delays.alpha_t_rad_s),
             Eigen::RowVectorXd::Ones(1), 0.0};
    path = Series(Series(Series(PadeDelay(delays.T_d_s, pade_section_s), lag), plant),
                  PadeDelay(delays.T_m_s, pade_section_s));
  }
  const Siso k = FormsOf(controller).Feedback(controller);
  // x_g' = A_g x_g + B_g u, y = C_g x_g (D_g = 0: the plant is strictly proper);
  // u = C_k x_k + D_k y, x_k' = A_k x_k + B_k y.
  const Eigen::Index ng = path.A.rows(), nk = k.A.rows();
  Eigen::MatrixXd a(ng + nk, ng + nk);
  a.topLeftCorner(ng, ng) = path.A + path.B * k.D * path.C;
  a.topRightCorner(ng, nk) = path.B * k.C;
  a.bottomLeftCorner(nk, ng) = k.B * path.C;
  a.bottomRightCorner(nk, nk) = k.A;
  return a;
}

Eigen::VectorXcd DelayFreeClosedLoopPoles(const PlantModel& plant, const LoopController& controller) {
  return SortedEigenvalues(ClosedLoopMatrix(plant, controller, LoopDelays::Ideal()));
}

double ClosedLoopSpectralAbscissa(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays) {
  Eigen::EigenSolver<Eigen::MatrixXd> eig(ClosedLoopMatrix(plant, controller, delays), false);
  return eig.eigenvalues().real().maxCoeff();
}

double MaxStableMeasurementDelay(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays,
                                 double limit_s) {
  auto stable = [&](double tm) {
    LoopDelays d = delays;
    d.ideal = false;
    d.T_m_s = tm;
    return ClosedLoopSpectralAbscissa(plant, controller, d) < 0.0;
  };
  if (!stable(0.0)) return 0.0;
  double lo = 0.0;
  for (double tm = 0.1e-3; tm <= limit_s + 1e-12; tm += 0.1e-3) {
    if (!stable(tm)) {
      double hi = tm;
      while (hi - lo > 1e-6) {
        const double mid = 0.5 * (lo + hi);
        (stable(mid) ? lo : hi) = mid;
      }
      return lo;
    }
    lo = tm;
  }
  return limit_s;
}

}  // namespace velbench::control
