// SPDX-License-Identifier: Apache-2.0
#pragma once
// The checks a run's figures pass before they are reported as valid. A run that fails one still
// prints its figures, marked invalid with the reasons, and exits with core::kExitInvalidResult
// (core/exit_codes.hpp): energy consumption is the product, and a wrong number with exit 0 is
// the worst failure a user can meet.
//
// Checked: the energy balance battery = wheel + losses + aux (relative residual <= 1e-6; every
// joule is booked to one account, so a correct run closes to ~1e-15), SOC within [0, 1], a
// positive battery voltage, a regenerated share <= 100 %, every figure finite, and (street
// model, backward mode) no step beyond the driven tires' friction.
//
// Usage:
//   ResultCheck check = CheckStreetResult(summary);
//   if (!check.valid()) for (const auto& p : check.problems) std::fprintf(stderr, "%s\n", p.c_str());

#include <string>
#include <vector>

#include "velbench/vehicle/energy_meter.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::vehicle {

/// Largest accepted relative energy-balance residual |battery - (wheel + losses + aux)| / |battery|.
inline constexpr double kEnergyBalanceTolerance = 1e-6;

struct ResultCheck {
  std::vector<std::string> problems;  ///< one readable sentence each
  bool valid() const { return problems.empty(); }
  void Add(std::string problem) { problems.push_back(std::move(problem)); }
};

/// Relative residual of the balance battery = wheel + losses + aux.
double EnergyBalanceResidual(const StreetEnergy& e);

/// regen / |wheel braking energy| (0 without braking).
double RegenShare(const StreetEnergy& e);

/// Adds a problem for each check of an EnergyMeter's booking that fails; `what` names the
/// booking in the messages ("bench energy").
void CheckEnergyFigures(const StreetEnergy& e, const EnergyMeterStats& stats, const std::string& what,
                        ResultCheck& out);

/// The street model's summary: the booking, and the friction limit in backward mode.
ResultCheck CheckStreetResult(const StreetSummary& s);

/// Throws std::invalid_argument when the vehicle's initial SOC is at or below the empty point of
/// its cells (the discharge OCV below cell_v_min): such a run cannot start.
void RequireChargedBattery(const VehicleParams& v);

}  // namespace velbench::vehicle
