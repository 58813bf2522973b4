// SPDX-License-Identifier: Apache-2.0
#pragma once
// The NARX pedal-to-torque model of ch. 5.3 (spec ch5 §6): the motor moment M_e of the car under
// test from the accelerator pedal, the vehicle speed and the driven-wheel speed, with its own past
// outputs fed back. Model level 3 runs it in place of the physical powertrain (spec §4).
//
// Regressors (19, spec §6.3; this order everywhere: model file, weights, RegressorIndex):
//   r[ 0.. 4] = Vx(t), Vx(t-1), ..., Vx(t-4)      vehicle speed, m/s
//   r[ 5.. 9] = SD(t), ..., SD(t-4)                accelerator pedal, % (0..100)
//   r[10..14] = w(t), ..., w(t-4)                  mean angular speed of the DRIVEN WHEELS, rad/s
//                                                  (not the motor: spec §12.12, factor ig*iD = 10)
//   r[15..18] = Me(t-1), ..., Me(t-4)              motor moment, N*m
// Output (eq. 5.4/5.5 in the MathWorks form with mean-centring, spec §6.2, P = Q = I):
//   z_j = (r_j - mean_j) / std_j                   per-regressor normalisation stored in the model
//   M_e(t) = y0 + L'z + sum_i d_i * f(s_i'z + c_i),   f(x) = 1 / (1 + e^-x), i = 1..units
// The dissertation's formula centres on the mean only; dividing by std as well is a rescaling of
// L and s_i (the same model class) that keeps the training well conditioned.
//
// Sample period: the model is discrete-time; its lags are sample_period_s apart (default 0.01 s,
// 100 Hz) and callers MUST evaluate it at exactly that rate (NarxEvaluator::Step once per period).
//
// Usage:
//   NarxModel m = LoadNarxModel("pedal.narx");         // throws NarxFileError("file:line: ...")
//   NarxEvaluator ev(m); ev.Reset(0.0);
//   double me = ev.Step(vx_m_s, pedal_pct, omega_wheel_rad_s);   // every m.sample_period_s
//   SaveNarxModel(m, "copy.narx");                      // shortest round-trip numbers: bit-identical

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace velbench::narx {

inline constexpr int kInputLags = 5;                              ///< lags 0..4 on Vx, SD, w (nb = 4, nk = 0)
inline constexpr int kOutputLags = 4;                             ///< lags 1..4 on M_e (na = 4)
inline constexpr int kRegressors = 3 * kInputLags + kOutputLags;  ///< m = 19
static_assert(kRegressors == 19);

/// Index of a regressor in the order above; lag 0..4 for inputs, 1..4 for the moment.
inline constexpr int VxIndex(int lag) { return lag; }
inline constexpr int PedalIndex(int lag) { return kInputLags + lag; }
inline constexpr int OmegaIndex(int lag) { return 2 * kInputLags + lag; }
inline constexpr int MomentIndex(int lag) { return 3 * kInputLags + lag - 1; }

/// Limits of a model's numbers, checked when a file is read (ParseNarxModel): generous for any
/// car, so that a file with a valid checksum but degenerate numbers (a subnormal scale, a mean of
/// 1e308, 10000 units, an unstable output feedback) is an error naming its line instead of NaN
/// fits or 3e8 N*m references.
///   mean_j, scale_j      |mean| <= the regressor's limit; 1e-9 <= scale <= that limit (in its unit)
///   y0, L_j, d_i         |x| <= kNarxMaxMoment_nm; sum_i |d_i| <= 2 kNarxMaxMoment_nm
///   s_ij, c_i            |x| <= kNarxMaxUnitWeight (dimensionless; beyond it a unit is a step)
///   units                0..kNarxMaxUnits (0: the linear ARX model)
///   free run             the poles of the linear part's output feedback, a_k = L_k / scale_k on
///                        me_nm[t-k], inside the unit circle (the sigmoid part is bounded, so the
///                        free run stays bounded exactly when these are)
inline constexpr double kNarxMaxSpeed_m_s = 150.0;          ///< Vx (540 km/h)
inline constexpr double kNarxMaxPedal_pct = 100.0;          ///< SD
inline constexpr double kNarxMaxWheelSpeed_rad_s = 1000.0;  ///< w (a 0.15 m wheel at 150 m/s)
inline constexpr double kNarxMaxMoment_nm = 10000.0;        ///< M_e at the motor (cars: < 1500 N*m)
inline constexpr double kNarxMinScale = 1e-9;               ///< the trainer's floor for a constant regressor
inline constexpr double kNarxMaxUnitWeight = 1e6;
inline constexpr int kNarxMaxUnits = 1000;

/// Names of the regressors for files and reports: "vx_m_s[t-0]" ... "me_nm[t-4]".
std::string RegressorName(int index);

/// The logistic unit f(z) = 1 / (1 + e^-z) (eq. 5.4). Written so that the exponent is never
/// positive: no overflow, no inf/inf for any finite z (spec §11 A1 asks for |z| <= 1e3).
inline double Logistic(double z) {
  if (z >= 0.0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

using Regressors = std::array<double, kRegressors>;

struct NarxModel {
  double sample_period_s = 0.01;  ///< the lag spacing; evaluate at this rate only
  Regressors mean{};              ///< r-bar: the centring of eq. 5.4/5.5 (MathWorks form)
  Regressors scale{};             ///< per-regressor std (> 0); z = (r - mean) / scale
  double y0 = 0.0;                ///< offset, N*m
  Regressors linear{};            ///< L on z, N*m
  /// Sigmoid units: dilation s_i (on z), translation c_i, output weight d_i (N*m).
  std::vector<Regressors> dilation;
  std::vector<double> translation;
  std::vector<double> output_weight;
  std::string description;  ///< free text kept in the file (how it was trained)

  int units() const { return static_cast<int>(output_weight.size()); }
  /// A model with `units` zero sigmoid units, mean 0 and scale 1 (an identity normalisation).
  static NarxModel Zero(int units);
  /// Throws std::invalid_argument when sizes disagree, a scale is not > 0 or a value is not finite.
  void Validate() const;
  /// The output for raw regressors r (order above). Allocation-free; used by NarxEvaluator.
  double Output(const Regressors& r) const;
  /// The output for already normalised regressors z.
  double OutputNormalised(const Regressors& z) const;
  /// Number of free parameters: 1 + 19 + units * (19 + 2) = 230 for 10 units (spec §6.4).
  int parameter_count() const { return 1 + kRegressors + units() * (kRegressors + 2); }
};

/// Raised by LoadNarxModel: the message is "file:line: problem" (line 0: not one line).
class NarxFileError : public std::runtime_error {
 public:
  NarxFileError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

/// File format "velbench-narx 1" (text, one key per line, `#` comments are not allowed so the
/// checksum covers everything):
///   velbench-narx 1
///   sample_period_s 0.01
///   input vx m/s vehicle_speed          (the units are checked at load time: spec §12.12, §12.23)
///   input pedal % accelerator_pedal_0_100
///   input omega rad/s mean_driven_wheel_speed
///   output me N*m motor_moment
///   initial_history first_sample_hold
///   regressors 19 vx_m_s[t-0] ... me_nm[t-4]
///   description free text
///   mean <19 numbers>
///   scale <19 numbers>
///   y0 <number>
///   linear <19 numbers>
///   units <n>
///   unit <i> <c_i> <d_i> <19 numbers s_i>       (n lines, i = 0..n-1 in order)
///   checksum fnv1a64 <16 hex digits>            (FNV-1a 64 of all bytes before this line)
/// Lines end in \n (the writer's), \r\n or a lone \r (which change the checksum). After the
/// checksum, the numbers are checked against the limits above.
/// Numbers are shortest round-trip decimals (std::to_chars), so save -> load is bit-exact.
std::string FormatNarxModel(const NarxModel& model);
NarxModel ParseNarxModel(const std::string& text, const std::string& file_name);
void SaveNarxModel(const NarxModel& model, const std::string& path);
NarxModel LoadNarxModel(const std::string& path);

}  // namespace velbench::narx
