// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/bench_core.hpp"

#include <algorithm>
#include <cmath>

namespace velbench::daemon {

BenchCore::BenchCore(const loop::BenchSetup& setup, const vehicle::VehicleParams& vehicle, const BenchCoreOptions& o)
    : setup_(setup),
      vehicle_(vehicle),
      o_(o),
      h_(setup.step_s),
      ratio_(vehicle.driveline.total_ratio()),
      // As in the replay: the moment loop's reference is the powertrain moment at the hubs.
      j_behind_hubs_(vehicle.driveline.powertrain_inertia_at_wheels_kgm2() + setup.bench.left.plant.J_W_kgm2 +
                     setup.bench.right.plant.J_W_kgm2),
      vehicle_every_(std::max(1LL, std::llround(o.vehicle_step_s / setup.step_s))),
      bench_(setup.bench),
      ctl_(o.controller, setup.gains, setup.limits, setup.moment, setup.step_s),
      monitor_(setup.safety, setup.step_s),
      car_(vehicle),
      meter_(vehicle, setup.step_s, {.split_braking = false}) {
  s_.soc = meter_.battery().soc;
}

void BenchCore::Step(const CarInputs& in) {
  const long long k = s_.step;
  // Watchdog: armed by the first pedal frame (before it the car is not on the bus yet and the
  // bench holds standstill); then the pedal, and the torque request once the car has sent one.
  s_.using_torque_request = std::isfinite(in.torque_req_age_s);
  const bool armed = std::isfinite(in.pedal_age_s);
  const bool stale = armed && (!(in.pedal_age_s <= o_.input_timeout_s) ||
                               (s_.using_torque_request && !(in.torque_req_age_s <= o_.input_timeout_s)));
  if (stale && !s_.watchdog_tripped) {
    s_.watchdog_tripped = true;
    monitor_.Trip(bench::TripReason::kExternal, k);
  }

  // The virtual vehicle at its own rate; the references between its steps are held.
  if (vehicle_phase_ == 0) {
    const double dt = static_cast<double>(vehicle_every_) * h_;
    vehicle::VirtualVehicleInputs vin;
    s_.pedal = std::clamp(in.accel_pedal_pct / 100.0, 0.0, 1.0);
    vin.motor_torque_nm = s_.using_torque_request ? in.motor_torque_req_nm : car_.PedalTorque(s_.pedal);
    vin.brake_pressure_pa = std::max(0.0, in.brake_pressure_bar) * 1e5;
    if (s_.watchdog_tripped) vin = {};  // no input: the car coasts (the bench is in its safe state)
    car_.Step(vin, dt);
    const double w = car_.wheel_speed_rad_s();
    domega_ref_ = (w - omega_ref_prev_) / dt;
    omega_ref_prev_ = w;
  }
  if (++vehicle_phase_ == vehicle_every_) vehicle_phase_ = 0;

  const double w_ref = car_.wheel_speed_rad_s();
  s_.drive_moment_ref_nm = car_.drive_moment_nm();
  const double m_brake = bench_.brake_moment_nm(car_.brake_moment_nm());
  const control::AxleReferences refs{{w_ref, w_ref}, s_.drive_moment_ref_nm - j_behind_hubs_ * domega_ref_};
  const std::array<double, 2> y{bench_.side(bench::kLeft).measured_speed_rad_s(),
                                bench_.side(bench::kRight).measured_speed_rad_s()};
  const double m_hub = bench_.hub_moment_sum_nm();
  const bench::AxleCommands cmd = monitor_.Apply(ctl_.Update(refs, y, m_hub + m_brake), {refs.omega_ref_rad_s, y}, k);

  const auto& left = bench_.side(bench::kLeft).wheel();
  const auto& right = bench_.side(bench::kRight).wheel();
  const double w_side = 0.5 * (left.omega_side_shaft_rad_s() + right.omega_side_shaft_rad_s());
  s_.mech_power_w = cmd.drive_moment_nm * w_side;
  meter_.Step(s_.mech_power_w, car_.speed_m_s(), ratio_ * w_side);

  s_.t_s = static_cast<double>(k) * h_;
  s_.omega_ref_rad_s = refs.omega_ref_rad_s;
  s_.omega_hub_rad_s = {left.omega_hub_rad_s(), right.omega_hub_rad_s()};
  s_.omega_machine_rad_s = {left.omega_machine_rad_s(), right.omega_machine_rad_s()};
  s_.machine_moment_nm = cmd.machine_moment_nm;
  s_.hub_moment_nm = {bench_.side(bench::kLeft).hub_drive_moment_nm(),
                      bench_.side(bench::kRight).hub_drive_moment_nm()};
  s_.drive_moment_nm = cmd.drive_moment_nm;
  s_.tripped = monitor_.tripped();
  s_.trip_reason = monitor_.reason();
  s_.torque_command_nm = s_.tripped ? 0.0 : cmd.drive_moment_nm;
  s_.brake_moment_nm = m_brake;
  s_.vehicle_speed_m_s = car_.speed_m_s();
  s_.distance_m = car_.distance_m();
  const vehicle::BatteryStep& b = meter_.battery();
  s_.soc = b.soc;
  s_.battery_voltage_v = b.voltage_v;
  s_.battery_current_a = b.current_a;
  s_.battery_power_w = b.power_w;
  s_.energy_j = meter_.energy().battery_j;
  if (!s_.tripped) {
    for (int i = 0; i < 2; ++i) {
      const double e = s_.omega_hub_rad_s[i] - w_ref;
      s_.sum_sq_speed_error[i] += e * e;
    }
    const double em = (cmd.drive_moment_nm - s_.drive_moment_ref_nm) / ratio_;
    s_.sum_sq_moment_error += em * em;
    ++s_.tracked_steps;
  }

  bench_.Step(cmd.machine_moment_nm, cmd.drive_moment_nm, m_brake);
  s_.step = k + 1;
}

double BenchCore::SpeedRmse(int side) const {
  return s_.tracked_steps > 0 ? std::sqrt(s_.sum_sq_speed_error[side] / static_cast<double>(s_.tracked_steps)) : 0.0;
}
double BenchCore::MomentRmse() const {
  return s_.tracked_steps > 0 ? std::sqrt(s_.sum_sq_moment_error / static_cast<double>(s_.tracked_steps)) : 0.0;
}

}  // namespace velbench::daemon
