// SPDX-License-Identifier: Apache-2.0
#include "velbench/core/step_count.hpp"
#include "velbench/roller/roller_dyno.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "velbench/core/flush_denormals.hpp"
#include "velbench/core/friction_brake.hpp"
#include "velbench/vehicle/cycle_trace.hpp"
#include "velbench/vehicle/energy_meter.hpp"
#include "velbench/vehicle/magic_formula_table.hpp"
#include "velbench/vehicle/powertrain.hpp"
#include "velbench/vehicle/road_load.hpp"
#include "velbench/vehicle/tire.hpp"

namespace velbench::roller {
namespace {

using vehicle::CycleCursor;
using vehicle::PreviewedTrace;

const std::vector<std::string> kColumns = {"t_s",
                                           "v_ref_m_s",
                                           "v_roller_m_s",
                                           "omega_wheel_rad_s",
                                           "slip",
                                           "mode",
                                           "F_x_front_n",
                                           "F_z_front_n",
                                           "F_rr_roller_n",
                                           "F_rls_n",
                                           "M_powertrain_nm",
                                           "P_wheel_w",
                                           "P_battery_w",
                                           "P_battery_street_w"};

// 3x3 solve (I - h J) dx = h f by Cramer's rule (the matrix is well conditioned: diagonal ~1).
void Solve3(const double a[3][3], const double b[3], double x[3]) {
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  const double inv = 1.0 / det;
  x[0] = (b[0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (b[1] * a[2][2] - a[1][2] * b[2]) +
          a[0][2] * (b[1] * a[2][1] - a[1][1] * b[2])) *
         inv;
  x[1] = (a[0][0] * (b[1] * a[2][2] - a[1][2] * b[2]) - b[0] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
          a[0][2] * (a[1][0] * b[2] - b[1] * a[2][0])) *
         inv;
  x[2] = (a[0][0] * (a[1][1] * b[2] - b[1] * a[2][1]) - a[0][1] * (a[1][0] * b[2] - b[1] * a[2][0]) +
          b[0] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) *
         inv;
}

}  // namespace

double RoadLoadCoefficients::Force(double v) const {
  return f0_n * std::tanh(v / 0.05) + f1_n_per_m_s * v + f2_n_per_m2_s2 * v * std::abs(v);
}

RoadLoadCoefficients DynoSetRoadLoad(const vehicle::VehicleParams& v) {
  const auto& b = v.body;
  const double undriven_share = v.driveline.front_wheel_drive ? b.cg_to_front_m : b.cg_to_rear_m;
  RoadLoadCoefficients c;
  c.f0_n = v.rolling.f_RR * b.mass_kg * b.gravity_m_s2 * undriven_share / b.wheelbase_m;
  c.f1_n_per_m_s = 0.0;
  c.f2_n_per_m2_s2 = 0.5 * b.air_density_kg_m3 * b.frontal_area_m2 * b.drag_coefficient;
  return c;
}

RoadLoadCoefficients StreetFitRoadLoad(const vehicle::VehicleParams& v, const core::TimeSeries& street) {
  const std::size_t cv = street.column("v_m_s"), ca = street.column("F_aero_n"), cr = street.column("F_roll_n");
  const auto& b = v.body;
  const double share =
      (v.driveline.front_wheel_drive ? b.cg_to_front_m : b.cg_to_rear_m) / (b.cg_to_front_m + b.cg_to_rear_m);
  // Normal equations of [1 v v^2] c = F (3x3, solved by Cramer).
  double m[3][3] = {}, rhs[3] = {};
  for (std::size_t i = 0; i < street.rows(); ++i) {
    const double vel = street.at(i, cv);
    if (vel <= 0.5) continue;
    const double f = street.at(i, ca) + share * street.at(i, cr);
    const double basis[3] = {1.0, vel, vel * vel};
    for (int j = 0; j < 3; ++j) {
      rhs[j] += basis[j] * f;
      for (int l = 0; l < 3; ++l) m[j][l] += basis[j] * basis[l];
    }
  }
  if (m[0][0] < 3.0) return DynoSetRoadLoad(v);  // no moving samples
  double c[3];
  Solve3(m, rhs, c);
  return {.f0_n = c[0], .f1_n_per_m_s = c[1], .f2_n_per_m2_s2 = c[2]};
}

RoadLoadCoefficients StreetFitRoadLoad(const vehicle::VehicleParams& v, const io::DriveCycle& cycle, double step_s) {
  vehicle::StreetOptions so;
  so.mode = vehicle::StreetOptions::Mode::kForward;
  so.step_s = step_s;
  so.record_interval_s = 0.1;
  core::TimeSeries street;
  vehicle::StreetModel(v, so).Run(cycle, &street);
  return StreetFitRoadLoad(v, street);
}

const char* FrictionName(RollerOptions::Friction f) { return f == RollerOptions::Friction::kLugre ? "lugre" : "none"; }

PowerDeviation ComparePower(const std::vector<double>& a, const std::vector<double>& b, double energy_a_j,
                            double energy_b_j) {
  PowerDeviation d;
  const std::size_t n = std::min(a.size(), b.size());
  d.samples = static_cast<long long>(n);
  if (n == 0) return d;
  double sa = 0.0, sb = 0.0, se = 0.0, see = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sa += a[i];
    sb += b[i];
    se += a[i] - b[i];
    see += (a[i] - b[i]) * (a[i] - b[i]);
  }
  const double nn = static_cast<double>(n);
  const double ma = sa / nn, mb = sb / nn;
  double cab = 0.0, caa = 0.0, cbb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    cab += (a[i] - ma) * (b[i] - mb);
    caa += (a[i] - ma) * (a[i] - ma);
    cbb += (b[i] - mb) * (b[i] - mb);
  }
  d.rmse_w = std::sqrt(see / nn);
  d.mean_w = se / nn;
  d.pearson = caa > 0.0 && cbb > 0.0 ? cab / std::sqrt(caa * cbb) : 0.0;
  d.energy_diff_pct = energy_b_j != 0.0 ? 100.0 * (energy_a_j - energy_b_j) / energy_b_j : 0.0;
  return d;
}

RollerSummary RunRollerDyno(const vehicle::VehicleParams& v, const io::DriveCycle& cycle, const RollerOptions& o,
                            core::TimeSeries* series) {
  if (!(o.step_s > 0.0) || o.step_s > 0.1) throw std::invalid_argument("roller dyno: step must be in (0, 0.1] s");
  if (o.record_interval_s < 0.0) throw std::invalid_argument("roller dyno: record interval must be >= 0");
  if (cycle.time_s.size() < 2) throw std::invalid_argument("roller dyno: the cycle needs two samples");
  const core::ScopedFlushDenormals flush_denormals;  // a braked stop decays to subnormals
  const double h = o.step_s;
  const auto& body = v.body;
  const auto& dl = v.driveline;
  const auto& pt = v.powertrain;
  const double r = dl.wheel_radius_m;
  const double ratio = dl.total_ratio();
  const bool lugre = o.friction == RollerOptions::Friction::kLugre;

  RollerSummary s;
  s.vehicle = v.name;
  s.cycle = cycle.name;
  s.friction = FrictionName(o.friction);
  s.step_s = h;
  // The street model's forward mode on the same cycle: the comparison and/or the road-load fit.
  const bool need_fit = !o.road_load && o.road_load_source == RollerOptions::RoadLoadSource::kStreetFit;
  const double street_record_s = o.record_interval_s > 0.0 ? o.record_interval_s : 0.1;
  bool street_ok = false, fitted = false;
  std::vector<double> p_street;
  if (o.compare_street || need_fit) {
    vehicle::StreetOptions so;
    so.mode = vehicle::StreetOptions::Mode::kForward;
    so.step_s = h;
    so.record_interval_s = street_record_s;
    so.load_step_s = o.load_step_s;
    so.battery_step_s = o.battery_step_s;
    so.stop = o.stop;
    core::TimeSeries street;
    const vehicle::StreetSummary ss = vehicle::StreetModel(v, so).Run(cycle, &street);
    s.street_wall_s = ss.wall_s;
    if (!ss.interrupted) {
      if (need_fit) {
        s.road_load = StreetFitRoadLoad(v, street);
        fitted = true;
      }
      if (o.compare_street && o.record_interval_s > 0.0) {
        const std::size_t col = street.column("P_battery_w");
        p_street.resize(street.rows());
        for (std::size_t i = 0; i < street.rows(); ++i) p_street[i] = street.at(i, col);
        s.street_battery_j = ss.energy.battery_j;
        s.street_mean_battery_power_w = ss.duration_s > 0.0 ? ss.energy.battery_j / ss.duration_s : 0.0;
        street_ok = true;
      }
    }
  }
  if (o.road_load) {
    s.road_load = *o.road_load;
    s.road_load_source = "given";
  } else if (!fitted) {
    s.road_load = DynoSetRoadLoad(v);  // also when the street run for the fit was interrupted
    s.road_load_source = "dyno-set";
  } else {
    s.road_load_source = "street-fit";
  }
  s.roller_patch_length_m = RollerPatchLength(o.lugre.patch_length_flat_m, o.geometry);
  s.roller_rr_factor = o.roller_rolling_resistance ? RollerRollingResistanceFactor(o.geometry) : 1.0;
  const RoadLoadCoefficients rls = s.road_load;
  const auto wall_start = std::chrono::steady_clock::now();  // the roller run alone
  const double patch = s.roller_patch_length_m;
  const long long steps = core::StepCount(cycle.duration_s(), h, "roller on '" + cycle.name + "'");
  s.steps = steps;
  s.duration_s = static_cast<double>(steps) * h;

  // Inertias: each driven wheel carries J_W and half the powertrain (as in the street model's
  // forward mode); the bench simulates the body mass and the undriven axle's rotating inertia.
  const double j_wheel = dl.wheel_inertia_kgm2 + dl.powertrain_inertia_at_wheels_kgm2() / 2.0;
  const double j_undriven =
      2.0 * dl.wheel_inertia_kgm2 + (dl.front_wheel_drive ? dl.axle_inertia_rear_kgm2 : dl.axle_inertia_front_kgm2);
  const double m_sim = body.mass_kg + j_undriven / (r * r);
  const double m_driver = m_sim + 2.0 * j_wheel / (r * r);  // the driver's feed-forward mass
  const double fg = body.mass_kg * body.gravity_m_s2;
  const double static_driven_load =
      fg * (dl.front_wheel_drive ? body.cg_to_rear_m : body.cg_to_front_m) / body.wheelbase_m;
  // eq. 3.3: the rear restraint unloads a front driven axle in traction and loads a rear one.
  const double transfer_per_n = (dl.front_wheel_drive ? -1.0 : 1.0) * o.restraint_height_m / body.wheelbase_m;

  vehicle::TransientTire tire(v.tire, r);
  const vehicle::MagicFormulaTable mf(v.tire);
  const double inv_c = 1.0 / v.tire.slip_stiffness();
  vehicle::RollingResistance rolling(v.rolling, v.ambient_K);
  vehicle::EnergyMeter meter(
      v, h, {.load_step_s = o.load_step_s, .battery_step_s = o.battery_step_s, .split_braking = false});
  const vehicle::BatteryStep& b = meter.battery();
  const long long load_every = meter.load_every();
  const double load_dt = static_cast<double>(load_every) * h;
  const double brake_alpha = 1.0 - std::exp(-load_dt / v.brake.pressure_time_constant_s);
  const double brake_capacity_per_pa =
      2.0 * (dl.front_wheel_drive ? v.brake.front_torque_per_pa_nm : v.brake.rear_torque_per_pa_nm);
  const double brake_per_pa = dl.front_wheel_drive ? v.brake.front_torque_per_pa_nm : v.brake.rear_torque_per_pa_nm;

  CycleCursor cursor(cycle);
  const PreviewedTrace preview(cycle, v.driver.preview_window_s);
  const long long record_every = o.record_interval_s > 0.0 ? std::max(1LL, std::llround(o.record_interval_s / h)) : 0;
  if (series != nullptr) {
    series->columns = kColumns;
    series->values.clear();
    if (record_every > 0) series->values.reserve(kColumns.size() * static_cast<std::size_t>(steps / record_every + 2));
  }
  std::vector<double> p_battery_samples;
  if (o.compare_street && record_every > 0)
    p_battery_samples.reserve(static_cast<std::size_t>(steps / record_every + 2));

  double V = cycle.SpeedAt(0.0), w = V / r, u = 0.0;  // roller surface speed, wheel speed, deflection
  double f_x = 0.0;                                   // tire-roller force, per wheel
  double f_z_axle = static_driven_load;
  double f_rr = 0.0, f_rr_flat = 0.0, rr_direction = 0.0;  // driven axle, both wheels
  double brake_pressure = 0.0, driver_integral = 0.0, m_powertrain = 0.0, brake_wheel = 0.0, motor_w = 0.0;
  double slip = 0.0, slip_sq = 0.0, speed_err_sq = 0.0;
  s.min_front_axle_load_n = static_driven_load;
  long long load_phase = 0, record_phase = 0;
  const double mu_limit = o.lugre.mu_h;

  for (long long k = 0; k < steps; ++k) {
    if (o.stop != nullptr && o.stop->requested()) {
      s.interrupted = true;
      s.steps = k;
      s.duration_s = static_cast<double>(k) * h;
      meter.Finish();
      break;
    }
    const double t = static_cast<double>(k) * h;
    const double v_ref = cursor.Speed(t);
    if (load_phase == 0) {
      const double a_ref = cursor.Acceleration(t + 0.5 * load_dt);
      const double v_surface = std::abs(r * w);
      f_rr_flat = rolling.Step(vehicle::AxleLoads{.front_n = f_z_axle, .rear_n = 0.0}, v_surface, load_dt);
      f_rr = s.roller_rr_factor * f_rr_flat;
      motor_w = ratio * w;
      const double t_max = vehicle::MaxMotorTorque(pt, motor_w);
      // Driver: the street model's PI follower with feed-forward of the bench's resistances.
      const double v_driver = preview.active() ? preview.Speed(t) : v_ref;
      const double a_driver = preview.active() ? preview.Acceleration(t + 0.5 * load_dt) : a_ref;
      const double err = v_driver - V;
      const double a_cmd = a_driver + v.driver.kp_per_s * err + v.driver.ki_per_s2 * driver_integral;
      rr_direction = std::tanh(v_surface / 0.05);  // held over the load interval
      const double m_req = (m_driver * a_cmd + rls.Force(V) + f_rr * rr_direction) * r;
      bool saturated = false;
      double brake = 0.0;
      m_powertrain = 0.0;
      if (v_ref <= 0.0 && V < 0.5 && a_ref <= 0.0) {
        brake = 0.3;  // standstill: hold on the brake
      } else if (m_req >= 0.0) {
        const double motor_t = m_req / (ratio * pt.gear_efficiency);
        const double pedal = t_max > 0.0 ? std::min(1.0, motor_t / t_max) : 0.0;
        saturated = motor_t >= t_max;
        m_powertrain = pedal * t_max * ratio * pt.gear_efficiency;
      } else {
        const double demand = -m_req;
        const double regen = std::min(demand * vehicle::RegenFactor(pt, V), t_max * ratio / pt.gear_efficiency);
        m_powertrain = -regen;
        brake = std::min(1.0, (demand - regen) / (brake_capacity_per_pa * v.brake.max_pressure_pa));
        saturated = brake >= 1.0;
      }
      if (!saturated) driver_integral += load_dt * err;
      brake_pressure += (brake * v.brake.max_pressure_pa - brake_pressure) * brake_alpha;
      brake_wheel = brake_pressure * brake_per_pa;
    }
    // Per driven wheel: powertrain, friction brake and the tire's rolling resistance on the roller.
    const double m_wheel = 0.5 * m_powertrain -
                           (brake_wheel > 0.0 ? brake_wheel * core::FrictionBrakeDirection(w) : 0.0) -
                           0.5 * f_rr * r * rr_direction;
    const double f_rls = rls.Force(V);
    const double p_wheel = m_powertrain * w;  // eq. 2.80, both wheels
    const bool record_now = record_every > 0 && record_phase == 0;
    if (record_every > 0 && ++record_phase == record_every) record_phase = 0;
    if (record_now && o.compare_street) p_battery_samples.push_back(b.power_w);
    if (series != nullptr && record_now) {
      const double mode = slip > 0.0 ? 1.0 : (slip < 0.0 ? -1.0 : 0.0);
      const double row[] = {t,
                            v_ref,
                            V,
                            w,
                            slip,
                            mode,
                            2.0 * f_x,
                            f_z_axle,
                            f_rr,
                            f_rls,
                            m_powertrain,
                            p_wheel,
                            b.power_w,
                            std::numeric_limits<double>::quiet_NaN()};
      series->values.insert(series->values.end(), std::begin(row), std::end(row));
    }
    meter.Step(p_wheel, V, motor_w, k + 1 == steps);
    if (++load_phase == load_every) load_phase = 0;
    s.rr_roller_j += f_rr * std::abs(r * w) * h;
    s.rr_flat_j += f_rr_flat * std::abs(r * w) * h;
    speed_err_sq += (V - v_ref) * (V - v_ref);
    s.max_speed_error_kmh = std::max(s.max_speed_error_kmh, std::abs(V - v_ref) * 3.6);

    // Tire force and its slope in kappa'.
    const double sigma = tire.sigma_m();
    const double kv = tire.LowSpeedDamping(V) * inv_c;
    const double kappa = u / sigma - kv * (V - r * w);  // eq. 2.28
    double force = 0.0, slope = 0.0;
    if (lugre) {
      const double fz_wheel = 0.5 * f_z_axle;  // §8.6: per wheel
      double dfdk = 0.0;
      force = fz_wheel * LugreRollerForceWithSlope(o.lugre, patch, kappa, V, r * w, o.convert_drive_slip, &dfdk);
      slope = fz_wheel * dfdk;
    } else {
      mf.Evaluate(kappa, &force, &slope);
    }
    slip = kappa;
    s.max_slip = std::max(s.max_slip, kappa);
    s.min_slip = std::min(s.min_slip, kappa);
    slip_sq += kappa * kappa;
    // Linearly implicit Euler on x = [V, w, u].
    const double inv_sigma = 1.0 / sigma;
    const double f_v = (2.0 * force - f_rls) / m_sim;
    const double f_w = (m_wheel - force * r) / j_wheel;
    const double f_u = -(V - r * w) - std::abs(V) * u * inv_sigma;
    const double drls = rls.f1_n_per_m_s + 2.0 * rls.f2_n_per_m2_s2 * std::abs(V);
    // dkappa/dV = -kv, dkappa/dw = kv r, dkappa/du = 1/sigma.
    const double jac[3][3] = {
        {(2.0 * slope * -kv - drls) / m_sim, 2.0 * slope * kv * r / m_sim, 2.0 * slope * inv_sigma / m_sim},
        {r * slope * kv / j_wheel, -r * slope * kv * r / j_wheel, -r * slope * inv_sigma / j_wheel},
        {-1.0 - (V >= 0.0 ? 1.0 : -1.0) * u * inv_sigma, r, -std::abs(V) * inv_sigma}};
    double a[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a[i][j] = (i == j ? 1.0 : 0.0) - h * jac[i][j];
    const double rhs[3] = {h * f_v, h * f_w, h * f_u};
    double dx[3];
    Solve3(a, rhs, dx);
    V = std::max(0.0, V + dx[0]);  // no reversing on a drive cycle
    w = std::max(0.0, w + dx[1]);
    u += dx[2];
    u = tire.EndOfStepWithSlip(u, V, kappa);
    f_x = force;
    // eq. 3.3 with F_rest = the driven axle's traction (the undriven wheels are not on rollers).
    const double f_rest = 2.0 * f_x;
    f_z_axle = static_driven_load + transfer_per_n * f_rest;
    s.max_restraint_force_n = std::max(s.max_restraint_force_n, f_rest);
    s.min_front_axle_load_n = std::min(s.min_front_axle_load_n, f_z_axle);
    if (std::abs(f_rest) > mu_limit * f_z_axle) ++s.traction_limit_steps;
  }

  s.energy = meter.energy();
  s.battery_j = s.energy.battery_j;
  s.mean_battery_power_w = s.duration_s > 0.0 ? s.battery_j / s.duration_s : 0.0;
  s.distance_m = meter.stats().distance_m;
  s.consumption_wh_per_km = s.distance_m > 0.0 ? s.battery_j / 3600.0 / (s.distance_m / 1000.0) : 0.0;
  s.final_soc = b.soc;
  s.meter_stats = meter.stats();
  const double n_steps = static_cast<double>(std::max(1LL, s.steps));
  s.rms_slip = std::sqrt(slip_sq / n_steps);
  s.speed_rmse_kmh = 3.6 * std::sqrt(speed_err_sq / n_steps);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (street_ok) {
    s.street_compared = true;
    s.deviation = ComparePower(p_battery_samples, p_street, s.battery_j, s.street_battery_j);
    if (series != nullptr) {
      const std::size_t nc = kColumns.size();
      for (std::size_t i = 0; i < std::min(series->rows(), p_street.size()); ++i)
        series->values[i * nc + nc - 1] = p_street[i];
    }
  }
  return s;
}

}  // namespace velbench::roller

namespace velbench::roller {

vehicle::ResultCheck CheckRollerResult(const RollerSummary& s) {
  vehicle::ResultCheck out;
  vehicle::CheckEnergyFigures(s.energy, s.meter_stats, "roller energy", out);
  for (double x : {s.battery_j, s.consumption_wh_per_km, s.final_soc, s.max_slip, s.min_slip, s.rms_slip,
                   s.speed_rmse_kmh, s.max_speed_error_kmh}) {
    if (!std::isfinite(x)) {
      out.Add("roller: a summary figure is not finite (NaN or inf)");
      break;
    }
  }
  return out;
}

}  // namespace velbench::roller
