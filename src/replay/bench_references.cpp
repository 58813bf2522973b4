// SPDX-License-Identifier: Apache-2.0
#include "velbench/replay/bench_references.hpp"

#include <cmath>
#include <stdexcept>

#include "velbench/io/config_path.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/vehicle/powertrain.hpp"

namespace velbench::replay {
namespace {

// Linear interpolation of a column of the maneuver at t (t within its time span); `i` walks
// forward with t, so the whole resampling is O(rows + steps).
double Interpolate(const std::vector<double>& t, const std::vector<double>& v, std::size_t i, double at) {
  const double f = (at - t[i]) / (t[i + 1] - t[i]);
  return v[i] + f * (v[i + 1] - v[i]);
}

}  // namespace

BenchReferences StreetReferences(const vehicle::VehicleParams& vehicle, const io::DriveCycle& cycle, double step_s,
                                 const core::StopFlag* stop, vehicle::StreetSummary* summary,
                                 core::ProgressSink* progress, vehicle::MotorMomentModel* motor_model) {
  vehicle::ReferenceTrace trace;
  vehicle::StreetOptions so;
  so.mode = vehicle::StreetOptions::Mode::kForward;
  so.step_s = step_s;
  so.record_interval_s = 0.0;
  so.references = &trace;
  so.stop = stop;
  so.progress = progress;
  so.motor_model = motor_model;
  const vehicle::StreetSummary street = vehicle::StreetModel(vehicle, so).Run(cycle);
  if (summary != nullptr) *summary = street;
  BenchReferences r;
  r.name = cycle.name;
  r.level = motor_model != nullptr ? 3 : 2;
  r.step_s = trace.step_s;
  // Straight driving: both driven wheels share the street model's wheel speed.
  r.omega_fr_rad_s = trace.omega_driven_rad_s;
  r.omega_fl_rad_s = std::move(trace.omega_driven_rad_s);
  r.drive_moment_nm = std::move(trace.powertrain_moment_nm);
  r.brake_moment_nm = std::move(trace.brake_moment_nm);
  r.speed_m_s = std::move(trace.speed_m_s);
  r.pedal = std::move(trace.pedal);
  r.soc = std::move(trace.soc);
  r.street_energy_j = street.energy.battery_j;
  r.has_street_energy = true;
  r.interrupted = street.interrupted;
  r.duration_s = static_cast<double>(r.size()) * r.step_s;
  return r;
}

BenchReferences ManeuverReferences(const vehicle::VehicleParams& vehicle, const io::Maneuver& m, double step_s) {
  if (m.t_s.size() < 2) throw std::invalid_argument("maneuver " + m.name + ": fewer than two rows");
  if (!m.has_drive_moment && !m.has_pedal) {
    throw std::invalid_argument("maneuver " + m.name + ": needs drive_moment_ref_nm or pedal_pct");
  }
  BenchReferences r;
  r.name = m.name;
  r.level = 1;
  r.step_s = step_s;
  r.duration_s = m.t_s.back() - m.t_s.front();
  const double t0 = m.t_s.front();
  const auto steps = static_cast<std::size_t>(std::floor((m.t_s.back() - t0) / step_s + 1e-9)) + 1;
  for (auto* v :
       {&r.omega_fl_rad_s, &r.omega_fr_rad_s, &r.drive_moment_nm, &r.brake_moment_nm, &r.speed_m_s, &r.pedal}) {
    v->reserve(steps);
  }
  const auto& pt = vehicle.powertrain;
  const double ratio = vehicle.driveline.total_ratio();
  const double radius = vehicle.driveline.wheel_radius_m;
  std::size_t i = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = std::min(t0 + static_cast<double>(k) * step_s, m.t_s.back());
    while (i + 2 < m.t_s.size() && t >= m.t_s[i + 1]) ++i;
    const double w_fl = Interpolate(m.t_s, m.omega_ref_fl_rad_s, i, t);
    const double w_fr = Interpolate(m.t_s, m.omega_ref_fr_rad_s, i, t);
    const double pedal = m.has_pedal ? Interpolate(m.t_s, m.pedal, i, t) : 0.0;
    const double w_mean = 0.5 * (w_fl + w_fr);
    r.omega_fl_rad_s.push_back(w_fl);
    r.omega_fr_rad_s.push_back(w_fr);
    r.pedal.push_back(pedal);
    r.brake_moment_nm.push_back(Interpolate(m.t_s, m.brake_moment_nm, i, t));
    r.speed_m_s.push_back(m.has_speed ? Interpolate(m.t_s, m.speed_m_s, i, t) : w_mean * radius);
    r.drive_moment_nm.push_back(m.has_drive_moment
                                    ? Interpolate(m.t_s, m.drive_moment_ref_nm, i, t)
                                    : pedal * vehicle::MaxMotorTorque(pt, ratio * w_mean) * ratio * pt.gear_efficiency);
  }
  return r;
}

ManeuverInputs LoadManeuverInputs(const vehicle::VehicleParams& vehicle, const std::string& maneuver_path,
                                  const PedalLogSource* pedal, double step_s) {
  ManeuverInputs in;
  io::Maneuver maneuver = io::LoadManeuverCsv(maneuver_path);
  if (pedal != nullptr) {
    const auto dot = pedal->signal.find('.');
    if (dot == std::string::npos)
      throw std::invalid_argument("--pedal-signal must be MESSAGE.SIGNAL, got '" + pedal->signal + "'");
    const io::DbcDatabase dbc = io::LoadDbc(pedal->dbc.empty() ? io::ConfigPath("can/velbench.dbc") : pedal->dbc);
    in.pedal_log = io::ReadCandumpLog(pedal->log);
    in.pedal_stats = io::ApplyCandumpPedal(maneuver, *in.pedal_log, dbc, pedal->signal.substr(0, dot),
                                           pedal->signal.substr(dot + 1));
  }
  in.refs = ManeuverReferences(vehicle, maneuver, step_s);
  return in;
}

}  // namespace velbench::replay
