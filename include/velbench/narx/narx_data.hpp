// SPDX-License-Identifier: Apache-2.0
#pragma once
// Identification data for the NARX torque model: uniformly sampled records of (t, Vx, SD, w, M_e),
// the synthetic "virtual control unit" that stands in for the CarMaker RWD / Artemis data (spec
// ch5 §6.6, §11 B1; issue 7 item 4), and their CSV files.
//
// Synthetic plant (all deterministic for a seed, core::Random):
//   vehicle      longitudinal, BodyParams/DrivelineParams defaults (1528 kg, r = 0.31 m, ig*iD = 10),
//                road load of vehicle/road_load.hpp (aero, rolling f = 0.011, grade from an
//                elevation profile), friction brake when the driver asks for more deceleration;
//                wheel speed w = v/r * (1 + slip), slip = F_x / 1.5e5 N (so w is not just Vx/r);
//   driver       PI on the speed error to a target that ramps to the current speed limit with a
//                segment-wise random aggressiveness, plus low-pass filtered pedal noise; pedal
//                saturated at `max_pedal_pct`; occasional kick-downs (training only) so that the
//                whole 0..100 % range is excited (spec §6.6 "full range");
//   control unit pedal map SD -> demand (progressive, (SD/100)^1.6) x max-torque curve
//                min(210 N*m, 68 kW / w_motor), w_motor = 10 w; regen when the pedal is released
//                (< 4 %, smooth blend): -2.6 N*m per m/s above 5 km/h, limited to 30 kW; latency
//                (20 ms, 2 samples) then a first-order lag (50 ms, exact discretisation).
//   Training: a varied route (urban/suburban/motorway limits, stops, hills of about +-60 m,
//   grade up to ~6 %),
//   `duration_s` default 1200 s (20 min). Validation: a different, motorway-like maneuver
//   (Artemis-like, up to 130 km/h) with the pedal limited to 77 % (spec §6.6: max SD = 77 %).
//
// CSV: header `t_s,vx_m_s,pedal_pct,omega_rad_s,me_nm` (any column order; extra columns are
// ignored), one row per sample, uniform time step, no NaN/inf, at least kMinSamples rows.
//
// Usage:
//   NarxData train = GenerateNarxData(NarxDataOptions::Training(1));
//   WriteNarxCsv(train, "train.csv");
//   NarxData d = LoadNarxCsv("train.csv");             // throws NarxDataError("file:line: ...")

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace velbench::narx {

struct NarxData {
  std::string name;
  double sample_period_s = 0.01;
  std::vector<double> t_s, vx_m_s, pedal_pct, omega_rad_s, me_nm;
  std::size_t size() const { return t_s.size(); }
  void Reserve(std::size_t n);
  void Push(double t, double vx, double sd, double w, double me);
};

inline constexpr std::size_t kMinSamples = 100;  ///< 1 s at 100 Hz; fewer cannot identify 19 lags

class NarxDataError : public std::runtime_error {
 public:
  NarxDataError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

struct NarxDataOptions {
  enum class Maneuver { kRoute, kMotorway };
  Maneuver maneuver = Maneuver::kRoute;
  std::uint64_t seed = 1;
  double duration_s = 1200.0;
  double sample_period_s = 0.01;
  double max_pedal_pct = 100.0;
  bool kickdowns = true;         ///< full-pedal bursts that excite 100 %
  double pedal_noise_pct = 2.0;  ///< std of the filtered pedal noise
  // Control unit.
  double peak_torque_nm = 210.0;
  double peak_power_w = 68e3;
  double total_ratio = 10.0;
  double wheel_radius_m = 0.31;
  double lag_s = 0.05;
  double latency_s = 0.02;

  /// RWD-like route, 20 min, full pedal range.
  static NarxDataOptions Training(std::uint64_t seed);
  /// Artemis-motorway-like, a different seed stream, pedal <= 77 %, 1068 s.
  static NarxDataOptions Validation(std::uint64_t seed);
};

NarxData GenerateNarxData(const NarxDataOptions& options);

/// Throws NarxDataError (file:line) for a missing column, NaN/inf, a time that does not increase,
/// a time gap or a non-uniform step (> 1e-6 relative deviation from the first step, plus the
/// rounding of the time stamps), or fewer than kMinSamples rows.
NarxData LoadNarxCsv(const std::string& path);
void WriteNarxCsv(const NarxData& data, const std::string& path);
/// Same checks on data in memory (file name only used in messages; line = sample + 2).
void ValidateNarxData(const NarxData& data, const std::string& file_name);

}  // namespace velbench::narx
