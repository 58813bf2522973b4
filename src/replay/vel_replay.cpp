// SPDX-License-Identifier: Apache-2.0
#include "velbench/core/step_count.hpp"
#include "velbench/replay/vel_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "velbench/core/flush_denormals.hpp"
#include "velbench/bench/simulated_bench.hpp"
#include "velbench/loop/bench_loop.hpp"
#include "velbench/vehicle/energy_meter.hpp"

namespace velbench::replay {
namespace {

// Where t falls in a uniformly sampled trace: sample i and the fraction f towards i + 1. One
// division for all the traces of a period (they share the step).
struct TracePoint {
  std::size_t i;
  double f;
};
TracePoint Locate(double step_s, double t) {
  const double s = t / step_s;
  const auto i = static_cast<std::size_t>(s);
  return {i, s - static_cast<double>(i)};
}

// Linear interpolation in a uniformly sampled trace.
double At(const std::vector<double>& v, TracePoint p) {
  if (p.i + 1 >= v.size()) return v.empty() ? 0.0 : v.back();
  return v[p.i] + p.f * (v[p.i + 1] - v[p.i]);
}
double At(const std::vector<double>& v, double step_s, double t) { return At(v, Locate(step_s, t)); }

// Slope of a uniformly sampled trace at t (the interval containing t).
double SlopeAt(const std::vector<double>& v, double step_s, TracePoint p) {
  if (p.i + 1 >= v.size()) return 0.0;
  return (v[p.i + 1] - v[p.i]) / step_s;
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

namespace {

// The references of the period at t: the wheel speeds and their slope, the moment at the wheels,
// the brakes' magnitude, the vehicle's speed, and the pedal (telemetry only: when `recorded`).
loop::LoopReferences ReferencesAt(const BenchReferences& ref, double t, bool recorded) {
  const TracePoint p = Locate(ref.step_s, t);
  loop::LoopReferences r;
  r.omega_ref_rad_s = {At(ref.omega_fl_rad_s, p), At(ref.omega_fr_rad_s, p)};
  r.omega_ref_slope_rad_s2 =
      0.5 * (SlopeAt(ref.omega_fl_rad_s, ref.step_s, p) + SlopeAt(ref.omega_fr_rad_s, ref.step_s, p));
  r.drive_moment_ref_nm = At(ref.drive_moment_nm, p);
  r.brake_moment_nm = At(ref.brake_moment_nm, p);
  r.vehicle_speed_m_s = At(ref.speed_m_s, p);
  r.pedal = recorded ? At(ref.pedal, p) : 0.0;
  return r;
}

// Street side (s_) and bench side (b_) at the comparison rate.
struct Comparison {
  std::vector<double> s_wl, s_wr, s_m, s_p, b_wl, b_wr, b_m, b_p;
  double drive_moment_peak_nm = 0.0;

  Comparison(std::size_t samples, const std::string& what) {
    core::RequireFitsInMemory(8.0 * sizeof(double) * static_cast<double>(samples), what);
    for (auto* v : {&s_wl, &s_wr, &s_m, &s_p, &b_wl, &b_wr, &b_m, &b_p}) v->reserve(samples);
  }
  void Add(const loop::BenchSnapshot& x, double ratio, double p_street) {
    const loop::LoopReferences& r = x.references;
    s_wl.push_back(r.omega_ref_rad_s[0]);
    s_wr.push_back(r.omega_ref_rad_s[1]);
    b_wl.push_back(x.measured.side[0].hub_speed_rad_s);
    b_wr.push_back(x.measured.side[1].hub_speed_rad_s);
    s_m.push_back(r.drive_moment_ref_nm / ratio);  // motor-level driving moment: street vs bench command
    b_m.push_back(x.command.drive_moment_nm / ratio);
    s_p.push_back(p_street);
    b_p.push_back(x.mech_power_w);
    drive_moment_peak_nm = std::max(drive_moment_peak_nm, std::abs(r.drive_moment_ref_nm / ratio));
  }
  void Summarize(VelReplayResult& out) const {
    out.wheel_speed_fl = Compare(s_wl, b_wl);
    out.wheel_speed_fr = Compare(s_wr, b_wr);
    out.drive_moment = Compare(s_m, b_m);
    out.mech_power = Compare(s_p, b_p);
    out.drive_moment_peak_nm = drive_moment_peak_nm;
  }
};

// One row of VelReplayResult::series (ReplaySeriesColumns).
void AppendRow(const loop::BenchSnapshot& x, double p_street, double soc_street, core::TimeSeries& series) {
  const loop::LoopReferences& r = x.references;
  const double row[] = {x.t_s,
                        r.vehicle_speed_m_s,
                        r.pedal,
                        r.omega_ref_rad_s[0],
                        r.omega_ref_rad_s[1],
                        x.measured.side[0].hub_speed_rad_s,
                        x.measured.side[1].hub_speed_rad_s,
                        r.drive_moment_ref_nm,
                        x.command.drive_moment_nm,
                        x.hub_moment_sum_nm,
                        x.brake_moment_nm,
                        x.command.machine_moment_nm[0],
                        x.command.machine_moment_nm[1],
                        p_street,
                        x.mech_power_w,
                        soc_street,
                        x.soc};
  static_assert(std::size(row) == 17);
  series.values.insert(series.values.end(), std::begin(row), std::end(row));
}

// The energy figures of the run from the bench's meter and the references' chain.
void BookEnergies(const vehicle::EnergyMeter& bench_meter, const vehicle::EnergyMeter& reference_meter,
                  const BenchReferences& ref, long long planned_steps, VelReplayResult& r) {
  r.bench_energy_j = bench_meter.energy().battery_j;
  r.bench_energy = bench_meter.energy();
  r.bench_meter_stats = bench_meter.stats();
  r.final_soc_bench = bench_meter.battery().soc;
  r.reference_chain_energy_j = reference_meter.energy().battery_j;
  const bool whole_street_run = ref.has_street_energy && r.steps == planned_steps && !ref.interrupted;
  r.street_energy_j = whole_street_run ? ref.street_energy_j : r.reference_chain_energy_j;
  r.final_soc_street = !ref.soc.empty() ? At(ref.soc, ref.step_s, r.duration_s) : reference_meter.battery().soc;
  r.energy_diff_pct =
      r.street_energy_j != 0.0 ? 100.0 * (r.bench_energy_j - r.street_energy_j) / r.street_energy_j : 0.0;
}

}  // namespace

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
  bench::SimulatedTwoWheelBench hardware(setup.bench);
  hardware.Configure();
  hardware.Activate();
  // The energy chain on the bench's quantities (in the loop; the friction brakes took their share
  // physically), and the same chain on the references' (level 1 has no other; level 2 checks the
  // street model's own figure with it and uses it when the run is stopped early).
  loop::BenchLoop loop(setup, hardware, {.controller = o.controller, .vehicle = &vehicle});
  vehicle::EnergyMeter reference_meter(vehicle, h, {.split_braking = false});
  const bool reference_soc = !ref.soc.empty();
  const long long steps = core::StepCount(ref.duration_s, h, "bench replay of '" + ref.name + "'");
  const long long compare_every = EverySteps(o.compare_rate_hz, h);
  const long long record_every = EverySteps(o.record_rate_hz, h);
  Comparison comparison(static_cast<std::size_t>(steps / compare_every + 1), "bench replay of '" + ref.name + "'");
  r.series.columns = ReplaySeriesColumns();
  r.series.values.reserve(static_cast<std::size_t>(steps / record_every + 1) * r.series.columns.size());
  long long phase_compare = 0, phase_record = 0;

  for (long long k = 0; k < steps; ++k) {
    if (o.stop != nullptr && o.stop->requested()) {
      r.interrupted = true;
      break;
    }
    core::ReportProgress(o.progress, k, steps);
    const double t = static_cast<double>(k) * h;
    const bool last = k + 1 == steps;
    const loop::BenchSnapshot& x = loop.Step(ReferencesAt(ref, t, phase_record == 0), last);
    const std::array<double, 2>& w_ref = x.references.omega_ref_rad_s;
    const double w_ref_mean = 0.5 * (w_ref[0] + w_ref[1]);
    const double p_street = x.references.drive_moment_ref_nm * w_ref_mean;
    reference_meter.Step(p_street, x.references.vehicle_speed_m_s, ratio * w_ref_mean, last);
    if (phase_compare == 0) comparison.Add(x, ratio, p_street);
    if (++phase_compare == compare_every) phase_compare = 0;
    if (phase_record == 0) {
      AppendRow(x, p_street, reference_soc ? At(ref.soc, ref.step_s, t) : reference_meter.battery().soc, r.series);
      if (o.recorder != nullptr) o.recorder->Record(x);
    }
    if (++phase_record == record_every) phase_record = 0;
    r.steps = k + 1;
  }
  loop.Finish();
  reference_meter.Finish();
  r.duration_s = static_cast<double>(r.steps) * h;
  comparison.Summarize(r);
  BookEnergies(loop.meter(), reference_meter, ref, steps, r);
  r.tripped = loop.monitor().tripped();
  r.trip_reason = bench::ToString(loop.monitor().reason());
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
