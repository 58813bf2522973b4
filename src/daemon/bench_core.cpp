// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/bench_core.hpp"

#include <algorithm>
#include <cmath>

namespace velbench::daemon {

BenchCore::BenchCore(const loop::BenchSetup& setup, const vehicle::VehicleParams& vehicle,
                     bench::BenchHardware& hardware, const BenchCoreOptions& o)
    : o_(o),
      h_(setup.step_s),
      ratio_(vehicle.driveline.total_ratio()),
      vehicle_every_(std::max(1LL, std::llround(o.vehicle_step_s / setup.step_s))),
      loop_(setup, hardware, {.controller = o.controller, .vehicle = &vehicle}),
      car_(vehicle) {}

void BenchCore::Step(const CarInputs& in) {
  const long long k = s_.steps;
  // Watchdog: armed by the first pedal frame (before it the car is not on the bus yet and the
  // bench holds standstill); then the pedal, and the torque request once the car has sent one.
  s_.using_torque_request = std::isfinite(in.torque_req_age_s);
  const bool armed = std::isfinite(in.pedal_age_s);
  const bool stale = armed && (!(in.pedal_age_s <= o_.input_timeout_s) ||
                               (s_.using_torque_request && !(in.torque_req_age_s <= o_.input_timeout_s)));
  if (stale && !s_.watchdog_tripped) {
    s_.watchdog_tripped = true;
    loop_.Trip(bench::TripReason::kExternal);
  }

  // The virtual vehicle at its own rate; the references between its steps are held.
  if (vehicle_phase_ == 0) StepVehicle(in);
  if (++vehicle_phase_ == vehicle_every_) vehicle_phase_ = 0;

  loop::LoopReferences r;
  const double w_ref = car_.wheel_speed_rad_s();
  r.omega_ref_rad_s = {w_ref, w_ref};
  r.omega_ref_slope_rad_s2 = domega_ref_;
  r.drive_moment_ref_nm = car_.drive_moment_nm();
  r.brake_moment_nm = car_.brake_moment_nm();
  r.vehicle_speed_m_s = car_.speed_m_s();
  r.pedal = pedal_;
  const loop::BenchSnapshot& s = loop_.Step(r);
  s_.torque_command_nm = s.tripped ? 0.0 : s.command.drive_moment_nm;
  s_.distance_m = car_.distance_m();
  if (!s.tripped) Track(s);
  s_.steps = k + 1;
}

void BenchCore::StepVehicle(const CarInputs& in) {
  const double dt = static_cast<double>(vehicle_every_) * h_;
  vehicle::VirtualVehicleInputs vin;
  pedal_ = std::clamp(in.accel_pedal_pct / 100.0, 0.0, 1.0);
  vin.motor_torque_nm = s_.using_torque_request ? in.motor_torque_req_nm : car_.PedalTorque(pedal_);
  vin.brake_pressure_pa = std::max(0.0, in.brake_pressure_bar) * 1e5;
  if (s_.watchdog_tripped) vin = {};  // no input: the car coasts (the bench is in its safe state)
  car_.Step(vin, dt);
  const double w = car_.wheel_speed_rad_s();
  domega_ref_ = (w - omega_ref_prev_) / dt;
  omega_ref_prev_ = w;
}

void BenchCore::Track(const loop::BenchSnapshot& s) {
  for (std::size_t i = 0; i < 2; ++i) {
    const double e = s.measured.side[i].hub_speed_rad_s - s.references.omega_ref_rad_s[i];
    s_.sum_sq_speed_error[i] += e * e;
  }
  const double em = (s.command.drive_moment_nm - s.references.drive_moment_ref_nm) / ratio_;
  s_.sum_sq_moment_error += em * em;
  ++s_.tracked_steps;
}

double BenchCore::SpeedRmse(int side) const {
  return s_.tracked_steps > 0 ? std::sqrt(s_.sum_sq_speed_error[side] / static_cast<double>(s_.tracked_steps)) : 0.0;
}
double BenchCore::MomentRmse() const {
  return s_.tracked_steps > 0 ? std::sqrt(s_.sum_sq_moment_error / static_cast<double>(s_.tracked_steps)) : 0.0;
}

}  // namespace velbench::daemon
