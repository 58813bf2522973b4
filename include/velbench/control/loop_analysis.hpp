// SPDX-License-Identifier: Apache-2.0
#pragma once
// Frequency and stability analysis of the speed loops of ch. 4.3.3 (eq. 4.17, 4.23-4.29).
//
// The loop is broken at the controller output u (the moment reference), as in ch4a §5.2:
//   H_PI  = G (k_p + k_i/s)
//   H_LQ  = K (sI - A + LC)^-1 [L G + B1]
//   H_LQI = K_x (sI - A + LC)^-1 [L G + B1] + (K_xi/s) G
// with G = P(s) * alpha_t/(s + alpha_t) * e^(-s T_d) * e^(-s T_m), the dead times exact.
// Stability with delays (and the largest stable T_m) comes from the eigenvalues of the closed
// loop with each dead time replaced by a cascade of (2,2) Pade sections no longer than
// `pade_section_s` (0.25 ms: phase error below 1e-4 rad up to 2000 rad/s), cross-checked in the
// tests against the Nyquist margins.
//
// Each controller structure brings its terms of these forms as a `ControllerForms` (PI, LQ and LQI
// are in loop_analysis.cpp); the analysis itself is written once, for any of them.
//
// Usage:
//   LoopController pi = LoopController::Pi(PiGains{});
//   FrequencyReport r = AnalyzeFrequency(plant, pi, LoopDelays{});   // r.Ms, r.gain_margin_db ...
//   double tm_max = MaxStableMeasurementDelay(plant, pi, LoopDelays{});
// `plant` is always the true plant; the controller carries its own design model.

#include <Eigen/Core>
#include <complex>
#include <limits>
#include <optional>
#include <vector>

#include "velbench/control/controller_kind.hpp"
#include "velbench/control/design.hpp"
#include "velbench/control/speed_controllers.hpp"

namespace velbench::control {

struct LoopDelays {
  double alpha_t_rad_s = 1800.0;
  double T_d_s = 0.2e-3;
  double T_m_s = 0.7e-3;
  bool ideal = false;  ///< G_Delta = 1: no lag, no dead time (the "ideal" rows of ch4a §7.2)
  static LoopDelays Ideal() { return {1800.0, 0.0, 0.0, true}; }
};

struct LoopController;

/// A single-input single-output state space (x' = A x + B v, w = C x + D v).
struct SisoStateSpace {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
};

/// The observer inside a controller: u gets -K x_hat, x_hat' = A x_hat + B1 u + L (y - C x_hat).
struct ObserverGains {
  RowVector5d K;
  Vector5d L;
};

/// One gain as `velbench analyze --json` prints it: a 1x1 value is a number, others a list.
struct NamedGain {
  const char* name;
  Eigen::MatrixXd value;
};

/// The terms one controller structure contributes to the loop forms above, at s = j omega. The
/// observer transfer functions come in evaluated (0 without an observer):
///   observer_y = K (sI - A + LC)^-1 L,  observer_u = K (sI - A + LC)^-1 B1   (on c.model).
class ControllerForms {
 public:
  using Complex = std::complex<double>;
  virtual ~ControllerForms() = default;
  /// The controller from y to u (reference zero), closed around its own observer.
  virtual SisoStateSpace Feedback(const LoopController& c) const = 0;
  /// The observer whose transfer functions the terms below use; nullopt: none (PI).
  virtual std::optional<ObserverGains> Observer(const LoopController& c) const = 0;
  /// The y -> u part ("controller's y -> u numerator"). The printed noise forms of eq. 4.27-4.29
  /// pass the open observer K (sI - A)^-1 L as `observer_y`.
  virtual Complex FeedbackPart(const LoopController& c, const Complex& s, const Complex& observer_y) const = 0;
  /// H, with g = P G_d e^(-s T_m).
  virtual Complex LoopGain(const LoopController& c, const Complex& s, const Complex& g, const Complex& observer_y,
                           const Complex& observer_u) const = 0;
  /// The reference -> u part: T = P G_d Forward / (1 + H).
  virtual Complex Forward(const LoopController& c, const Complex& s) const = 0;
  /// The gains, as `velbench analyze --json` prints them.
  virtual std::vector<NamedGain> Gains(const LoopController& c) const = 0;
};

/// The continuous controller whose loop is analysed. `model` is the plant model inside the
/// controller (its observer): the one it was designed on, which need not be the true plant.
/// `forms` says how its gains enter the loop; the factories below set it.
struct LoopController {
  AxleControllerKind kind = AxleControllerKind::kPi;  ///< the speed-loop structure (LQI* runs LQI's)
  PiGains pi;
  LqDesign lq;
  LqiDesign lqi;
  PlantModel model{};
  const ControllerForms* forms = nullptr;
  static LoopController Pi(const PiGains& g);
  static LoopController Lq(const LqDesign& d, const PlantModel& m);
  static LoopController Lqi(const LqiDesign& d, const PlantModel& m);
};

struct Crossing {
  double omega_rad_s = 0.0;
  double margin = 0.0;  ///< phase margin in degrees (gain crossover) or gain margin in dB
};

struct FrequencyOptions {
  double omega_min_rad_s = 1e-2;
  double omega_max_rad_s = 1e6;
  int points = 300000;  ///< log-spaced grid; crossings are then refined by bisection
};

struct FrequencyReport {
  double Ms = 0.0, Ms_omega_rad_s = 0.0;                              ///< sensitivity peak max|S| (eq. 4.23)
  std::vector<Crossing> gain_crossovers;                              ///< |H| = 1, margin = phase margin (deg)
  std::vector<Crossing> phase_crossovers;                             ///< H real negative, margin = gain margin (dB)
  double phase_margin_deg = std::numeric_limits<double>::infinity();  ///< smallest PM
  double phase_margin_omega_rad_s = 0.0;
  double gain_margin_db = std::numeric_limits<double>::infinity();  ///< smallest GM (inf: none)
  double gain_margin_omega_rad_s = 0.0;
  double bandwidth_rad_s = 0.0;  ///< -3 dB of T = w_M / w_ref
  double T_peak = 0.0, T_peak_omega_rad_s = 0.0;
  double noise_gain_at_1e5 = 0.0;                               ///< |N(j 1e5)|, printed form eq. 4.27-4.29
  double noise_cl_peak = 0.0, noise_cl_peak_omega_rad_s = 0.0;  ///< exact closed-loop |N|
};

/// Frequency-domain functions of one loop, evaluated at s = j omega.
class LoopFrequencyResponse {
 public:
  LoopFrequencyResponse(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays);
  std::complex<double> Plant(double omega) const;     ///< P = C (sI - A)^-1 B1
  std::complex<double> Actuator(double omega) const;  ///< G_d = lag * e^(-s T_d)
  std::complex<double> LoopGain(double omega) const;  ///< H
  std::complex<double> Sensitivity(double omega) const { return 1.0 / (1.0 + LoopGain(omega)); }
  std::complex<double> ReferenceToSpeed(double omega) const;      ///< T
  std::complex<double> NoiseToMomentPrinted(double omega) const;  ///< eq. 4.27-4.29
  std::complex<double> NoiseToMoment(double omega) const;         ///< exact closed loop

 private:
  struct Residues {  // c (sI - A)^-1 b as sum r_i / (s - p_i), O(n) per evaluation
    Eigen::VectorXcd poles, residues;
    std::complex<double> operator()(std::complex<double> s) const;
  };
  static Residues Decompose(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const Eigen::RowVectorXd& c);
  std::complex<double> FeedbackPart(double omega) const;  ///< controller's y -> u numerator

  LoopController controller_;
  LoopDelays delays_;
  Residues plant_;            // C (sI - A)^-1 B1
  Residues observer_y_;       // K (sI - A + LC)^-1 L
  Residues observer_u_;       // K (sI - A + LC)^-1 B1
  Residues open_observer_y_;  // K (sI - A)^-1 L   (printed noise forms)
};

FrequencyReport AnalyzeFrequency(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays,
                                 const FrequencyOptions& options = {});

/// Closed-loop state matrix, dead times as Pade cascades (ideal delays: plant + controller only).
Eigen::MatrixXd ClosedLoopMatrix(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays,
                                 double pade_section_s = 0.25e-3);

/// Closed-loop poles without lag and dead times (Table 4.4).
Eigen::VectorXcd DelayFreeClosedLoopPoles(const PlantModel& plant, const LoopController& controller);

/// Largest real part of the closed-loop poles (< 0: stable).
double ClosedLoopSpectralAbscissa(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays);

/// Largest T_m (with the given T_d and lag) below which the loop is stable for every T_m,
/// found by a 0.1 ms scan then bisection to 1 us. Returns `limit_s` if still stable there.
double MaxStableMeasurementDelay(const PlantModel& plant, const LoopController& controller, const LoopDelays& delays,
                                 double limit_s = 20e-3);

}  // namespace velbench::control
