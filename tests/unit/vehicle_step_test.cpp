// SPDX-License-Identifier: Apache-2.0
// One vehicle model (issue 15 item 5): the street model's batch run is a loop over
// LongitudinalVehicle's step API, so the same vehicle stepped by hand with the inputs the batch
// run recorded follows the same trajectory, bit for bit (forward: transient slip, fixed step and
// ARKODE; backward: quasi-static wheels); the daemon's VirtualVehicle is the same vehicle with
// rolling wheels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "velbench/core/flush_denormals.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/cycle_trace.hpp"
#include "velbench/vehicle/longitudinal_vehicle.hpp"
#include "velbench/vehicle/street_model.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/vehicle/virtual_vehicle.hpp"

namespace velbench::vehicle {
namespace {

VehicleParams Vehicle() {
  return LoadVehicleConfig(std::string(VELBENCH_SOURCE_DIR) + "/config/vehicles/a_class_research_ev.yaml");
}

// The first 60 s of WLTC class 1 on a rolling road (+-3 %), so that the grade term is not zero.
io::DriveCycle HillyCycle() {
  io::DriveCycle c = io::LoadDriveCycle("wltc_class1").Truncated(60.0, "wltc1_60s_hilly");
  c.slope_rad.resize(c.time_s.size());
  for (std::size_t i = 0; i < c.time_s.size(); ++i) c.slope_rad[i] = std::atan(0.03 * std::sin(c.time_s[i] / 8.0));
  return c;
}

struct Columns {
  std::size_t v, a, m, w_front, w_rear, slip, pressure, tire_k;
  explicit Columns(const core::TimeSeries& s)
      : v(s.column("v_m_s")),
        a(s.column("a_m_s2")),
        m(s.column("M_wheels_nm")),
        w_front(s.column("omega_front_rad_s")),
        w_rear(s.column("omega_rear_rad_s")),
        slip(s.column("slip_front")),
        pressure(s.column("brake_pressure_pa")),
        tire_k(s.column("tire_temperature_front_K")) {}
};

// The batch run with a row every step, then the vehicle stepped by hand with the row's inputs;
// each row's state (before its step) must be the hand-stepped vehicle's, exactly.
void ExpectBatchEqualsSteps(StreetOptions o) {
  const VehicleParams v = Vehicle();
  const io::DriveCycle cycle = HillyCycle();
  o.record_interval_s = o.step_s;
  core::TimeSeries series;
  const StreetSummary s = StreetModel(v, o).Run(cycle, &series);
  ASSERT_EQ(series.rows(), static_cast<std::size_t>(s.steps));
  const Columns c(series);

  const core::ScopedFlushDenormals flush_denormals;  // as the street model runs
  const bool forward = o.mode == StreetOptions::Mode::kForward;
  LongitudinalVehicle car(
      v, {.wheels = forward ? WheelModel::kTransientSlip : WheelModel::kQuasiStatic, .integrator = o.wheel_integrator},
      cycle.SpeedAt(0.0));
  CycleCursor cursor(cycle);  // the street model's calls, in its order
  const double h = o.step_s;
  const long long load_every = std::max(1LL, std::llround(std::max(o.load_step_s, h) / h));
  const double load_dt = static_cast<double>(load_every) * h;
  const long long check_every = std::max(1LL, std::llround(0.1 / h));
  long long friction_limit_steps = 0;
  for (long long k = 0; k < s.steps; ++k) {
    const auto row = static_cast<std::size_t>(k);
    const double t = static_cast<double>(k) * h;
    ASSERT_EQ(car.speed_m_s(), series.at(row, c.v)) << "step " << k;
    ASSERT_EQ(car.front_wheel_speed_rad_s(), series.at(row, c.w_front)) << "step " << k;
    ASSERT_EQ(car.rear_wheel_speed_rad_s(), series.at(row, c.w_rear)) << "step " << k;
    ASSERT_EQ(car.front_slip(), series.at(row, c.slip)) << "step " << k;
    double a_ref = 0.0;
    if (k % load_every == 0) {
      (void)cursor.Speed(t);
      a_ref = cursor.Acceleration(t + 0.5 * load_dt);
      car.UpdateRoadLoad(cursor.Slope(t), forward ? 0.0 : a_ref, load_dt);
    }
    ASSERT_EQ(car.tire_temperature_K(0), series.at(row, c.tire_k)) << "step " << k;
    const double pressure = series.at(row, c.pressure);
    LongitudinalInputs in{.drive_moment_nm = series.at(row, c.m),
                          .brake_front_nm = 2.0 * (pressure * v.brake.front_torque_per_pa_nm),
                          .brake_rear_nm = 2.0 * (pressure * v.brake.rear_torque_per_pa_nm),
                          .accel_m_s2 = series.at(row, c.a)};
    if (forward && k % check_every == 0) (void)cursor.Speed(t);  // the tolerance check's call
    if (!forward) in.end_speed_m_s = cursor.Speed(t + h);
    car.Step(in, h);
    if (car.beyond_friction_limit()) ++friction_limit_steps;
  }
  EXPECT_EQ(friction_limit_steps, s.friction_limit_steps);
  EXPECT_GT(car.distance_m(), 0.9 * cycle.DistanceM());
  EXPECT_LT(car.distance_m(), 1.1 * cycle.DistanceM());
}

TEST(VehicleStep, StreetForwardIsTheStepLoop) {
  ExpectBatchEqualsSteps({.mode = StreetOptions::Mode::kForward, .step_s = 1e-3});
}

TEST(VehicleStep, StreetForwardWithArkodeIsTheStepLoop) {
  ExpectBatchEqualsSteps(
      {.mode = StreetOptions::Mode::kForward, .step_s = 2e-3, .wheel_integrator = WheelIntegrator::kArkode});
}

TEST(VehicleStep, StreetBackwardIsTheStepLoop) {
  ExpectBatchEqualsSteps({.mode = StreetOptions::Mode::kBackward, .step_s = 1e-3});
}

// The daemon's car: VirtualVehicle is LongitudinalVehicle with rolling wheels (omega = V / r_e)
// behind the motor's torque limit, the gear efficiency and the brake law.
TEST(VehicleStep, VirtualVehicleIsTheRollingWheelModel) {
  const VehicleParams v = Vehicle();
  VirtualVehicle daemon_car(v, 2.0);
  LongitudinalVehicle car(v, {.wheels = WheelModel::kRolling}, 2.0);
  const double dt = 1e-3, r = v.driveline.wheel_radius_m;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * dt;
    const VirtualVehicleInputs in{.motor_torque_nm = t < 8.0 ? 150.0 : 0.0,
                                  .brake_pressure_pa = t > 12.0 ? 5e6 : 0.0,
                                  .slope_rad = 0.02 * std::sin(t)};
    daemon_car.Step(in, dt);
    const double pressure = in.brake_pressure_pa;
    car.UpdateRoadLoad(in.slope_rad, 0.0, dt);
    car.Step({.drive_moment_nm = daemon_car.drive_moment_nm(),
              .brake_front_nm = 2.0 * pressure * v.brake.front_torque_per_pa_nm,
              .brake_rear_nm = 2.0 * pressure * v.brake.rear_torque_per_pa_nm},
             dt);
    ASSERT_EQ(daemon_car.speed_m_s(), car.speed_m_s()) << "step " << k;
    ASSERT_EQ(daemon_car.distance_m(), car.distance_m()) << "step " << k;
    ASSERT_EQ(car.driven_wheel_speed_rad_s(), car.speed_m_s() / r);
    EXPECT_FALSE(car.beyond_friction_limit());
  }
  EXPECT_GT(daemon_car.distance_m(), 50.0);
  EXPECT_EQ(daemon_car.speed_m_s(), 0.0);  // braked to a stop, and never backwards
}

// eq. 2.2 with rolling wheels against its closed form: coasting on a level road with the rolling
// resistance off, m lambda* dV/dt = -1/2 rho A c_d V^2, so 1/V grows linearly.
TEST(VehicleStep, RollingWheelsCoastDownFollowsTheAeroDrag) {
  VehicleParams v = Vehicle();
  v.rolling.f_RR = 0.0;
  const double v0 = 30.0, dt = 1e-4, duration = 10.0;
  LongitudinalVehicle car(v, {.wheels = WheelModel::kRolling}, v0);
  for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
    car.UpdateRoadLoad(0.0, 0.0, dt);
    car.Step({}, dt);
  }
  const auto& b = v.body;
  const double c = 0.5 * b.air_density_kg_m3 * b.frontal_area_m2 * b.drag_coefficient /
                   (b.mass_kg * RotationalMassFactor(b, v.driveline));
  const double v_exact = 1.0 / (1.0 / v0 + c * duration);
  EXPECT_NEAR(car.speed_m_s(), v_exact, 1e-3);
  EXPECT_NEAR(car.distance_m(), std::log(1.0 + c * v0 * duration) / c, 0.05);
}

}  // namespace
}  // namespace velbench::vehicle
