// SPDX-License-Identifier: Apache-2.0
#pragma once
// Identification of a 2-RC battery equivalent circuit from a current/voltage/SOC log:
//
//   V(t) = OCV(SOC) - R0 I - V1 - V2,   dVi/dt = I/Ci - Vi/(Ri Ci)   (I > 0 discharging)
//
// with OCV piecewise linear in SOC, knots at the multiples of `ocv_knot_spacing` that bracket the
// log's SOC range. This is the
// structure of ch2 §11.2/§11.8 (R_O, R_S‖C_S, R_L‖C_L) with constant parameters: the usual
// first step of fitting a pack, before any SOC/temperature dependence.
//
// Usage:
//   BatteryLog log = ReadBatteryLog("pulses.csv");   // time_s, current_a, voltage_v, soc
//   BatteryFitSummary s = FitBattery(log, {});
//   double r0 = s.circuit.R0_ohm;                     // s.parameters: value +- std
//
// Method: single shooting (the circuit is stable, first order per link, so a single simulation
// has no local-minimum trouble), exact zero-order-hold steps for the current held over a sample,
// R and C log-parameterised (positive), OCV knots and the two initial link voltages free;
// DynamicAutoDiffCostFunction; covariance by ceres::Covariance (dense SVD) scaled by the residual
// variance. Start values, unless given: R0 from the voltage jumps at current steps, R1 = R2 = R0,
// tau1 = 10 s, tau2 = 200 s (the order keeps link 1 the fast one), OCV knots from V + R0 I.

#include <optional>
#include <string>
#include <vector>

#include "velbench/fit/fit_log.hpp"
#include "velbench/fit/fit_types.hpp"

namespace velbench::fit {

struct EquivalentCircuit {
  double R0_ohm = 0.0, R1_ohm = 0.0, C1_f = 0.0, R2_ohm = 0.0, C2_f = 0.0;
  std::vector<double> ocv_soc;   ///< knots, increasing
  std::vector<double> ocv_v;     ///< OCV at the knots
  double Ocv(double soc) const;  ///< linear between knots, end values held outside
  /// Terminal voltage at each sample of `log` (its current and SOC), link voltages v1_0, v2_0 at t0.
  std::vector<double> Simulate(const BatteryLog& log, double v1_0 = 0.0, double v2_0 = 0.0) const;
};

struct BatteryFitOptions {
  std::optional<EquivalentCircuit> initial;  ///< R/C start values (its OCV is not used)
  double ocv_knot_spacing = 0.1;             ///< SOC between OCV knots (knots at its multiples)
  double min_duration_s = 600.0;             ///< shorter logs cannot separate a slow link from the OCV
  int max_iterations = 200;
  ConditioningOptions conditioning;
  bool verbose = false;
};

struct BatteryFitSummary {
  EquivalentCircuit circuit;
  std::vector<FittedParameter> parameters;  ///< R0, R1, C1, R2, C2, then OCV@<soc> per knot
  double v1_0_v = 0.0, v2_0_v = 0.0;        ///< fitted initial link voltages (nuisance)
  FitQuality voltage;
  double noise_estimate_v = 0.0;
  SolverReport solver;
  Conditioning conditioning;  ///< over the reported parameters (not the nuisance link voltages)
};

BatteryFitSummary FitBattery(const BatteryLog& log, const BatteryFitOptions& options = {});

}  // namespace velbench::fit
