#include "velbench/replay/vel_replay.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/powertrain.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::replay {
namespace {

// Slope of a uniformly sampled trace at t (the interval containing t).
double SlopeAt(const std::vector<double>& v, double step_s, double t) {
  const auto i = static_cast<std::size_t>(t / step_s);
  if (i + 1 >= v.size()) return 0.0;
  return (v[i + 1] - v[i]) / step_s;
}

// Linear interpolation in a uniformly sampled trace.
double At(const std::vector<double>& v, double step_s, double t) {
  const double s = t / step_s;
  const auto i = static_cast<std::size_t>(s);
  if (i + 1 >= v.size()) return v.empty() ? 0.0 : v.back();
  const double f = s - static_cast<double>(i);
  return v[i] + f * (v[i + 1] - v[i]);
}

}  // namespace

SignalMetrics Compare(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("Compare: series of different length");
  SignalMetrics m;
  m.samples = static_cast<long long>(a.size());
  if (a.empty()) return m;
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) { ma += a[i] / n; mb += b[i] / n; }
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

VelReplayResult RunVelReplay(const scenario::BenchSetup& setup, const vehicle::VehicleParams& vehicle,
                             const io::DriveCycle& cycle, const VelReplayOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  VelReplayResult r;
  r.cycle = cycle.name;
  r.vehicle = vehicle.name;

  // 1. Street model, forward, with its driver model: the references.
  vehicle::ReferenceTrace ref;
  vehicle::StreetOptions so;
  so.mode = vehicle::StreetOptions::Mode::kForward;
  so.step_s = o.street_step_s;
  so.record_interval_s = 0.0;
  so.references = &ref;
  so.stop = o.stop;
  const vehicle::StreetSummary street = vehicle::StreetModel(vehicle, so).Run(cycle);
  r.street_wall_s = street.wall_s;
  r.street_energy_j = street.energy.battery_j;
  if (street.interrupted) r.interrupted = true;

  // 2. The bench follows them.
  const double h = setup.step_s;
  const double ratio = vehicle.driveline.total_ratio();
  // The hub torque sensors see what crosses the hubs: on the street that is the powertrain moment
  // less what accelerates the powertrain and the hubs; the bench's own powertrain (J_Pt2W) and hub
  // (J_W) take the rest, so the moment loop's reference is the street's moment at the hubs.
  const double j_behind_hubs = vehicle.driveline.powertrain_inertia_at_wheels_kgm2() +
                               setup.bench.left.plant.J_W_kgm2 + setup.bench.right.plant.J_W_kgm2;
  bench::TwoWheelBench bench(setup.bench);
  control::AxleController ctl(o.controller, setup.gains, setup.limits, setup.moment, h);
  bench::SafetyMonitor monitor(setup.safety, h);
  vehicle::Battery battery(vehicle.battery, vehicle.initial_soc, vehicle.ambient_K);
  const double duration = static_cast<double>(ref.omega_driven_rad_s.size()) * ref.step_s;
  const auto steps = static_cast<long long>(std::floor(duration / h + 1e-9));
  const long long compare_every = std::max(1LL, std::llround(1.0 / (o.compare_rate_hz * h)));
  const long long battery_every = std::max(1LL, std::llround(0.1 / h));
  // Street side (s_) and bench side (b_) at the comparison rate; both wheels share one reference.
  std::vector<double> s_w, s_m, s_p, b_wfl, b_wfr, b_m, b_p;
  const auto samples = static_cast<std::size_t>(steps / compare_every + 1);
  for (auto* v : {&s_w, &s_m, &s_p, &b_wfl, &b_wfr, &b_m, &b_p}) v->reserve(samples);
  r.series.columns = {"t_s", "w_ref_rad_s", "w_hub_left_rad_s", "w_hub_right_rad_s", "M_drive_ref_nm",
                      "M_drive_cmd_nm", "M_hub_sum_nm", "M_brake_nm", "P_street_w", "P_bench_w"};
  r.series.values.reserve(samples * r.series.columns.size());
  double battery_power_sum = 0.0, battery_time = 0.0;
  long long phase_compare = 0, phase_battery = 0;

  for (long long k = 0; k < steps; ++k) {
    if (o.stop != nullptr && o.stop->requested()) {
      r.interrupted = true;
      break;
    }
    core::ReportProgress(o.progress, k, steps);
    const double t = static_cast<double>(k) * h;
    const double w_ref = At(ref.omega_driven_rad_s, ref.step_s, t);
    const double m_ref = At(ref.powertrain_moment_nm, ref.step_s, t);
    const double m_brake = At(ref.brake_moment_nm, ref.step_s, t);
    const double m_hub_ref = m_ref - j_behind_hubs * SlopeAt(ref.omega_driven_rad_s, ref.step_s, t);
    control::AxleReferences refs{{w_ref, w_ref}, m_hub_ref};
    const std::array<double, 2> y{bench.side(bench::kLeft).measured_speed_rad_s(), bench.side(bench::kRight).measured_speed_rad_s()};
    // The moment loop sees the powertrain's share of the hub moments: the brake moment is known
    // on the bench (its pressure is measured).
    const double m_hub = bench.hub_moment_sum_nm();
    const bench::AxleCommands cmd = monitor.Apply(ctl.Update(refs, y, m_hub + m_brake), {refs.omega_ref_rad_s, y}, k);
    const double w_side = 0.5 * (bench.side(bench::kLeft).wheel().omega_side_shaft_rad_s() +
                                 bench.side(bench::kRight).wheel().omega_side_shaft_rad_s());
    const double p_bench = cmd.drive_moment_nm * w_side;  // powertrain power on the bench
    // Energy chain on the bench's quantities (the braking split already happened physically).
    const vehicle::PowerFlow flow = vehicle::ComputePowerFlow(vehicle.powertrain, p_bench, At(ref.speed_m_s, ref.step_s, t),
                                                              ratio * w_side, false);
    battery_power_sum += flow.battery_w * h;
    battery_time += h;
    if (++phase_battery == battery_every) {
      const vehicle::BatteryStep b = battery.StepPower(battery_power_sum / battery_time, battery_time);
      r.bench_energy_j += (b.power_w + b.loss_w) * battery_time;
      battery_power_sum = battery_time = 0.0;
      phase_battery = 0;
    }
    if (phase_compare == 0) {
      const double w_l = bench.side(bench::kLeft).wheel().omega_hub_rad_s();
      const double w_r = bench.side(bench::kRight).wheel().omega_hub_rad_s();
      const double p_street = m_ref * w_ref;
      s_w.push_back(w_ref);
      b_wfl.push_back(w_l);
      b_wfr.push_back(w_r);
      s_m.push_back(m_ref / ratio);  // motor-level driving moment: street vs bench command
      b_m.push_back(cmd.drive_moment_nm / ratio);
      s_p.push_back(p_street);
      b_p.push_back(p_bench);
      const double row[] = {t, w_ref, w_l, w_r, m_ref, cmd.drive_moment_nm, m_hub, m_brake, p_street, p_bench};
      r.series.values.insert(r.series.values.end(), std::begin(row), std::end(row));
    }
    if (++phase_compare == compare_every) phase_compare = 0;
    bench.Step(cmd.machine_moment_nm, cmd.drive_moment_nm, m_brake);
    r.steps = k + 1;
  }
  if (battery_time > 0.0) {
    const vehicle::BatteryStep b = battery.StepPower(battery_power_sum / battery_time, battery_time);
    r.bench_energy_j += (b.power_w + b.loss_w) * battery_time;
  }
  r.duration_s = static_cast<double>(r.steps) * h;
  r.wheel_speed_fl = Compare(s_w, b_wfl);
  r.wheel_speed_fr = Compare(s_w, b_wfr);
  r.drive_moment = Compare(s_m, b_m);
  r.mech_power = Compare(s_p, b_p);
  r.energy_diff_pct = r.street_energy_j != 0.0 ? 100.0 * (r.bench_energy_j - r.street_energy_j) / r.street_energy_j : 0.0;
  r.tripped = monitor.tripped();
  r.trip_reason = bench::ToString(monitor.reason());
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace velbench::replay
