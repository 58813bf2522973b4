// SPDX-License-Identifier: Apache-2.0
#include "velbench/core/step_count.hpp"
#include "velbench/replay/vel_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "velbench/core/flush_denormals.hpp"
#include "velbench/vehicle/energy_meter.hpp"

namespace velbench::replay {
namespace {

// Linear interpolation in a uniformly sampled trace.
double At(const std::vector<double>& v, double step_s, double t) {
  const double s = t / step_s;
  const auto i = static_cast<std::size_t>(s);
  if (i + 1 >= v.size()) return v.empty() ? 0.0 : v.back();
  const double f = s - static_cast<double>(i);
  return v[i] + f * (v[i + 1] - v[i]);
}

// Slope of a uniformly sampled trace at t (the interval containing t).
double SlopeAt(const std::vector<double>& v, double step_s, double t) {
  const auto i = static_cast<std::size_t>(t / step_s);
  if (i + 1 >= v.size()) return 0.0;
  return (v[i + 1] - v[i]) / step_s;
}

long long EverySteps(double rate_hz, double step_s) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("replay: sample rates must be > 0");
  return std::max(1LL, std::llround(1.0 / (rate_hz * step_s)));
}

}  // namespace

const std::vector<std::string>& ReplaySeriesColumns() {
  static const std::vector<std::string> columns = {"t_s",
                                                   "speed_m_s",
                                                   "pedal",
                                                   "w_ref_fl_rad_s",
                                                   "w_ref_fr_rad_s",
                                                   "w_hub_fl_rad_s",
                                                   "w_hub_fr_rad_s",
                                                   "M_drive_ref_nm",
                                                   "M_drive_bench_nm",
                                                   "M_hub_sum_nm",
                                                   "M_brake_nm",
                                                   "M_machine_fl_nm",
                                                   "M_machine_fr_nm",
                                                   "P_street_w",
                                                   "P_bench_w",
                                                   "soc_street",
                                                   "soc_bench"};
  return columns;
}

SignalMetrics Compare(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("Compare: series of different length");
  SignalMetrics m;
  m.samples = static_cast<long long>(a.size());
  if (a.empty()) return m;
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double saa = 0, sbb = 0, sab = 0, se = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
    sab += (a[i] - ma) * (b[i] - mb);
    se += (a[i] - b[i]) * (a[i] - b[i]);
  }
  m.pearson = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
  m.rmse = std::sqrt(se / n);
  return m;
}

VelReplayResult RunVelReplay(const loop::BenchSetup& setup, const vehicle::VehicleParams& vehicle,
                             const BenchReferences& ref, const VelReplayOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const core::ScopedFlushDenormals flush_denormals;  // a braked stop decays to subnormals
  VelReplayResult r;
  r.name = ref.name;
  r.vehicle = vehicle.name;
  r.level = ref.level;
  r.interrupted = ref.interrupted;

  const double h = setup.step_s;
  const double ratio = vehicle.driveline.total_ratio();
  // The hub torque sensors see what crosses the hubs: on the street that is the powertrain moment
  // less what accelerates the powertrain and the hubs; the bench's own powertrain (J_Pt2W) and hub
  // (J_W) take the rest, so the moment loop's reference is the street's moment at the hubs.
  const double j_behind_hubs = vehicle.driveline.powertrain_inertia_at_wheels_kgm2() + setup.bench.left.plant.J_W_kgm2 +
                               setup.bench.right.plant.J_W_kgm2;
  bench::TwoWheelBench bench(setup.bench);
  control::AxleController ctl(o.controller, setup.gains, setup.limits, setup.moment, h);
  bench::SafetyMonitor monitor(setup.safety, h);
  // The energy chain on the bench's quantities (the friction brakes took their share physically),
  // and the same chain on the references' (level 1 has no other; level 2 checks the street
  // model's own figure with it and uses it when the run is stopped early).
  const vehicle::EnergyMeterOptions meter_options{.split_braking = false};
  vehicle::EnergyMeter bench_meter(vehicle, h, meter_options);
  vehicle::EnergyMeter reference_meter(vehicle, h, meter_options);
  const bool reference_soc = !ref.soc.empty();
  const double duration = ref.duration_s;
  const long long steps = core::StepCount(duration, h, "bench replay of '" + ref.name + "'");
  const long long compare_every = EverySteps(o.compare_rate_hz, h);
  const long long record_every = EverySteps(o.record_rate_hz, h);
  // Street side (s_) and bench side (b_) at the comparison rate.
  std::vector<double> s_wl, s_wr, s_m, s_p, b_wl, b_wr, b_m, b_p;
  const auto samples = static_cast<std::size_t>(steps / compare_every + 1);
  core::RequireFitsInMemory(8.0 * sizeof(double) * static_cast<double>(samples), "bench replay of '" + ref.name + "'");
  for (auto* v : {&s_wl, &s_wr, &s_m, &s_p, &b_wl, &b_wr, &b_m, &b_p}) v->reserve(samples);
  const auto& columns = ReplaySeriesColumns();
  r.series.columns = columns;
  r.series.values.reserve(static_cast<std::size_t>(steps / record_every + 1) * columns.size());
  long long phase_compare = 0, phase_record = 0;
  ReplaySample x;

  for (long long k = 0; k < steps; ++k) {
    if (o.stop != nullptr && o.stop->requested()) {
      r.interrupted = true;
      break;
    }
    core::ReportProgress(o.progress, k, steps);
    const double t = static_cast<double>(k) * h;
    const std::array<double, 2> w_ref{At(ref.omega_fl_rad_s, ref.step_s, t), At(ref.omega_fr_rad_s, ref.step_s, t)};
    const double w_ref_mean = 0.5 * (w_ref[0] + w_ref[1]);
    const double m_ref = At(ref.drive_moment_nm, ref.step_s, t);
    const double m_brake = bench.brake_moment_nm(At(ref.brake_moment_nm, ref.step_s, t));
    const double speed = At(ref.speed_m_s, ref.step_s, t);
    const double dw_ref =
        0.5 * (SlopeAt(ref.omega_fl_rad_s, ref.step_s, t) + SlopeAt(ref.omega_fr_rad_s, ref.step_s, t));
    const double m_hub_ref = m_ref - j_behind_hubs * dw_ref;
    control::AxleReferences refs{w_ref, m_hub_ref};
    const std::array<double, 2> y{bench.side(bench::kLeft).measured_speed_rad_s(),
                                  bench.side(bench::kRight).measured_speed_rad_s()};
    // The moment loop sees the powertrain's share of the hub moments: the brake moment is known
    // on the bench (its pressure is measured).
    const double m_hub = bench.hub_moment_sum_nm();
    const bench::AxleCommands cmd = monitor.Apply(ctl.Update(refs, y, m_hub + m_brake), {refs.omega_ref_rad_s, y}, k);
    const auto& left = bench.side(bench::kLeft).wheel();
    const auto& right = bench.side(bench::kRight).wheel();
    const double w_side = 0.5 * (left.omega_side_shaft_rad_s() + right.omega_side_shaft_rad_s());
    const double p_bench = cmd.drive_moment_nm * w_side;  // powertrain power on the bench
    const double p_street = m_ref * w_ref_mean;
    const bool last = k + 1 == steps;
    bench_meter.Step(p_bench, speed, ratio * w_side, last);
    reference_meter.Step(p_street, speed, ratio * w_ref_mean, last);

    if (phase_compare == 0) {
      s_wl.push_back(w_ref[0]);
      s_wr.push_back(w_ref[1]);
      b_wl.push_back(left.omega_hub_rad_s());
      b_wr.push_back(right.omega_hub_rad_s());
      s_m.push_back(m_ref / ratio);  // motor-level driving moment: street vs bench command
      b_m.push_back(cmd.drive_moment_nm / ratio);
      s_p.push_back(p_street);
      b_p.push_back(p_bench);
      r.drive_moment_peak_nm = std::max(r.drive_moment_peak_nm, std::abs(m_ref / ratio));
    }
    if (++phase_compare == compare_every) phase_compare = 0;
    if (phase_record == 0) {
      const vehicle::BatteryStep& bb = bench_meter.battery();
      x.step = k;
      x.t_s = t;
      x.speed_m_s = speed;
      x.pedal = At(ref.pedal, ref.step_s, t);
      x.omega_ref_rad_s = w_ref;
      x.omega_hub_rad_s = {left.omega_hub_rad_s(), right.omega_hub_rad_s()};
      x.omega_machine_rad_s = {left.omega_machine_rad_s(), right.omega_machine_rad_s()};
      x.machine_moment_nm = cmd.machine_moment_nm;
      x.hub_moment_nm = {bench.side(bench::kLeft).hub_drive_moment_nm(),
                         bench.side(bench::kRight).hub_drive_moment_nm()};
      x.drive_moment_ref_nm = m_ref;
      x.drive_moment_bench_nm = cmd.drive_moment_nm;
      x.hub_moment_sum_nm = m_hub;
      x.brake_moment_nm = m_brake;
      x.power_street_w = p_street;
      x.power_bench_w = p_bench;
      x.soc_street = reference_soc ? At(ref.soc, ref.step_s, t) : reference_meter.battery().soc;
      x.soc_bench = bb.soc;
      x.battery_voltage_v = bb.voltage_v;
      x.battery_current_a = bb.current_a;
      x.battery_power_w = bb.power_w;
      x.bench_energy_j = bench_meter.energy().battery_j;
      x.distance_m = bench_meter.stats().distance_m;
      const double row[] = {t,
                            speed,
                            x.pedal,
                            w_ref[0],
                            w_ref[1],
                            x.omega_hub_rad_s[0],
                            x.omega_hub_rad_s[1],
                            m_ref,
                            cmd.drive_moment_nm,
                            m_hub,
                            m_brake,
                            cmd.machine_moment_nm[0],
                            cmd.machine_moment_nm[1],
                            p_street,
                            p_bench,
                            x.soc_street,
                            x.soc_bench};
      static_assert(std::size(row) == 17);
      r.series.values.insert(r.series.values.end(), std::begin(row), std::end(row));
      if (o.recorder != nullptr) o.recorder->Record(x);
    }
    if (++phase_record == record_every) phase_record = 0;
    bench.Step(cmd.machine_moment_nm, cmd.drive_moment_nm, m_brake);
    r.steps = k + 1;
  }
  bench_meter.Finish();
  reference_meter.Finish();
  r.duration_s = static_cast<double>(r.steps) * h;
  r.wheel_speed_fl = Compare(s_wl, b_wl);
  r.wheel_speed_fr = Compare(s_wr, b_wr);
  r.drive_moment = Compare(s_m, b_m);
  r.mech_power = Compare(s_p, b_p);
  r.bench_energy_j = bench_meter.energy().battery_j;
  r.bench_energy = bench_meter.energy();
  r.bench_meter_stats = bench_meter.stats();
  r.final_soc_bench = bench_meter.battery().soc;
  r.reference_chain_energy_j = reference_meter.energy().battery_j;
  const bool whole_street_run = ref.has_street_energy && r.steps == steps && !ref.interrupted;
  r.street_energy_j = whole_street_run ? ref.street_energy_j : r.reference_chain_energy_j;
  r.final_soc_street = reference_soc ? At(ref.soc, ref.step_s, r.duration_s) : reference_meter.battery().soc;
  r.energy_diff_pct =
      r.street_energy_j != 0.0 ? 100.0 * (r.bench_energy_j - r.street_energy_j) / r.street_energy_j : 0.0;
  r.tripped = monitor.tripped();
  r.trip_reason = bench::ToString(monitor.reason());
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace velbench::replay

namespace velbench::replay {

vehicle::ResultCheck CheckReplayResult(const VelReplayResult& r) {
  vehicle::ResultCheck out;
  vehicle::CheckEnergyFigures(r.bench_energy, r.bench_meter_stats, "bench energy", out);
  for (const SignalMetrics* m : {&r.wheel_speed_fl, &r.wheel_speed_fr, &r.drive_moment, &r.mech_power}) {
    if (m->samples > 1 && !(std::isfinite(m->pearson) && std::isfinite(m->rmse))) {
      out.Add("bench replay: a bench-vs-reference metric is not finite (NaN or inf)");
      break;
    }
  }
  for (double x : {r.street_energy_j, r.bench_energy_j, r.energy_diff_pct, r.final_soc_street, r.final_soc_bench,
                   r.drive_moment_peak_nm}) {
    if (!std::isfinite(x)) {
      out.Add("bench replay: a summary figure is not finite (NaN or inf)");
      break;
    }
  }
  return out;
}

}  // namespace velbench::replay
