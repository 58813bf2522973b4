#include "velbench/io/vehicle_config.hpp"

#include <filesystem>

#include "velbench/io/bench_config.hpp"
#include "velbench/io/config_reader.hpp"

namespace velbench::io {
namespace {

// Optional sections: a key missing falls back to the default object's value.
struct Reader {
  const ConfigNode& n;
  bool required;
  double Pos(const char* key, double fallback) const { return required ? n.Positive(key) : n.PositiveOr(key, fallback); }
  double NonNeg(const char* key, double fallback) const { return required ? n.NonNegative(key) : n.NonNegativeOr(key, fallback); }
  double Num(const char* key, double fallback) const { return required ? n.Number(key) : n.NumberOr(key, fallback); }
  double Fraction(const char* key, double fallback) const {
    const double v = Pos(key, fallback);
    if (v > 1.0) n.Fail(key, "must be in (0, 1]");
    return v;
  }
};

}  // namespace

vehicle::VehicleParams LoadVehicleConfig(const std::string& path) {
  const ConfigFile file(path);
  const ConfigNode& root = file.root();
  vehicle::VehicleParams v;
  v.name = root.Text("name", {});
  (void)root.TextOr("source", "", {});
  {
    const ConfigNode n = root.Child("body");
    const Reader r{n, true};
    v.body.mass_kg = r.Pos("mass_kg", 0);
    v.body.wheelbase_m = r.Pos("wheelbase_m", 0);
    v.body.cg_to_front_m = r.Pos("cg_to_front_m", 0);
    v.body.cg_to_rear_m = r.Pos("cg_to_rear_m", 0);
    v.body.cg_height_m = r.Pos("cg_height_m", 0);
    v.body.drag_coefficient = r.Pos("drag_coefficient", 0);
    v.body.frontal_area_m2 = r.Pos("frontal_area_m2", 0);
    v.body.air_density_kg_m3 = n.PositiveOr("air_density_kg_m3", v.body.air_density_kg_m3);
    n.RejectUnknownKeys();
  }
  {
    const ConfigNode n = root.Child("driveline");
    const Reader r{n, true};
    v.driveline.wheel_radius_m = r.Pos("wheel_radius_m", 0);
    v.driveline.wheel_inertia_kgm2 = r.Pos("wheel_inertia_kgm2", 0);
    v.driveline.axle_inertia_front_kgm2 = r.NonNeg("axle_inertia_front_kgm2", 0);
    v.driveline.axle_inertia_rear_kgm2 = r.NonNeg("axle_inertia_rear_kgm2", 0);
    v.driveline.motor_inertia_kgm2 = r.NonNeg("motor_inertia_kgm2", 0);
    v.driveline.gearbox_inertia_kgm2 = n.NonNegativeOr("gearbox_inertia_kgm2", 0.0);
    v.driveline.differential_inertia_kgm2 = n.NonNegativeOr("differential_inertia_kgm2", 0.0);
    v.driveline.gear_ratio = r.Pos("gear_ratio", 0);
    v.driveline.differential_ratio = r.Pos("differential_ratio", 0);
    v.driveline.front_wheel_drive = n.BoolOr("front_wheel_drive", true);
    v.driveline.wheel_inertia_in_lambda = n.BoolOr("wheel_inertia_in_lambda", false);
    n.RejectUnknownKeys();
  }
  {
    const ConfigNode n = root.Child("powertrain");
    const Reader r{n, true};
    v.powertrain.motor_type = n.Text("motor_type", {"induction", "synchronous"}) == "induction"
                                  ? vehicle::MotorType::kInduction
                                  : vehicle::MotorType::kSynchronous;
    v.powertrain.rated_power_w = r.Pos("rated_power_w", 0);
    v.powertrain.peak_power_w = r.Pos("peak_power_w", 0);
    v.powertrain.peak_torque_nm = r.Pos("peak_torque_nm", 0);
    v.powertrain.max_speed_rpm = r.Pos("max_speed_rpm", 0);
    v.powertrain.size_factor = r.Fraction("size_factor", 0);
    v.powertrain.gear_efficiency = r.Fraction("gear_efficiency", 0);
    v.powertrain.inverter_efficiency = r.Fraction("inverter_efficiency", 0);
    v.powertrain.aux_power_w = r.NonNeg("aux_power_w", 0);
    v.powertrain.regen_speed_low_m_s = n.NonNegativeOr("regen_speed_low_m_s", v.powertrain.regen_speed_low_m_s);
    v.powertrain.regen_speed_high_m_s = n.PositiveOr("regen_speed_high_m_s", v.powertrain.regen_speed_high_m_s);
    if (v.powertrain.regen_speed_high_m_s <= v.powertrain.regen_speed_low_m_s) {
      n.Fail("regen_speed_high_m_s", "must be above regen_speed_low_m_s");
    }
    n.RejectUnknownKeys();
  }
  {
    const ConfigNode n = root.Child("battery");
    auto& b = v.battery;
    b.cells_series = static_cast<int>(n.Integer("cells_series", 1));
    b.cells_parallel = static_cast<int>(n.Integer("cells_parallel", 1));
    b.modules = static_cast<int>(n.Integer("modules", 1));
    b.cell_capacity_ah = n.Positive("cell_capacity_ah");
    b.n_cycles = n.NonNegativeOr("n_cycles", b.n_cycles);
    b.current_filter_s = n.PositiveOr("current_filter_s", b.current_filter_s);
    v.initial_soc = n.Positive("initial_soc");
    if (v.initial_soc > 1.0) n.Fail("initial_soc", "must be in (0, 1]");
    n.RejectUnknownKeys();
  }
  if (const auto n = root.OptionalChild("rolling_resistance")) {
    const Reader r{*n, false};
    auto& p = v.rolling;
    p.f_RR = r.NonNeg("f_RR", p.f_RR);
    p.v_w0_m_s = r.Pos("v_w0_m_s", p.v_w0_m_s);
    p.k = r.NonNeg("k", p.k);
    p.h0_w_per_m2k = r.Pos("h0_w_per_m2k", p.h0_w_per_m2k);
    p.tire_area_m2 = r.Pos("tire_area_m2", p.tire_area_m2);
    p.epsilon_per_K = r.NonNeg("epsilon_per_K", p.epsilon_per_K);
    p.tire_cp_j_per_kgk = r.Pos("tire_cp_j_per_kgk", p.tire_cp_j_per_kgk);
    p.tire_mass_kg = r.Pos("tire_mass_kg", p.tire_mass_kg);
    n->RejectUnknownKeys();
  }
  if (const auto n = root.OptionalChild("tire")) {
    const Reader r{*n, false};
    auto& p = v.tire;
    p.B_x = r.Pos("B_x", p.B_x);
    p.C_x = r.Pos("C_x", p.C_x);
    p.D_x_n = r.Pos("D_x_n", p.D_x_n);
    p.E_x = r.Num("E_x", p.E_x);
    p.carcass_stiffness_n_per_m = r.Pos("carcass_stiffness_n_per_m", p.carcass_stiffness_n_per_m);
    p.sigma_kappa0_m = r.Pos("sigma_kappa0_m", p.sigma_kappa0_m);
    p.sigma_min_m = r.Pos("sigma_min_m", p.sigma_min_m);
    p.v_low_m_s = r.Pos("v_low_m_s", p.v_low_m_s);
    p.k_v_low0_ns_per_m = r.NonNeg("k_v_low0_ns_per_m", p.k_v_low0_ns_per_m);
    p.peak_slip_scale = r.Pos("peak_slip_scale", p.peak_slip_scale);
    n->RejectUnknownKeys();
  }
  if (const auto n = root.OptionalChild("brake")) {
    const Reader r{*n, false};
    auto& p = v.brake;
    p.max_pressure_pa = r.Pos("max_pressure_pa", p.max_pressure_pa);
    p.front_torque_per_pa_nm = r.Pos("front_torque_per_pa_nm", p.front_torque_per_pa_nm);
    p.rear_torque_per_pa_nm = r.NonNeg("rear_torque_per_pa_nm", p.rear_torque_per_pa_nm);
    p.pressure_time_constant_s = r.Pos("pressure_time_constant_s", p.pressure_time_constant_s);
    n->RejectUnknownKeys();
  }
  if (const auto n = root.OptionalChild("driver")) {
    const Reader r{*n, false};
    v.driver.kp_per_s = r.NonNeg("kp_per_s", v.driver.kp_per_s);
    v.driver.ki_per_s2 = r.NonNeg("ki_per_s2", v.driver.ki_per_s2);
    v.driver.preview_window_s = r.NonNeg("preview_window_s", v.driver.preview_window_s);
    n->RejectUnknownKeys();
  }
  v.ambient_K = root.PositiveOr("ambient_K", v.ambient_K);
  v.battery.ambient_K = v.ambient_K;
  root.RejectUnknownKeys();
  return v;
}

std::string DefaultVehiclePath() { return ConfigPath("vehicles/a_class_research_ev.yaml"); }

vehicle::VehicleParams LoadVehicle(const std::string& name_or_path) {
  const std::string shipped = ConfigPath("vehicles/" + name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && std::filesystem::exists(shipped)) return LoadVehicleConfig(shipped);
  return LoadVehicleConfig(name_or_path);
}

}  // namespace velbench::io
