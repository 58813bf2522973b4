// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/street_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "velbench/ode/arkode_integrator.hpp"
#include "velbench/core/flush_denormals.hpp"
#include "velbench/core/friction_brake.hpp"
#include "velbench/core/step_count.hpp"
#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/cycle_trace.hpp"
#include "velbench/vehicle/energy_meter.hpp"
#include "velbench/vehicle/magic_formula_table.hpp"
#include "velbench/vehicle/powertrain.hpp"
#include "velbench/vehicle/result_checks.hpp"
#include "velbench/vehicle/road_load.hpp"
#include "velbench/vehicle/tire.hpp"

namespace velbench::vehicle {
namespace {

using State = Eigen::Matrix<double, 5, 1>;  // [V, w_front, u_front, w_rear, u_rear]
enum { kV = 0, kWf = 1, kUf = 2, kWr = 3, kUr = 4 };

// Held inputs of one step.
struct StepInputs {
  double moment_front_nm = 0.0;  // per front wheel (drive - brake)
  double moment_rear_nm = 0.0;
  double accel_m_s2 = 0.0;  // backward: prescribed dV/dt
  double resist_n = 0.0;    // forward: F_R + F_C (held); F_A follows V
  bool forward = false;
};

// The wheel/tire (+ vehicle speed) subsystem: right-hand side and analytic Jacobian.
class WheelTireSystem {
 public:
  WheelTireSystem(const VehicleParams& v, bool forward)
      : v_(v), r_(v.driveline.wheel_radius_m), front_(v.tire, r_), rear_(v.tire, r_), mf_(v.tire) {
    const auto& d = v.driveline;
    // Forward mode: the powertrain's inertia sits on the driven wheels (the physical counterpart
    // of lambda*); backward mode keeps eq. 2.78 as printed (J_W only).
    const double pt = forward ? d.powertrain_inertia_at_wheels_kgm2() / 2.0 : 0.0;
    const double rear_axle = forward ? d.axle_inertia_rear_kgm2 / 2.0 : 0.0;
    j_front_ = d.wheel_inertia_kgm2 + (d.front_wheel_drive ? pt : rear_axle);
    j_rear_ = d.wheel_inertia_kgm2 + (d.front_wheel_drive ? rear_axle : pt);
    inv_j_[0] = 1.0 / j_front_;
    inv_j_[1] = 1.0 / j_rear_;
    inv_c_ = 1.0 / v.tire.slip_stiffness();
  }

  State Rhs(const State& x, const StepInputs& in) const {
    const double V = x[kV];
    const double ff = front_.Force(x[kUf], V, x[kWf]);
    const double fr = rear_.Force(x[kUr], V, x[kWr]);
    State dx;
    dx[kWf] = (in.moment_front_nm - ff * r_) / j_front_;
    dx[kUf] = front_.DeflectionRate(x[kUf], V, x[kWf]);
    dx[kWr] = (in.moment_rear_nm - fr * r_) / j_rear_;
    dx[kUr] = rear_.DeflectionRate(x[kUr], V, x[kWr]);
    dx[kV] = in.forward ? (2.0 * ff + 2.0 * fr - AeroDrag(v_.body, V) - in.resist_n) / v_.body.mass_kg : in.accel_m_s2;
    return dx;
  }

  // One linearly implicit Euler step, (I - h J) dx = h f, solved by blocks: each wheel's
  // (w, u) pair is a 2x2 block, coupled to the others only through V (forward mode; in backward
  // mode V is prescribed and the blocks are independent). Same result as a dense 5x5 solve.
  // In backward mode the undriven axle takes no moment and feeds nothing back (V is prescribed,
  // P_mech has no term for it), so it is solved quasi-statically as a free-rolling wheel: the
  // small slip that spins it up with the prescribed acceleration, F_x = -J_W a / r^2,
  // kappa = F_x / C_Fkappa. Its transient (milliseconds) does not reach any output.
  void StepFixed(State& x, const StepInputs& in, double h) {
    const double V = x[kV];
    const double c = v_.tire.slip_stiffness();
    const double m = v_.body.mass_kg;
    double f_v = in.forward ? -(AeroDrag(v_.body, V) + in.resist_n) / m : in.accel_m_s2;
    double j_vv =
        in.forward ? -v_.body.air_density_kg_m3 * v_.body.frontal_area_m2 * v_.body.drag_coefficient * std::abs(V) / m
                   : 0.0;
    struct Block {
      double y0, y1, z0, z1, d0, d1;
      int w, u;
    };
    Block blocks[2];
    const TransientTire* tires[2] = {&front_, &rear_};
    const double moments[2] = {in.moment_front_nm, in.moment_rear_nm};
    const double inertia[2] = {j_front_, j_rear_};
    (void)c;
    const int idx[2][2] = {{kWf, kUf}, {kWr, kUr}};
    const int undriven = v_.driveline.front_wheel_drive ? 1 : 0;
    int n_blocks = 0;
    for (int i = 0; i < 2; ++i) {
      const TransientTire& t = *tires[i];
      const int w = idx[i][0], u = idx[i][1];
      if (!in.forward) {
        // Backward: both axles quasi-static (see QuasiStaticSlip).
        const double kappa = i == undriven ? -inertia[i] * in.accel_m_s2 / (r_ * r_) * inv_c_
                                           : QuasiStaticSlip(i, moments[i], inertia[i], in.accel_m_s2);
        const double v_next = V + h * in.accel_m_s2;
        x[w] = v_next * (1.0 + kappa) / r_;
        x[u] = kappa * t.sigma_m();
        kappa_[i] = kappa;
        continue;
      }
      const double kv = t.LowSpeedDamping(V) * inv_c_, inv_sigma = 1.0 / t.sigma_m();
      double force = 0.0, slope = 0.0;
      kappa_[i] = x[u] * inv_sigma - kv * (V - r_ * x[w]);  // eq. 2.28
      mf_.Evaluate(kappa_[i], &force, &slope);
      const double inv_j = inv_j_[i];
      const double f_w = (moments[i] - force * r_) * inv_j;
      const double f_u = -(V - r_ * x[w]) - std::abs(V) * x[u] * inv_sigma;
      const double j_ww = -r_ * slope * kv * r_ * inv_j, j_wu = -r_ * slope * inv_sigma * inv_j;
      const double j_wv = r_ * slope * kv * inv_j;
      const double j_uw = r_, j_uu = -std::abs(V) * inv_sigma, j_uv = -1.0 - (V >= 0.0 ? 1.0 : -1.0) * x[u] * inv_sigma;
      // A = I - h J_block, b = h f, cvec = -h dJ/dV; y = A^-1 b, z = A^-1 cvec.
      const double a00 = 1.0 - h * j_ww, a01 = -h * j_wu, a10 = -h * j_uw, a11 = 1.0 - h * j_uu;
      const double inv_det = 1.0 / (a00 * a11 - a01 * a10);
      const double b0 = h * f_w, b1 = h * f_u, c0 = -h * j_wv, c1 = -h * j_uv;
      Block& bl = blocks[n_blocks++];
      bl.w = w;
      bl.u = u;
      bl.y0 = (a11 * b0 - a01 * b1) * inv_det;
      bl.y1 = (a00 * b1 - a10 * b0) * inv_det;
      bl.z0 = (a11 * c0 - a01 * c1) * inv_det;
      bl.z1 = (a00 * c1 - a10 * c0) * inv_det;
      bl.d0 = bl.d1 = 0.0;
      if (in.forward) {
        f_v += 2.0 * force / m;
        j_vv += -2.0 * slope * kv / m;
        bl.d0 = -h * 2.0 * slope * kv * r_ / m;  // -h dV'/dw
        bl.d1 = -h * 2.0 * slope * inv_sigma / m;
      }
    }
    double num = h * f_v, den = 1.0 - h * j_vv;
    for (int i = 0; i < n_blocks; ++i) {
      num -= blocks[i].d0 * blocks[i].y0 + blocks[i].d1 * blocks[i].y1;
      den -= blocks[i].d0 * blocks[i].z0 + blocks[i].d1 * blocks[i].z1;
    }
    const double dv = in.forward ? num / den : h * in.accel_m_s2;  // backward: V is prescribed
    x[kV] += dv;
    for (int i = 0; i < n_blocks; ++i) {
      x[blocks[i].w] += blocks[i].y0 - blocks[i].z0 * dv;
      x[blocks[i].u] += blocks[i].y1 - blocks[i].z1 * dv;
    }
    have_step_slip_ = true;
    quasi_static_undriven_ = !in.forward;
  }

  // Backward mode, driven axle: the slip at which the tire transmits what the prescribed motion
  // needs, J_W w' = M - F_x r with w' = a / r, on the rising branch of the Magic Formula (Newton
  // on the table, bisection as the safeguard). Beyond the tire's peak the slip holds the peak and
  // the step counts as beyond the friction limit. Solved once per held (moment, acceleration).
  double QuasiStaticSlip(int i, double moment_nm, double inertia_kgm2, double accel_m_s2) {
    if (moment_nm == qs_moment_[i] && accel_m_s2 == qs_accel_[i]) {
      beyond_friction_ = beyond_friction_ || qs_beyond_[i];
      return qs_kappa_[i];
    }
    const MagicFormulaCurve& curve = mf_.curve();
    const double force = (moment_nm - inertia_kgm2 * accel_m_s2 / r_) / r_;
    const double k_peak = curve.peak_slip();
    double kappa = 0.0;
    const bool beyond = std::isfinite(k_peak) && std::abs(force) >= curve.peak_force_n();
    if (beyond) {
      kappa = std::copysign(k_peak, force);
    } else {
      double lo = std::isfinite(k_peak) ? -k_peak : -1e3, hi = -lo;
      kappa = std::clamp(force * inv_c_, lo, hi);
      for (int it = 0; it < 60; ++it) {
        double f = 0.0, df = 0.0;
        mf_.Evaluate(kappa, &f, &df);
        const double err = f - force;
        if (std::abs(err) <= 1e-9 * v_.tire.D_x_n) break;
        (err > 0.0 ? hi : lo) = kappa;
        const double newton = df > 0.0 ? kappa - err / df : 0.5 * (lo + hi);
        kappa = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
      }
    }
    qs_moment_[i] = moment_nm;
    qs_accel_[i] = accel_m_s2;
    qs_kappa_[i] = kappa;
    qs_beyond_[i] = beyond;
    beyond_friction_ = beyond_friction_ || beyond;
    return kappa;
  }
  /// True once per step in which a driven wheel needed more than the tire's peak force.
  bool TakeBeyondFriction() {
    const bool b = beyond_friction_;
    beyond_friction_ = false;
    return b;
  }

  void EndOfStep(State& x) {
    if (have_step_slip_) {  // the fixed-step path: reuse the slip of the step
      // The quasi-steady undriven axle of the backward mode has no relaxation state to update.
      const int skip = quasi_static_undriven_ ? (v_.driveline.front_wheel_drive ? 1 : 0) : -1;
      if (skip != 0) x[kUf] = front_.EndOfStepWithSlip(x[kUf], x[kV], kappa_[0]);
      if (skip != 1) x[kUr] = rear_.EndOfStepWithSlip(x[kUr], x[kV], kappa_[1]);
      have_step_slip_ = false;
      return;
    }
    x[kUf] = front_.EndOfStep(x[kUf], x[kV], x[kWf]);
    x[kUr] = rear_.EndOfStep(x[kUr], x[kV], x[kWr]);
  }

  double front_slip() const { return front_.slip(); }
  /// Forward mode: a tire's slip beyond its peak (sliding: locked or spinning).
  bool AnyTireSliding() const { return mf_.curve().BeyondPeak(front_.slip()) || mf_.curve().BeyondPeak(rear_.slip()); }
  double j_front() const { return j_front_; }
  double j_rear() const { return j_rear_; }

 private:
  const VehicleParams& v_;
  double r_;
  TransientTire front_, rear_;
  MagicFormulaTable mf_;
  double j_front_ = 0.0, j_rear_ = 0.0;
  double kappa_[2] = {0.0, 0.0};  // slip at the start of the current fixed step
  double inv_j_[2] = {0.0, 0.0}, inv_c_ = 0.0;
  bool have_step_slip_ = false;
  bool quasi_static_undriven_ = false;
  double qs_moment_[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double qs_accel_[2] = {0.0, 0.0}, qs_kappa_[2] = {0.0, 0.0};
  bool qs_beyond_[2] = {false, false};
  bool beyond_friction_ = false;
};

const std::vector<std::string> kColumns = {"t_s",
                                           "v_ref_m_s",
                                           "v_m_s",
                                           "a_m_s2",
                                           "F_drive_n",
                                           "F_aero_n",
                                           "F_roll_n",
                                           "F_grade_n",
                                           "M_wheels_nm",
                                           "omega_front_rad_s",
                                           "omega_rear_rad_s",
                                           "slip_front",
                                           "P_wheel_w",
                                           "P_battery_w",
                                           "motor_speed_rpm",
                                           "motor_torque_nm",
                                           "battery_voltage_v",
                                           "battery_current_a",
                                           "soc",
                                           "battery_temperature_K",
                                           "tire_temperature_front_K",
                                           "pedal",
                                           "brake",
                                           "brake_pressure_pa"};

}  // namespace

double StreetSummary::BalanceResidual() const { return EnergyBalanceResidual(energy); }

StreetModel::StreetModel(const VehicleParams& vehicle, const StreetOptions& options) : v_(vehicle), o_(options) {
  if (!(o_.step_s > 0.0) || o_.step_s > 1.0) throw std::invalid_argument("street model step must be in (0, 1] s");
  if (o_.record_interval_s < 0.0) throw std::invalid_argument("record interval must be >= 0");
}

StreetSummary StreetModel::Run(const io::DriveCycle& cycle, core::TimeSeries* series) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const core::ScopedFlushDenormals flush_denormals;  // a braked stop decays to subnormals
  const bool forward = o_.mode == StreetOptions::Mode::kForward;
  const double h = o_.step_s;
  const auto& body = v_.body;
  const auto& dl = v_.driveline;
  const auto& pt = v_.powertrain;
  const double r = dl.wheel_radius_m;
  const double ratio = dl.total_ratio();
  const double lambda = RotationalMassFactor(body, dl);

  WheelTireSystem wheels(v_, forward);
  RollingResistance rolling(v_.rolling, v_.ambient_K);
  std::unique_ptr<ode::ArkodeIntegrator> ode;
  StepInputs in;
  if (o_.wheel_integrator == StreetOptions::WheelIntegrator::kArkode) {
    ode::ArkodeOptions opt;
    opt.method = ode::ArkodeOptions::Method::kImplicit;
    opt.relative_tolerance = 1e-8;
    opt.absolute_tolerance = 1e-9;
    ode = std::make_unique<ode::ArkodeIntegrator>(
        5, [&](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx = wheels.Rhs(State(x), in); }, opt);
  }

  StreetSummary s;
  s.vehicle = v_.name;
  s.cycle = cycle.name;
  s.mode = forward ? "forward" : "backward";
  s.step_s = h;
  s.initial_soc = v_.initial_soc;
  s.cycle_distance_m = cycle.DistanceM();
  const long long steps = core::StepCount(cycle.duration_s(), h, "street model on '" + cycle.name + "'");
  s.steps = steps;
  s.duration_s = static_cast<double>(steps) * h;

  CycleCursor cursor(cycle);
  const PreviewedTrace preview(cycle, forward ? v_.driver.preview_window_s : 0.0);
  if (o_.references != nullptr) {
    core::RequireFitsInMemory(6.0 * sizeof(double) * static_cast<double>(steps),
                              "street references for '" + cycle.name + "'");
    ReferenceTrace& trace = *o_.references;
    trace = ReferenceTrace{};
    trace.step_s = h;
    for (auto* v : {&trace.omega_driven_rad_s, &trace.powertrain_moment_nm, &trace.brake_moment_nm, &trace.speed_m_s,
                    &trace.pedal, &trace.soc}) {
      v->reserve(static_cast<std::size_t>(steps));
    }
  }
  State x = State::Zero();
  x[kV] = cycle.SpeedAt(0.0);
  x[kWf] = x[kWr] = x[kV] / r;
  const double fric_total_per_pa = 2.0 * (v_.brake.front_torque_per_pa_nm + v_.brake.rear_torque_per_pa_nm);
  double brake_pressure = 0.0, driver_integral = 0.0;
  const double lambda_fwd = 1.0 + 2.0 * (wheels.j_front() + wheels.j_rear()) / (body.mass_kg * r * r);
  const long long check_every = std::max(1LL, std::llround(0.1 / h));  // tolerance check at 10 Hz
  const long long record_every = o_.record_interval_s > 0.0 ? std::max(1LL, std::llround(o_.record_interval_s / h)) : 0;
  if (series != nullptr) {
    series->columns = kColumns;
    series->values.clear();
    if (record_every > 0) series->values.reserve(kColumns.size() * static_cast<std::size_t>(steps / record_every + 2));
  }
  EnergyMeter meter(v_, h,
                    {.load_step_s = o_.load_step_s, .battery_step_s = o_.battery_step_s, .split_braking = !forward});
  const BatteryStep& b = meter.battery();
  double friction_brake_j = 0.0;

  // Multi-rate: the wheel/tire states every step; the resistances, the driver and the loss
  // chain every `load_every` steps on held values (they change on the time scale of the cycle's
  // 1 s samples), booked with the mean wheel power of the interval so the energy stays exact.
  const long long load_every = meter.load_every();
  const double load_dt = static_cast<double>(load_every) * h;
  const double brake_alpha_load = 1.0 - std::exp(-load_dt / v_.brake.pressure_time_constant_s);
  if (o_.motor_model != nullptr && std::abs(o_.motor_model->sample_period_s() - load_dt) > 1e-12) {
    char buf[160];  // %.17g: shortest enough to tell 1e-09 from 0.01 (std::to_string printed 0.000000)
    std::snprintf(buf, sizeof buf,
                  "street model: the motor-moment model's sample period (%.17g s) must equal load_step_s (%.17g s)",
                  o_.motor_model->sample_period_s(), load_dt);
    throw std::invalid_argument(buf);
  }
  double v_ref = 0.0, a_ref = 0.0, f_roll = 0.0, f_aero = 0.0, f_grade = 0.0;
  double m_powertrain = 0.0, pedal = 0.0, brake = 0.0, f_drive = 0.0, brake_front = 0.0, brake_rear = 0.0;
  double motor_w = 0.0, m_drive_front = 0.0, m_drive_rear = 0.0, p_wheel = 0.0;
  const auto oppose = core::FrictionBrakeDirection;

  // Countdowns instead of k % n: a 64-bit division per check costs more than the tire step.
  long long load_phase = 0, record_phase = 0, check_phase = 0;
  for (long long k = 0; k < steps; ++k) {
    if (o_.stop != nullptr && o_.stop->requested()) {
      s.interrupted = true;
      s.steps = k;
      s.duration_s = static_cast<double>(k) * h;
      // Book the open intervals so that the balance still closes for the part that ran.
      meter.Finish();
      break;
    }
    core::ReportProgress(o_.progress, k, steps);
    const double t = static_cast<double>(k) * h;
    const double V = x[kV];
    if (load_phase == 0) {
      v_ref = cursor.Speed(t);
      a_ref = cursor.Acceleration(t + 0.5 * load_dt);  // the cycle interval this block lies in
      const double slope = cursor.Slope(t);
      const AxleLoads loads = StraightAxleLoads(body, forward ? 0.0 : a_ref, slope);
      f_roll = rolling.Step(loads, V, load_dt);
      f_aero = AeroDrag(body, V);
      f_grade = GradeResistance(body, slope);
      pedal = brake = 0.0;
      brake_front = brake_rear = 0.0;
      motor_w = ratio * (dl.front_wheel_drive ? x[kWf] : x[kWr]);
      const double t_max = MaxMotorTorque(pt, motor_w);
      if (!forward) {
        f_drive = f_aero + f_roll + f_grade + body.mass_kg * lambda * a_ref;  // eq. 2.2
        m_powertrain = f_drive * r;
        const double limit = t_max * ratio * (m_powertrain >= 0.0 ? pt.gear_efficiency : 1.0 / pt.gear_efficiency);
        if (std::abs(m_powertrain) > limit) s.motor_limited_steps += load_every;
      } else {
        // Driver: PI on the speed error with feed-forward of the reference acceleration and the
        // resistances; integral frozen while a pedal is saturated.
        const double v_driver = preview.active() ? preview.Speed(t) : v_ref;
        const double a_driver = preview.active() ? preview.Acceleration(t + 0.5 * load_dt) : a_ref;
        const double err = v_driver - V;
        const double a_cmd = a_driver + v_.driver.kp_per_s * err + v_.driver.ki_per_s2 * driver_integral;
        f_drive = body.mass_kg * lambda_fwd * a_cmd + f_aero + f_roll + f_grade;
        const double m_req = f_drive * r;
        bool saturated = false;
        m_powertrain = 0.0;
        if (o_.motor_model != nullptr) {
          // Level 3: the driver's pedal goes through the identified model; the friction brakes
          // take what its regeneration does not.
          const double motor_t = m_req >= 0.0 ? m_req / (ratio * pt.gear_efficiency) : 0.0;
          pedal = t_max > 0.0 ? std::min(1.0, motor_t / t_max) : 0.0;
          saturated = motor_t >= t_max;
          const double me = o_.motor_model->Step(pedal, V, dl.front_wheel_drive ? x[kWf] : x[kWr]);
          m_powertrain = me >= 0.0 ? me * ratio * pt.gear_efficiency : me * ratio / pt.gear_efficiency;
          if (v_ref <= 0.0 && V < 0.5 && a_ref <= 0.0) {
            brake = 0.3;
          } else if (m_req < 0.0) {
            brake = std::min(1.0, std::max(0.0, -m_req + std::min(0.0, m_powertrain)) /
                                      (fric_total_per_pa * v_.brake.max_pressure_pa));
            saturated = brake >= 1.0;
          }
        } else if (v_ref <= 0.0 && V < 0.5 && a_ref <= 0.0) {
          brake = 0.3;  // standstill: hold the car on the brake
        } else if (m_req >= 0.0) {
          const double motor_t = m_req / (ratio * pt.gear_efficiency);
          pedal = t_max > 0.0 ? std::min(1.0, motor_t / t_max) : 0.0;
          saturated = motor_t >= t_max;
          m_powertrain = pedal * t_max * ratio * pt.gear_efficiency;
        } else {
          const double demand = -m_req;
          const double regen_cap = t_max * ratio / pt.gear_efficiency;
          const double regen = std::min(demand * RegenFactor(pt, V), regen_cap);
          m_powertrain = -regen;
          brake = std::min(1.0, (demand - regen) / (fric_total_per_pa * v_.brake.max_pressure_pa));
          saturated = brake >= 1.0;
        }
        if (!saturated) driver_integral += load_dt * err;
        if (pedal >= 1.0) s.motor_limited_steps += load_every;
        brake_pressure += (brake * v_.brake.max_pressure_pa - brake_pressure) * brake_alpha_load;
        brake_front = brake_pressure * v_.brake.front_torque_per_pa_nm;
        brake_rear = brake_pressure * v_.brake.rear_torque_per_pa_nm;
        // Rolling resistance only opposes motion: at standstill it is a reaction, not a force
        // that would push the car backwards (smoothed over 0.05 m/s).
        in.resist_n = f_roll * std::tanh(V / 0.05) + f_grade;
      }
      m_drive_front = dl.front_wheel_drive ? m_powertrain / 2.0 : 0.0;
      m_drive_rear = dl.front_wheel_drive ? 0.0 : m_powertrain / 2.0;
      in.accel_m_s2 = a_ref;
      in.forward = forward;
    }
    in.moment_front_nm = brake_front > 0.0 ? m_drive_front - brake_front * oppose(x[kWf]) : m_drive_front;
    in.moment_rear_nm = brake_rear > 0.0 ? m_drive_rear - brake_rear * oppose(x[kWr]) : m_drive_rear;

    if (o_.references != nullptr) {
      ReferenceTrace& trace = *o_.references;
      const bool fwd_axle = dl.front_wheel_drive;
      trace.omega_driven_rad_s.push_back(fwd_axle ? x[kWf] : x[kWr]);
      trace.powertrain_moment_nm.push_back(m_powertrain);
      trace.brake_moment_nm.push_back(2.0 * (fwd_axle ? brake_front : brake_rear));
      trace.speed_m_s.push_back(V);
      trace.pedal.push_back(pedal);
      trace.soc.push_back(b.soc);
    }
    // Power at the wheels (eq. 2.80), accumulated over the load interval.
    p_wheel = 2.0 * (m_drive_front * x[kWf] + m_drive_rear * x[kWr]);
    meter.Step(p_wheel, V, motor_w, k + 1 == steps);
    if (++load_phase == load_every) load_phase = 0;
    if (brake_front > 0.0 || brake_rear > 0.0) {
      friction_brake_j += 2.0 * (brake_front * std::abs(x[kWf]) + brake_rear * std::abs(x[kWr])) * h;
    }

    const bool record_now = record_every > 0 && record_phase == 0;
    if (record_every > 0 && ++record_phase == record_every) record_phase = 0;
    if (series != nullptr && record_now) {
      const double row[] = {t,
                            v_ref,
                            V,
                            forward ? 0.0 : a_ref,
                            f_drive,
                            f_aero,
                            f_roll,
                            f_grade,
                            m_powertrain,
                            x[kWf],
                            x[kWr],
                            wheels.front_slip(),
                            p_wheel,
                            b.power_w,
                            motor_w * 60.0 / (2.0 * std::numbers::pi),
                            m_powertrain / ratio,
                            b.voltage_v,
                            b.current_a,
                            b.soc,
                            b.temperature_K,
                            rolling.temperature_K(0),
                            pedal,
                            brake,
                            brake_pressure};
      series->values.insert(series->values.end(), std::begin(row), std::end(row));
    }
    const bool check_now = check_phase == 0;
    if (++check_phase == check_every) check_phase = 0;
    if (forward && check_now) {
      // Regulation tolerance: within 2 km/h of the reference anywhere in +-1 s.
      double lo = 1e300, hi = -1e300;
      for (int j = -10; j <= 10; ++j) {
        const double vr = cycle.SpeedAt(t + 0.1 * j);
        lo = std::min(lo, vr);
        hi = std::max(hi, vr);
      }
      const double tol = 2.0 / 3.6;
      if (V < lo - tol || V > hi + tol) ++s.tolerance_violations;
      s.max_speed_error_kmh = std::max(s.max_speed_error_kmh, std::abs(V - cursor.Speed(t)) * 3.6);
    }

    // Wheel/tire (+ vehicle) states over the step.
    if (ode && forward) {  // backward: the wheels are quasi-static, nothing stiff to integrate
      ode->Reset(t, x);
      x = ode->AdvanceTo(t + h);
    } else {
      wheels.StepFixed(x, in, h);
    }
    if (!forward) x[kV] = cursor.Speed(t + h);  // exact: V is linear within the step
    if (forward && x[kV] < 0.0) x[kV] = 0.0;    // no reversing on a drive cycle
    if (forward) {
      x[kWf] = std::max(0.0, x[kWf]);
      x[kWr] = std::max(0.0, x[kWr]);
    }
    wheels.EndOfStep(x);
    if (forward ? wheels.AnyTireSliding() : wheels.TakeBeyondFriction()) ++s.friction_limit_steps;
  }
  s.energy = meter.energy();
  s.energy.friction_brake_j = friction_brake_j;
  const EnergyMeterStats& st = meter.stats();
  s.distance_m = st.distance_m;
  s.min_voltage_v = st.min_voltage_v;
  s.max_voltage_v = st.max_voltage_v;
  s.min_current_a = st.min_current_a;
  s.max_current_a = st.max_current_a;
  s.voltage_limited_steps = st.voltage_limited_intervals;
  s.motor_limited_steps += st.regen_limited_intervals * load_every;
  s.final_soc = b.soc;
  s.min_soc = st.min_soc;
  s.max_soc = st.max_soc;
  s.tire_peak_force_n = MagicFormulaCurve(v_.tire).peak_force_n();
  const StreetEnergy& e = s.energy;
  s.consumption_wh_per_km = s.distance_m > 0.0 ? e.battery_j / 3600.0 / (s.distance_m / 1000.0) : 0.0;
  s.regen_share = RegenShare(e);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return s;
}

}  // namespace velbench::vehicle
