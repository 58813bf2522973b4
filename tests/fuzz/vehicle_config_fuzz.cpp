// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a vehicle file (vehicle::LoadVehicleConfig, `--vehicle FILE.yaml`), then what the
// daemon and ecu-sim do with it: a VirtualVehicle driven for a few steps at full pedal and then
// braking. Errors are io::ConfigError (file:line: key: ...); a vehicle read is checked against
// the ranges docs/vehicles.md promises, and its first steps stay finite.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/vehicle/virtual_vehicle.hpp"

namespace {

void CheckPromises(const velbench::vehicle::VehicleParams& v) {
  using velbench::fuzz::Require;
  const auto& b = v.body;
  Require(b.mass_kg >= 100.0 && b.wheelbase_m > 0.0 && b.cg_to_front_m > 0.0 && b.cg_to_front_m <= b.wheelbase_m &&
              b.cg_to_rear_m > 0.0 && b.cg_to_rear_m <= b.wheelbase_m,
          "positive mass, centre of gravity inside the wheelbase");
  Require(v.driveline.wheel_radius_m > 0.0 && v.driveline.total_ratio() > 0.0, "positive wheel radius and ratio");
  const auto& p = v.powertrain;
  Require(p.peak_torque_nm > 0.0 && p.peak_power_w > 0.0 && p.gear_efficiency > 0.0 && p.gear_efficiency <= 1.0 &&
              p.regen_speed_high_m_s > p.regen_speed_low_m_s,
          "positive torque and power, efficiency in (0, 1], regen window ordered");
  Require(v.battery.cells_series >= 1 && v.battery.cells_parallel >= 1 && v.battery.modules >= 1 &&
              v.battery.cell_capacity_ah > 0.0 && v.initial_soc > 0.0 && v.initial_soc <= 1.0,
          "a battery with cells, capacity and a state of charge in (0, 1]");
}

// A second of the daemon's virtual vehicle: full pedal, then full brake.
void Drive(const velbench::vehicle::VehicleParams& v) {
  using velbench::fuzz::Require;
  velbench::vehicle::VirtualVehicle car(v);
  for (int k = 0; k < 1000; ++k) {
    const bool braking = k >= 500;
    car.Step({.motor_torque_nm = braking ? 0.0 : car.PedalTorque(1.0),
              .brake_pressure_pa = braking ? v.brake.max_pressure_pa : 0.0},
             1e-3);
  }
  Require(std::isfinite(car.speed_m_s()) && std::isfinite(car.wheel_speed_rad_s()) &&
              std::isfinite(car.drive_moment_nm()) && std::isfinite(car.brake_moment_nm()) &&
              std::isfinite(car.distance_m()),
          "the virtual vehicle stays finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = velbench::fuzz::InputFile(data, size, "vehicle.yaml");
  try {
    const velbench::vehicle::VehicleParams v = velbench::vehicle::LoadVehicleConfig(path);
    CheckPromises(v);
    Drive(v);
  } catch (const velbench::io::ConfigError&) {
    // the located error a user sees
  }
  return 0;
}
