// SPDX-License-Identifier: Apache-2.0
#pragma once
// Synthetic identification logs from known parameters, for the tests, the benchmark and
// `velbench fit synth`. Each generator simulates with a method independent of, or exact for, the
// fit's discretisation and adds white Gaussian measurement noise of the stated std.
//
// Usage:
//   PlantLog log = SynthesizePlantLog(ThreeMassPlant<double>::FromTable(cfg.loop.plant), {});
//   BatteryLog b = SynthesizeBatteryLog(DefaultBatteryTruth(), {});
//   CoastdownLog c = SynthesizeCoastdownLog(DefaultCoastdownTruth(), {});

#include <cstdint>

#include "velbench/bench/three_mass_plant.hpp"
#include "velbench/fit/battery_fit.hpp"
#include "velbench/fit/coastdown_fit.hpp"
#include "velbench/fit/fit_log.hpp"

namespace velbench::fit {

/// Plant: machine moment = multisine (log-spaced 0.5-400 Hz, random phases: both modes, 17 and
/// 208 Hz, and the rigid-body range) + PRBS; side moment = random steps (the powertrain moment
/// changing); exact zero-order-hold discretisation (matrix exponential, independent of the fit's
/// RK4). Speeds are sampled at t_k before u_k is applied.
struct PlantSynthOptions {
  double duration_s = 10.0;
  double step_s = 1e-4;              ///< 10 kHz
  double noise_rad_s = 0.01;         ///< std on omega_machine and omega_hub
  double multisine_rms_nm = 150.0;   ///< machine moment multisine, RMS
  double prbs_amplitude_nm = 100.0;  ///< machine moment PRBS, ± (switching every 1-10 ms)
  double side_step_nm = 200.0;       ///< side moment levels uniform in ±this, held 0.2-1 s
  bool hub_speed = true;             ///< log omega_hub_rad_s
  /// Only a 1 Hz sine of this amplitude on the machine moment, no side moment (0: off): an
  /// excitation far below both modes, for the ill-conditioning test.
  double low_frequency_only_nm = 0.0;
  std::uint64_t seed = 1;
};
PlantLog SynthesizePlantLog(const bench::ThreeMassPlant<double>& truth, const PlantSynthOptions& options);

/// Battery: pulses (discharge 0.3-2 C, charge 0.2-1 C, rests) held 5-300 s, from soc0 down to
/// soc_end, coulomb-counted SOC; exact steps of the circuit (same structure as the fit, which is
/// exact for a held current).
struct BatterySynthOptions {
  double step_s = 1.0;
  double noise_v = 0.02;      ///< on voltage_v (the current is the known input, noise-free)
  double capacity_ah = 69.0;  ///< pack (ch2 §11.1)
  double soc0 = 0.9, soc_end = 0.2;
  std::uint64_t seed = 1;
};
/// R0 0.08 ohm, R1 0.04 ohm, C1 500 F (20 s), R2 0.06 ohm, C2 5000 F (300 s); OCV knots every
/// 0.1 SOC from the model's discharge OCV (Battery::OcvDischargeCell, 25 °C, 114 cells).
EquivalentCircuit DefaultBatteryTruth();
BatteryLog SynthesizeBatteryLog(const EquivalentCircuit& truth, const BatterySynthOptions& options);

/// Coast-down from v0 to v_end, RK4 with 20 substeps per sample. 100 Hz and 0.01 m/s: F1 is the
/// weakly determined coefficient (its term is ~10 % of the force), its std is then ~0.4 %; at
/// 10 Hz and 0.02 m/s it is ~2.5 % and a 2 % recovery is luck (docs/identification.md).
struct CoastdownSynthOptions {
  double step_s = 0.01;
  double noise_m_s = 0.01;
  double v0_m_s = 36.0;  ///< 130 km/h
  double v_end_m_s = 3.0;
  double mass_kg = 1528.0;              ///< BodyParams default (Table 2.8)
  double rotational_mass_factor = 0.0;  ///< 0: vehicle::RotationalMassFactor of the default vehicle
  std::uint64_t seed = 1;
};
/// F0 = f_RR m g (f_RR 0.015), F1 = 1.5 N·s/m, F2 = rho A c_d / 2 of the default body.
RoadLoadCoefficients DefaultCoastdownTruth();
CoastdownLog SynthesizeCoastdownLog(const RoadLoadCoefficients& truth, const CoastdownSynthOptions& options);

}  // namespace velbench::fit
