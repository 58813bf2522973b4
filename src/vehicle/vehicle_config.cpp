// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/vehicle_config.hpp"

#include <filesystem>
#include <system_error>

#include "velbench/io/config_path.hpp"
#include "velbench/io/config_reader.hpp"

namespace velbench::vehicle {
namespace {

using io::ConfigFile;
using io::ConfigNode;
using io::Range;

// Each section's numbers against their physical ranges (docs/vehicles.md lists them); in an
// optional section a key missing keeps the default object's value.
constexpr Range kInertiaKgm2{0.0, 10.0};
constexpr Range kEfficiency{0.1, 1.0};

void ReadBody(const ConfigNode& n, vehicle::BodyParams& b) {
  b.mass_kg = n.InRange("mass_kg", {100.0, 1e5});
  b.wheelbase_m = n.InRange("wheelbase_m", {0.5, 20.0});
  b.cg_to_front_m = n.InRange("cg_to_front_m", {0.01, b.wheelbase_m});
  b.cg_to_rear_m = n.InRange("cg_to_rear_m", {0.01, b.wheelbase_m});
  b.cg_height_m = n.InRange("cg_height_m", {0.05, 5.0});
  b.drag_coefficient = n.InRange("drag_coefficient", {0.05, 2.0});
  b.frontal_area_m2 = n.InRange("frontal_area_m2", {0.3, 20.0});
  b.air_density_kg_m3 = n.InRangeOr("air_density_kg_m3", b.air_density_kg_m3, {0.3, 2.0});
  n.RejectUnknownKeys();
}

void ReadDriveline(const ConfigNode& n, vehicle::DrivelineParams& d) {
  d.wheel_radius_m = n.InRange("wheel_radius_m", {0.05, 2.0});
  d.wheel_inertia_kgm2 = n.InRange("wheel_inertia_kgm2", {0.01, 100.0});
  d.axle_inertia_front_kgm2 = n.InRange("axle_inertia_front_kgm2", kInertiaKgm2);
  d.axle_inertia_rear_kgm2 = n.InRange("axle_inertia_rear_kgm2", kInertiaKgm2);
  d.motor_inertia_kgm2 = n.InRange("motor_inertia_kgm2", kInertiaKgm2);
  d.gearbox_inertia_kgm2 = n.InRangeOr("gearbox_inertia_kgm2", 0.0, kInertiaKgm2);
  d.differential_inertia_kgm2 = n.InRangeOr("differential_inertia_kgm2", 0.0, kInertiaKgm2);
  d.gear_ratio = n.InRange("gear_ratio", {0.1, 50.0});
  d.differential_ratio = n.InRange("differential_ratio", {0.1, 50.0});
  d.front_wheel_drive = n.BoolOr("front_wheel_drive", true);
  d.wheel_inertia_in_lambda = n.BoolOr("wheel_inertia_in_lambda", false);
  n.RejectUnknownKeys();
}

void ReadPowertrain(const ConfigNode& n, vehicle::PowertrainParams& p) {
  p.motor_type = n.Text("motor_type", {"induction", "synchronous"}) == "induction" ? vehicle::MotorType::kInduction
                                                                                   : vehicle::MotorType::kSynchronous;
  p.rated_power_w = n.InRange("rated_power_w", {100.0, 2e6});
  p.peak_power_w = n.InRange("peak_power_w", {100.0, 2e6});
  p.peak_torque_nm = n.InRange("peak_torque_nm", {1.0, 1e5});
  p.max_speed_rpm = n.InRange("max_speed_rpm", {100.0, 1e5});
  p.size_factor = n.InRange("size_factor", {0.01, 1.0});
  p.gear_efficiency = n.InRange("gear_efficiency", kEfficiency);
  p.inverter_efficiency = n.InRange("inverter_efficiency", kEfficiency);
  p.aux_power_w = n.InRange("aux_power_w", {0.0, 1e5});
  p.regen_speed_low_m_s = n.InRangeOr("regen_speed_low_m_s", p.regen_speed_low_m_s, {0.0, 50.0});
  p.regen_speed_high_m_s = n.InRangeOr("regen_speed_high_m_s", p.regen_speed_high_m_s, {0.01, 50.0});
  if (p.regen_speed_high_m_s <= p.regen_speed_low_m_s)
    n.Fail("regen_speed_high_m_s", "must be above regen_speed_low_m_s");
  n.RejectUnknownKeys();
}

void ReadBattery(const ConfigNode& n, vehicle::VehicleParams& v) {
  auto& b = v.battery;
  b.cells_series = static_cast<int>(n.Integer("cells_series", 1, 10000));
  b.cells_parallel = static_cast<int>(n.Integer("cells_parallel", 1, 10000));
  b.modules = static_cast<int>(n.Integer("modules", 1, 10000));
  b.cell_capacity_ah = n.InRange("cell_capacity_ah", {0.01, 1000.0});
  b.n_cycles = n.InRangeOr("n_cycles", b.n_cycles, {0.0, 1e6});
  b.current_filter_s = n.InRangeOr("current_filter_s", b.current_filter_s, {0.01, 3600.0});
  v.initial_soc = n.InRange("initial_soc", {1e-3, 1.0});
  n.RejectUnknownKeys();
}

void ReadRolling(const ConfigNode& n, vehicle::RollingResistanceParams& p) {
  p.f_RR = n.InRangeOr("f_RR", p.f_RR, {0.0, 0.1});
  p.v_w0_m_s = n.InRangeOr("v_w0_m_s", p.v_w0_m_s, {0.1, 200.0});
  p.k = n.InRangeOr("k", p.k, {0.0, 10.0});
  p.h0_w_per_m2k = n.InRangeOr("h0_w_per_m2k", p.h0_w_per_m2k, {0.1, 1e4});
  p.tire_area_m2 = n.InRangeOr("tire_area_m2", p.tire_area_m2, {0.01, 10.0});
  p.epsilon_per_K = n.InRangeOr("epsilon_per_K", p.epsilon_per_K, {0.0, 1.0});
  p.tire_cp_j_per_kgk = n.InRangeOr("tire_cp_j_per_kgk", p.tire_cp_j_per_kgk, {100.0, 1e4});
  p.tire_mass_kg = n.InRangeOr("tire_mass_kg", p.tire_mass_kg, {0.5, 500.0});
  n.RejectUnknownKeys();
}

void ReadTire(const ConfigNode& n, vehicle::TireParams& p) {
  p.B_x = n.InRangeOr("B_x", p.B_x, {0.1, 100.0});
  p.C_x = n.InRangeOr("C_x", p.C_x, {0.1, 5.0});
  p.D_x_n = n.InRangeOr("D_x_n", p.D_x_n, {10.0, 1e6});
  p.E_x = n.InRangeOr("E_x", p.E_x, {-10.0, 10.0});
  p.carcass_stiffness_n_per_m = n.InRangeOr("carcass_stiffness_n_per_m", p.carcass_stiffness_n_per_m, {100.0, 1e8});
  p.sigma_kappa0_m = n.InRangeOr("sigma_kappa0_m", p.sigma_kappa0_m, {1e-3, 10.0});
  p.sigma_min_m = n.InRangeOr("sigma_min_m", p.sigma_min_m, {1e-4, 10.0});
  p.v_low_m_s = n.InRangeOr("v_low_m_s", p.v_low_m_s, {0.01, 50.0});
  p.k_v_low0_ns_per_m = n.InRangeOr("k_v_low0_ns_per_m", p.k_v_low0_ns_per_m, {0.0, 1e6});
  p.peak_slip_scale = n.InRangeOr("peak_slip_scale", p.peak_slip_scale, {0.01, 100.0});
  n.RejectUnknownKeys();
}

void ReadBrake(const ConfigNode& n, vehicle::BrakeParams& p) {
  p.max_pressure_pa = n.InRangeOr("max_pressure_pa", p.max_pressure_pa, {1e5, 1e8});
  p.front_torque_per_pa_nm = n.InRangeOr("front_torque_per_pa_nm", p.front_torque_per_pa_nm, {1e-7, 0.1});
  p.rear_torque_per_pa_nm = n.InRangeOr("rear_torque_per_pa_nm", p.rear_torque_per_pa_nm, {0.0, 0.1});
  p.pressure_time_constant_s = n.InRangeOr("pressure_time_constant_s", p.pressure_time_constant_s, {1e-4, 10.0});
  n.RejectUnknownKeys();
}

void ReadDriver(const ConfigNode& n, vehicle::DriverParams& p) {
  p.kp_per_s = n.InRangeOr("kp_per_s", p.kp_per_s, {0.0, 1000.0});
  p.ki_per_s2 = n.InRangeOr("ki_per_s2", p.ki_per_s2, {0.0, 1000.0});
  p.preview_window_s = n.InRangeOr("preview_window_s", p.preview_window_s, {0.0, 60.0});
  n.RejectUnknownKeys();
}

}  // namespace

vehicle::VehicleParams LoadVehicleConfig(const std::string& path, const io::ConfigOverrides& overrides) {
  const ConfigFile file(path, overrides);
  const ConfigNode& root = file.root();
  vehicle::VehicleParams v;
  v.name = root.Text("name", {});
  (void)root.TextOr("source", "", {});
  ReadBody(root.Child("body"), v.body);
  ReadDriveline(root.Child("driveline"), v.driveline);
  ReadPowertrain(root.Child("powertrain"), v.powertrain);
  ReadBattery(root.Child("battery"), v);
  if (const auto n = root.OptionalChild("rolling_resistance")) ReadRolling(*n, v.rolling);
  if (const auto n = root.OptionalChild("tire")) ReadTire(*n, v.tire);
  if (const auto n = root.OptionalChild("brake")) ReadBrake(*n, v.brake);
  if (const auto n = root.OptionalChild("driver")) ReadDriver(*n, v.driver);
  v.ambient_K = root.InRangeOr("ambient_K", v.ambient_K, {200.0, 350.0});
  v.battery.ambient_K = v.ambient_K;
  root.RejectUnknownKeys();
  return v;
}

std::string DefaultVehiclePath() { return io::ConfigPath("vehicles/a_class_research_ev.yaml"); }

vehicle::VehicleParams LoadVehicle(const std::string& name_or_path, const io::ConfigOverrides& overrides) {
  const std::string shipped = io::ConfigPath("vehicles/" + name_or_path + ".yaml");
  std::error_code error;  // a name too long for a file: not shipped, read as a path (a ConfigError)
  if (name_or_path.find('/') == std::string::npos && std::filesystem::exists(shipped, error))
    return LoadVehicleConfig(shipped, overrides);
  return LoadVehicleConfig(name_or_path, overrides);
}

}  // namespace velbench::vehicle
