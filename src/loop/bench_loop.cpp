// SPDX-License-Identifier: Apache-2.0
#include "velbench/loop/bench_loop.hpp"

#include "velbench/core/friction_brake.hpp"

namespace velbench::loop {

BenchLoop::BenchLoop(const BenchSetup& setup, bench::BenchHardware& hardware, const BenchLoopOptions& o)
    : hardware_(hardware),
      h_(setup.step_s),
      controller_(o.controller, setup.gains, setup.limits, setup.moment, setup.step_s),
      monitor_(setup.safety, setup.step_s) {
  if (o.vehicle != nullptr) {
    const vehicle::VehicleParams& v = *o.vehicle;
    ratio_ = v.driveline.total_ratio();
    // The hub torque sensors see what crosses the hubs: on the street that is the powertrain moment
    // less what accelerates the powertrain and the hubs; the bench's own powertrain (J_Pt2W) and
    // hubs (J_W) take the rest, so the moment loop's reference is the street's moment at the hubs.
    j_behind_hubs_kgm2_ = v.driveline.powertrain_inertia_at_wheels_kgm2() + setup.bench.left.plant.J_W_kgm2 +
                          setup.bench.right.plant.J_W_kgm2;
    meter_.emplace(v, setup.step_s, vehicle::EnergyMeterOptions{.split_braking = false});
    s_.soc = meter_->battery().soc;
  }
}

const BenchSnapshot& BenchLoop::Step(const LoopReferences& refs, bool last_step) {
  const long long k = step_;
  bench::BenchMeasurements& m = s_.measured;
  hardware_.Read(m);
  const std::array<double, 2> y{m.side[0].encoder_speed_rad_s, m.side[1].encoder_speed_rad_s};
  const double w_side = 0.5 * (m.side[0].side_shaft_speed_rad_s + m.side[1].side_shaft_speed_rad_s);
  // The brakes oppose the side shafts' rotation (bench/two_wheel_bench.hpp: collocated with the
  // side-shaft moments they load); without braking no tanh in the 10 kHz path.
  const double m_brake =
      refs.brake_moment_nm != 0.0 ? refs.brake_moment_nm * core::FrictionBrakeDirection(w_side) : 0.0;
  const double m_hub = m.side[0].hub_moment_nm + m.side[1].hub_moment_nm;
  const control::AxleReferences axle{refs.omega_ref_rad_s,
                                     refs.drive_moment_ref_nm - j_behind_hubs_kgm2_ * refs.omega_ref_slope_rad_s2};
  if (!monitor_.tripped() && (m.side[0].drive_fault || m.side[1].drive_fault)) {
    monitor_.Trip(bench::TripReason::kDriveFault, k);
  }
  // The moment loop sees the powertrain's share of the hub moments plus the known brake moment.
  const bench::AxleCommands cmd =
      monitor_.Apply(controller_.Update(axle, y, m_hub + m_brake), {axle.omega_ref_rad_s, y}, k);
  hardware_.Write({cmd, m_brake});

  s_.step = k;
  s_.t_s = static_cast<double>(k) * h_;
  s_.references = refs;
  s_.hub_moment_sum_nm = m_hub;
  s_.brake_moment_nm = m_brake;
  s_.hub_moment_ref_nm = axle.drive_moment_ref_nm;
  s_.command = cmd;
  s_.mech_power_w = cmd.drive_moment_nm * w_side;
  if (meter_) {
    meter_->Step(s_.mech_power_w, refs.vehicle_speed_m_s, ratio_ * w_side, last_step);
    BookEnergy(false);
  }
  s_.tripped = monitor_.tripped();
  s_.trip_reason = monitor_.reason();
  step_ = k + 1;
  return s_;
}

void BenchLoop::Finish() {
  if (meter_) BookEnergy(true);
}

void BenchLoop::BookEnergy(bool finish) {
  if (finish) meter_->Finish();
  const vehicle::BatteryStep& b = meter_->battery();
  s_.soc = b.soc;
  s_.battery_voltage_v = b.voltage_v;
  s_.battery_current_a = b.current_a;
  s_.battery_power_w = b.power_w;
  s_.energy_j = meter_->energy().battery_j;
  s_.distance_m = meter_->stats().distance_m;
}

}  // namespace velbench::loop
