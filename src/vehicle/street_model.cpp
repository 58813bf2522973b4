// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/street_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "velbench/core/flush_denormals.hpp"
#include "velbench/core/step_count.hpp"
#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/cycle_driver.hpp"
#include "velbench/vehicle/cycle_trace.hpp"
#include "velbench/vehicle/energy_meter.hpp"
#include "velbench/vehicle/longitudinal_vehicle.hpp"
#include "velbench/vehicle/powertrain.hpp"
#include "velbench/vehicle/result_checks.hpp"
#include "velbench/vehicle/tire.hpp"

namespace velbench::vehicle {
namespace {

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

// What a load interval holds for its steps: the reference, the demand and the moments.
struct HeldLoads {
  double v_ref = 0.0, a_ref = 0.0, f_drive = 0.0;
  double m_powertrain = 0.0, pedal = 0.0, brake = 0.0, brake_pressure = 0.0;
  double brake_front = 0.0, brake_rear = 0.0;  // friction brakes, per wheel
  double motor_w = 0.0, m_drive_front = 0.0, m_drive_rear = 0.0;
};

// One run of the street model over a cycle: the cycle, the driver (forward mode), the powertrain
// and the brakes around the vehicle (LongitudinalVehicle), stepped at the model step, and the
// energy booking. Multi-rate: the wheel/tire states every step; the resistances, the driver and
// the loss chain every `load_every_` steps on held values (they change on the time scale of the
// cycle's 1 s samples), booked with the mean wheel power of the interval so the energy stays exact.
class StreetRun {
 public:
  StreetRun(const VehicleParams& v, const StreetOptions& o, const io::DriveCycle& cycle, core::TimeSeries* series);
  StreetSummary Run();

 private:
  void StartOutputs();
  void UpdateLoads(double t, double v);
  void BackwardDemand(double t_max);
  void ForwardDemand(double t, double v, double t_max);
  PedalCommand MotorModelPedals(double m_req, double t_max, double v, bool standstill);
  void AppendReferences(double v);
  void Record(double t, double v);
  void CheckTolerance(double t, double v);
  void Finish();

  const VehicleParams& v_;
  const StreetOptions& o_;
  const io::DriveCycle& cycle_;
  core::TimeSeries* series_;
  const bool forward_;
  const double h_, r_, ratio_;
  LongitudinalVehicle car_;
  StreetSummary s_;
  const long long steps_;
  CycleCursor cursor_;
  EnergyMeter meter_;
  const long long load_every_;
  const double load_dt_;
  std::optional<CycleDriver> driver_;  // forward mode
  const long long check_every_;        // the tolerance check at 10 Hz
  const long long record_every_;
  HeldLoads l_;
  double p_wheel_ = 0.0, friction_brake_j_ = 0.0;
};

StreetRun::StreetRun(const VehicleParams& v, const StreetOptions& o, const io::DriveCycle& cycle,
                     core::TimeSeries* series)
    : v_(v),
      o_(o),
      cycle_(cycle),
      series_(series),
      forward_(o.mode == StreetOptions::Mode::kForward),
      h_(o.step_s),
      r_(v.driveline.wheel_radius_m),
      ratio_(v.driveline.total_ratio()),
      car_(v,
           {.wheels = forward_ ? WheelModel::kTransientSlip : WheelModel::kQuasiStatic,
            .integrator = o.wheel_integrator},
           cycle.SpeedAt(0.0)),
      steps_(core::StepCount(cycle.duration_s(), h_, "street model on '" + cycle.name + "'")),
      cursor_(cycle),
      meter_(v, h_, {.load_step_s = o.load_step_s, .battery_step_s = o.battery_step_s, .split_braking = !forward_}),
      load_every_(meter_.load_every()),
      load_dt_(static_cast<double>(load_every_) * h_),
      check_every_(std::max(1LL, std::llround(0.1 / h_))),
      record_every_(o.record_interval_s > 0.0 ? std::max(1LL, std::llround(o.record_interval_s / h_)) : 0) {
  s_.vehicle = v.name;
  s_.cycle = cycle.name;
  s_.mode = forward_ ? "forward" : "backward";
  s_.step_s = h_;
  s_.initial_soc = v.initial_soc;
  s_.cycle_distance_m = cycle.DistanceM();
  s_.steps = steps_;
  s_.duration_s = static_cast<double>(steps_) * h_;
  StartOutputs();
  if (forward_) {
    driver_.emplace(v, cycle, load_dt_, 2.0 * (v.brake.front_torque_per_pa_nm + v.brake.rear_torque_per_pa_nm));
  }
  if (o.motor_model != nullptr && std::abs(o.motor_model->sample_period_s() - load_dt_) > 1e-12) {
    char buf[160];  // %.17g: shortest enough to tell 1e-09 from 0.01 (std::to_string printed 0.000000)
    std::snprintf(buf, sizeof buf,
                  "street model: the motor-moment model's sample period (%.17g s) must equal load_step_s (%.17g s)",
                  o.motor_model->sample_period_s(), load_dt_);
    throw std::invalid_argument(buf);
  }
}

void StreetRun::StartOutputs() {
  if (o_.references != nullptr) {
    core::RequireFitsInMemory(6.0 * sizeof(double) * static_cast<double>(steps_),
                              "street references for '" + cycle_.name + "'");
    ReferenceTrace& trace = *o_.references;
    trace = ReferenceTrace{};
    trace.step_s = h_;
    for (auto* v : {&trace.omega_driven_rad_s, &trace.powertrain_moment_nm, &trace.brake_moment_nm, &trace.speed_m_s,
                    &trace.pedal, &trace.soc}) {
      v->reserve(static_cast<std::size_t>(steps_));
    }
  }
  if (series_ != nullptr) {
    series_->columns = kColumns;
    series_->values.clear();
    if (record_every_ > 0) {
      series_->values.reserve(kColumns.size() * static_cast<std::size_t>(steps_ / record_every_ + 2));
    }
  }
}

StreetSummary StreetRun::Run() {
  // Countdowns instead of k % n: a 64-bit division per check costs more than the tire step.
  long long load_phase = 0, record_phase = 0, check_phase = 0;
  for (long long k = 0; k < steps_; ++k) {
    if (o_.stop != nullptr && o_.stop->requested()) {
      s_.interrupted = true;
      s_.steps = k;
      s_.duration_s = static_cast<double>(k) * h_;
      meter_.Finish();  // book the open intervals so that the balance still closes for the part that ran
      break;
    }
    core::ReportProgress(o_.progress, k, steps_);
    const double t = static_cast<double>(k) * h_;
    const double V = car_.speed_m_s();
    if (load_phase == 0) UpdateLoads(t, V);
    if (o_.references != nullptr) AppendReferences(V);
    const double w_front = car_.front_wheel_speed_rad_s(), w_rear = car_.rear_wheel_speed_rad_s();
    // Power at the wheels (eq. 2.80), accumulated over the load interval.
    p_wheel_ = 2.0 * (l_.m_drive_front * w_front + l_.m_drive_rear * w_rear);
    meter_.Step(p_wheel_, V, l_.motor_w, k + 1 == steps_);
    if (++load_phase == load_every_) load_phase = 0;
    if (l_.brake_front > 0.0 || l_.brake_rear > 0.0) {
      friction_brake_j_ += 2.0 * (l_.brake_front * std::abs(w_front) + l_.brake_rear * std::abs(w_rear)) * h_;
    }
    const bool record_now = record_every_ > 0 && record_phase == 0;
    if (record_every_ > 0 && ++record_phase == record_every_) record_phase = 0;
    if (series_ != nullptr && record_now) Record(t, V);
    const bool check_now = check_phase == 0;
    if (++check_phase == check_every_) check_phase = 0;
    if (forward_ && check_now) CheckTolerance(t, V);

    // The vehicle over the step (per axle: both wheels).
    LongitudinalInputs in{.drive_moment_nm = l_.m_powertrain,
                          .brake_front_nm = 2.0 * l_.brake_front,
                          .brake_rear_nm = 2.0 * l_.brake_rear,
                          .accel_m_s2 = l_.a_ref};
    if (!forward_) in.end_speed_m_s = cursor_.Speed(t + h_);  // exact: V is linear within the step
    car_.Step(in, h_);
    if (car_.beyond_friction_limit()) ++s_.friction_limit_steps;
  }
  Finish();
  return s_;
}

void StreetRun::UpdateLoads(double t, double v) {
  l_.v_ref = cursor_.Speed(t);
  l_.a_ref = cursor_.Acceleration(t + 0.5 * load_dt_);  // the cycle interval this block lies in
  const double slope = cursor_.Slope(t);
  car_.UpdateRoadLoad(slope, forward_ ? 0.0 : l_.a_ref, load_dt_);
  l_.pedal = l_.brake = 0.0;
  l_.brake_front = l_.brake_rear = 0.0;
  l_.motor_w = ratio_ * car_.driven_wheel_speed_rad_s();
  const double t_max = MaxMotorTorque(v_.powertrain, l_.motor_w);
  if (forward_) {
    ForwardDemand(t, v, t_max);
  } else {
    BackwardDemand(t_max);
  }
  const bool fwd = v_.driveline.front_wheel_drive;
  l_.m_drive_front = fwd ? l_.m_powertrain / 2.0 : 0.0;
  l_.m_drive_rear = fwd ? 0.0 : l_.m_powertrain / 2.0;
}

// Backward: the cycle's speed and acceleration give the drive force (eq. 2.2 inverted).
void StreetRun::BackwardDemand(double t_max) {
  const auto& pt = v_.powertrain;
  l_.f_drive = car_.RequiredDriveForce(l_.a_ref);
  l_.m_powertrain = l_.f_drive * r_;
  const double limit = t_max * ratio_ * (l_.m_powertrain >= 0.0 ? pt.gear_efficiency : 1.0 / pt.gear_efficiency);
  if (std::abs(l_.m_powertrain) > limit) s_.motor_limited_steps += load_every_;
}

// Forward: the driver's demand with feed-forward of the transient model's inertia and the road
// load, through the physical pedal map (or level 3's identified motor model) and the brakes.
void StreetRun::ForwardDemand(double t, double v, double t_max) {
  const RoadLoad& road = car_.road_load();
  const double a_cmd = driver_->Demand(t, l_.v_ref, l_.a_ref, v);
  l_.f_drive = v_.body.mass_kg * car_.mass_factor() * a_cmd + road.aero_n + road.rolling_n + road.grade_n;
  const double m_req = l_.f_drive * r_;
  const bool standstill = CycleDriver::Standstill(l_.v_ref, l_.a_ref, v);
  const PedalCommand c = o_.motor_model != nullptr ? MotorModelPedals(m_req, t_max, v, standstill)
                                                   : driver_->Pedals(m_req, t_max, v, standstill);
  l_.pedal = c.pedal;
  l_.brake = c.brake;
  l_.m_powertrain = c.powertrain_moment_nm;
  if (c.pedal >= 1.0) s_.motor_limited_steps += load_every_;
  l_.brake_pressure = driver_->EndInterval(c.saturated, c.brake);
  l_.brake_front = l_.brake_pressure * v_.brake.front_torque_per_pa_nm;
  l_.brake_rear = l_.brake_pressure * v_.brake.rear_torque_per_pa_nm;
}

// Level 3: the driver's pedal goes through the identified model; the friction brakes take what
// its regeneration does not.
PedalCommand StreetRun::MotorModelPedals(double m_req, double t_max, double v, bool standstill) {
  const auto& pt = v_.powertrain;
  PedalCommand c;
  const double motor_t = m_req >= 0.0 ? m_req / (ratio_ * pt.gear_efficiency) : 0.0;
  c.pedal = t_max > 0.0 ? std::min(1.0, motor_t / t_max) : 0.0;
  c.saturated = motor_t >= t_max;
  const double me = o_.motor_model->Step(c.pedal, v, car_.driven_wheel_speed_rad_s());
  c.powertrain_moment_nm = me >= 0.0 ? me * ratio_ * pt.gear_efficiency : me * ratio_ / pt.gear_efficiency;
  if (standstill) {
    c.brake = 0.3;
  } else if (m_req < 0.0) {
    c.brake =
        std::min(1.0, std::max(0.0, -m_req + std::min(0.0, c.powertrain_moment_nm)) / driver_->brake_capacity_nm());
    c.saturated = c.brake >= 1.0;
  }
  return c;
}

void StreetRun::AppendReferences(double v) {
  ReferenceTrace& trace = *o_.references;
  trace.omega_driven_rad_s.push_back(car_.driven_wheel_speed_rad_s());
  trace.powertrain_moment_nm.push_back(l_.m_powertrain);
  trace.brake_moment_nm.push_back(2.0 * (v_.driveline.front_wheel_drive ? l_.brake_front : l_.brake_rear));
  trace.speed_m_s.push_back(v);
  trace.pedal.push_back(l_.pedal);
  trace.soc.push_back(meter_.battery().soc);
}

void StreetRun::Record(double t, double v) {
  const RoadLoad& road = car_.road_load();
  const BatteryStep& b = meter_.battery();
  const double row[] = {t,
                        l_.v_ref,
                        v,
                        forward_ ? 0.0 : l_.a_ref,
                        l_.f_drive,
                        road.aero_n,
                        road.rolling_n,
                        road.grade_n,
                        l_.m_powertrain,
                        car_.front_wheel_speed_rad_s(),
                        car_.rear_wheel_speed_rad_s(),
                        car_.front_slip(),
                        p_wheel_,
                        b.power_w,
                        l_.motor_w * 60.0 / (2.0 * std::numbers::pi),
                        l_.m_powertrain / ratio_,
                        b.voltage_v,
                        b.current_a,
                        b.soc,
                        b.temperature_K,
                        car_.tire_temperature_K(0),
                        l_.pedal,
                        l_.brake,
                        l_.brake_pressure};
  series_->values.insert(series_->values.end(), std::begin(row), std::end(row));
}

// Regulation tolerance (UN GTR 15): within 2 km/h of the reference anywhere in +-1 s.
void StreetRun::CheckTolerance(double t, double v) {
  double lo = 1e300, hi = -1e300;
  for (int j = -10; j <= 10; ++j) {
    const double vr = cycle_.SpeedAt(t + 0.1 * j);
    lo = std::min(lo, vr);
    hi = std::max(hi, vr);
  }
  const double tol = 2.0 / 3.6;
  if (v < lo - tol || v > hi + tol) ++s_.tolerance_violations;
  s_.max_speed_error_kmh = std::max(s_.max_speed_error_kmh, std::abs(v - cursor_.Speed(t)) * 3.6);
}

void StreetRun::Finish() {
  s_.energy = meter_.energy();
  s_.energy.friction_brake_j = friction_brake_j_;
  const EnergyMeterStats& st = meter_.stats();
  s_.distance_m = st.distance_m;
  s_.min_voltage_v = st.min_voltage_v;
  s_.max_voltage_v = st.max_voltage_v;
  s_.min_current_a = st.min_current_a;
  s_.max_current_a = st.max_current_a;
  s_.voltage_limited_steps = st.voltage_limited_intervals;
  s_.motor_limited_steps += st.regen_limited_intervals * load_every_;
  s_.final_soc = meter_.battery().soc;
  s_.min_soc = st.min_soc;
  s_.max_soc = st.max_soc;
  s_.tire_peak_force_n = MagicFormulaCurve(v_.tire).peak_force_n();
  const StreetEnergy& e = s_.energy;
  s_.consumption_wh_per_km = s_.distance_m > 0.0 ? e.battery_j / 3600.0 / (s_.distance_m / 1000.0) : 0.0;
  s_.regen_share = RegenShare(e);
}

}  // namespace

double StreetSummary::BalanceResidual() const { return EnergyBalanceResidual(energy); }

StreetOptions StreetOptionsFromText(const std::string& mode, const std::string& integrator) {
  if (mode != "backward" && mode != "forward") throw std::invalid_argument("mode must be backward or forward");
  if (integrator != "fixed" && integrator != "arkode")
    throw std::invalid_argument("integrator must be fixed or arkode");
  StreetOptions o;
  o.mode = mode == "forward" ? StreetOptions::Mode::kForward : StreetOptions::Mode::kBackward;
  o.wheel_integrator = integrator == "arkode" ? WheelIntegrator::kArkode : WheelIntegrator::kFixed;
  return o;
}

double StreetRecordInterval(double rate_hz, double step_s) { return std::max(step_s, 1.0 / rate_hz); }

StreetModel::StreetModel(const VehicleParams& vehicle, const StreetOptions& options) : v_(vehicle), o_(options) {
  if (!(o_.step_s > 0.0) || o_.step_s > 1.0) throw std::invalid_argument("street model step must be in (0, 1] s");
  if (o_.record_interval_s < 0.0) throw std::invalid_argument("record interval must be >= 0");
}

StreetSummary StreetModel::Run(const io::DriveCycle& cycle, core::TimeSeries* series) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const core::ScopedFlushDenormals flush_denormals;  // a braked stop decays to subnormals
  StreetSummary s = StreetRun(v_, o_, cycle, series).Run();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return s;
}

}  // namespace velbench::vehicle
