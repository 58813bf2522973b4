// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/result_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "velbench/vehicle/battery.hpp"

namespace velbench::vehicle {
namespace {

std::string Format(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

bool AllFinite(const StreetEnergy& e) {
  for (double x : {e.wheel_j, e.wheel_traction_j, e.wheel_braking_j, e.battery_j, e.terminal_j, e.regen_j,
                   e.loss_gear_j, e.loss_motor_j, e.loss_inverter_j, e.loss_brake_j, e.loss_battery_j, e.aux_j,
                   e.friction_brake_j, e.unserved_j}) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

double EnergyBalanceResidual(const StreetEnergy& e) {
  const double rhs =
      e.wheel_j + e.loss_gear_j + e.loss_motor_j + e.loss_inverter_j + e.loss_brake_j + e.loss_battery_j + e.aux_j;
  return std::abs(e.battery_j - rhs) / std::max(std::abs(e.battery_j), 1e-300);
}

double RegenShare(const StreetEnergy& e) { return e.wheel_braking_j < 0.0 ? e.regen_j / -e.wheel_braking_j : 0.0; }

void CheckEnergyFigures(const StreetEnergy& e, const EnergyMeterStats& st, const std::string& what, ResultCheck& out) {
  if (!AllFinite(e)) out.Add(what + ": an energy account is not finite (NaN or inf)");
  const double residual = EnergyBalanceResidual(e);
  if (!(residual <= kEnergyBalanceTolerance)) {
    out.Add(what + ": the energy balance does not close (residual " + Format("%.3g", residual) + ", tolerance " +
            Format("%.0e", kEnergyBalanceTolerance) + ")");
  }
  if (!(st.min_soc >= 0.0 && st.max_soc <= 1.0)) {
    out.Add(what + ": SOC left [0, 1] (" + Format("%.6g", st.min_soc) + " .. " + Format("%.6g", st.max_soc) +
            "): the battery was run empty or overcharged");
  }
  if (!(st.min_voltage_v > 0.0)) {
    out.Add(what + ": the battery voltage fell to " + Format("%.6g", st.min_voltage_v) + " V (must stay > 0)");
  }
  const double share = RegenShare(e);
  if (!(share >= 0.0 && share <= 1.0)) {
    out.Add(what + ": the regenerated share is " + Format("%.4g", 100.0 * share) +
            " % of the braking energy (must be within 0..100 %)");
  }
}

ResultCheck CheckStreetResult(const StreetSummary& s) {
  ResultCheck out;
  EnergyMeterStats st;
  st.min_soc = s.min_soc;
  st.max_soc = s.max_soc;
  st.min_voltage_v = s.min_voltage_v;
  CheckEnergyFigures(s.energy, st, "street model", out);
  for (double x : {s.distance_m, s.duration_s, s.consumption_wh_per_km, s.final_soc, s.max_voltage_v, s.min_current_a,
                   s.max_current_a}) {
    if (!std::isfinite(x)) {
      out.Add("street model: a summary figure is not finite (NaN or inf)");
      break;
    }
  }
  if (s.mode == "backward" && s.friction_limit_steps > 0) {
    out.Add("street model: for " + Format("%.3f", static_cast<double>(s.friction_limit_steps) * s.step_s) +
            " s the cycle asks more of the driven wheels than the tires transmit (peak " +
            Format("%.0f", s.tire_peak_force_n) +
            " N per tire; backward mode puts all braking on the driven axle, "
            "eq. 2.2): use --mode forward, which brakes all four wheels");
  }
  return out;
}

void RequireChargedBattery(const VehicleParams& v) {
  const double empty = Battery::EmptySoc(v.battery, v.ambient_K - 273.15);
  if (!(v.initial_soc > empty)) {
    throw std::invalid_argument("vehicle '" + v.name + "': initial_soc " + Format("%.6g", v.initial_soc) +
                                " is at or below the empty point of its cells (SOC " + Format("%.4f", empty) +
                                ", where the open-circuit voltage falls to cell_v_min " +
                                Format("%.3g", v.battery.cell_v_min) +
                                " V): the battery is empty, the run cannot start");
  }
}

}  // namespace velbench::vehicle
