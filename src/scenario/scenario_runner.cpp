// SPDX-License-Identifier: Apache-2.0
#include "velbench/scenario/scenario_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "velbench/core/random.hpp"

namespace velbench::scenario {
namespace {

// Mean and standard deviation over a time window, accumulated online.
struct WindowStats {
  double t0 = 0.0, t1 = 0.0;
  double n = 0.0, sum = 0.0, sum_sq = 0.0;
  void Add(double t, double x) {
    if (t >= t0 && t < t1) {
      n += 1.0;
      sum += x;
      sum_sq += x * x;
    }
  }
  double mean() const { return n > 0.0 ? sum / n : 0.0; }
  double stddev() const { return n > 1.0 ? std::sqrt(std::max(0.0, sum_sq / n - mean() * mean())) : 0.0; }
};

const std::vector<std::string> kColumns = {"t_s",
                                           "w_ref_left_rad_s",
                                           "w_ref_right_rad_s",
                                           "w_M_left_rad_s",
                                           "w_M_right_rad_s",
                                           "w_meas_left_rad_s",
                                           "w_meas_right_rad_s",
                                           "e_left_rad_s",
                                           "e_right_rad_s",
                                           "u_left_nm",
                                           "u_right_nm",
                                           "M_M_left_nm",
                                           "M_M_right_nm",
                                           "M_drive_ref_nm",
                                           "M_drive_cmd_nm",
                                           "M_sum_nm",
                                           "M_F_nm",
                                           "twist_cv_left_rad",
                                           "twist_ax_left_rad",
                                           "twist_cv_right_rad",
                                           "twist_ax_right_rad",
                                           "tripped"};

}  // namespace

RunSummary RunScenario(const loop::BenchSetup& setup, const ScenarioSpec& spec, const RunOptions& options,
                       TimeSeries* series) {
  if (!(spec.duration_s > 0.0)) throw std::invalid_argument("scenario duration must be > 0");
  const auto wall_start = std::chrono::steady_clock::now();
  const double h = setup.step_s;
  bench::TwoWheelBench bench(setup.bench);
  control::AxleController controller(options.controller, setup.gains, setup.limits, setup.moment, h);
  bench::SafetyMonitor monitor(setup.safety, h);
  core::Random rng(options.seed);

  RunSummary r;
  r.scenario = spec.name;
  r.controller = options.controller;
  r.seed = options.seed;
  const auto steps = static_cast<std::int64_t>(std::llround(spec.duration_s / h));
  r.steps = steps;
  r.duration_s = static_cast<double>(steps) * h;
  const double T = r.duration_s;
  const bool has_event = spec.event_time_s >= 0.0;
  const double t_ev = has_event ? spec.event_time_s : 0.0;

  WindowStats before{t_ev - 0.5, t_ev}, end{T - 0.5, T + 1.0}, early{t_ev + 1.0, t_ev + 2.0}, late{T - 1.0, T + 1.0},
      moment_end{T - 1.0, T + 1.0}, drive_err{T - 0.5, T + 1.0};
  if (!has_event) early = {1.0, 2.0};
  if (spec.stability_reference_s >= 0.0) early = {spec.stability_reference_s, spec.stability_reference_s + 1.0};
  // Recovery: the last time after the event at which |e - e_end| >= 0.1; e_end is known only at
  // the end, so record e after the event at the recording-independent 1 kHz decimation.
  std::vector<double> after_event;
  if (has_event) after_event.reserve(static_cast<std::size_t>(std::max(0.0, T - t_ev) / 1e-3) + 2);
  const int recovery_decimation = std::max(1, static_cast<int>(std::llround(1e-3 / h)));
  double sum_m2 = 0.0, sum_e2 = 0.0, sum_e2_after = 0.0;
  std::int64_t n_after = 0;

  if (series != nullptr) {
    series->columns = kColumns;
    series->values.clear();
    if (options.record_every > 0)
      series->values.reserve(kColumns.size() * static_cast<std::size_t>(steps / options.record_every + 1));
  }

  for (std::int64_t k = 0; k < steps; ++k) {
    if (options.stop != nullptr && options.stop->requested()) {
      r.interrupted = true;
      r.steps = k;
      r.duration_s = static_cast<double>(k) * h;
      break;
    }
    const double t = static_cast<double>(k) * h;
    control::AxleReferences ref;
    ref.omega_ref_rad_s = {spec.speed_left(t), spec.speed_right(t)};
    ref.drive_moment_ref_nm = spec.drive_moment(t);
    std::array<double, 2> y{bench.side(bench::kLeft).measured_speed_rad_s(),
                            bench.side(bench::kRight).measured_speed_rad_s()};
    if (spec.noise_amplitude_rad_s > 0.0) {
      for (double& v : y) v += rng.Uniform(-spec.noise_amplitude_rad_s, spec.noise_amplitude_rad_s);
    }
    const double m_sum = bench.hub_moment_sum_nm();
    const bench::AxleCommands proposed = controller.Update(ref, y, m_sum);
    const bench::AxleCommands cmd = monitor.Apply(proposed, {ref.omega_ref_rad_s, y}, k);

    // Metrics on the state at t_k (before this period's step).
    const auto& wl = bench.side(bench::kLeft).wheel();
    const auto& wr = bench.side(bench::kRight).wheel();
    const double el = wl.omega_machine_rad_s() - ref.omega_ref_rad_s[0];
    const double er = wr.omega_machine_rad_s() - ref.omega_ref_rad_s[1];
    const double e_max = std::max(std::abs(el), std::abs(er));
    if (!std::isfinite(e_max)) r.stable = false;
    r.peak_error_rad_s = std::max(r.peak_error_rad_s, e_max);
    sum_e2 += 0.5 * (el * el + er * er);
    if (has_event && t >= t_ev) {
      sum_e2_after += 0.5 * (el * el + er * er);
      ++n_after;
    }
    if (has_event && t >= t_ev) {
      r.peak_error_after_event_rad_s = std::max(r.peak_error_after_event_rad_s, e_max);
      if (k % recovery_decimation == 0) after_event.push_back(el);
    }
    before.Add(t, el);
    end.Add(t, el);
    early.Add(t, el);
    late.Add(t, el);
    moment_end.Add(t, wl.machine_moment_nm());
    drive_err.Add(t, ref.drive_moment_ref_nm - m_sum);
    r.max_command_nm =
        std::max({r.max_command_nm, std::abs(cmd.machine_moment_nm[0]), std::abs(cmd.machine_moment_nm[1])});
    const double mm = std::max(std::abs(wl.machine_moment_nm()), std::abs(wr.machine_moment_nm()));
    r.max_machine_moment_nm = std::max(r.max_machine_moment_nm, mm);
    sum_m2 += 0.5 * (wl.machine_moment_nm() * wl.machine_moment_nm() + wr.machine_moment_nm() * wr.machine_moment_nm());

    if (series != nullptr && options.record_every > 0 && k % options.record_every == 0) {
      const auto xl = wl.plant_state();
      const auto xr = wr.plant_state();
      const double row[] = {t,
                            ref.omega_ref_rad_s[0],
                            ref.omega_ref_rad_s[1],
                            wl.omega_machine_rad_s(),
                            wr.omega_machine_rad_s(),
                            y[0],
                            y[1],
                            el,
                            er,
                            cmd.machine_moment_nm[0],
                            cmd.machine_moment_nm[1],
                            wl.machine_moment_nm(),
                            wr.machine_moment_nm(),
                            ref.drive_moment_ref_nm,
                            cmd.drive_moment_nm,
                            m_sum,
                            bench.friction_moment_nm(),
                            xl[bench::kTwistS],
                            xl[bench::kTwistAx],
                            xr[bench::kTwistS],
                            xr[bench::kTwistAx],
                            monitor.tripped() ? 1.0 : 0.0};
      series->values.insert(series->values.end(), std::begin(row), std::end(row));
    }
    bench.Step(cmd.machine_moment_nm, cmd.drive_moment_nm);
  }

  r.offset_before_event_rad_s = has_event ? before.mean() : 0.0;
  r.offset_end_rad_s = end.mean();
  r.rms_error_rad_s = std::sqrt(sum_e2 / static_cast<double>(std::max<std::int64_t>(steps, 1)));
  r.rms_error_after_event_rad_s = n_after > 0 ? std::sqrt(sum_e2_after / static_cast<double>(n_after)) : 0.0;
  r.rms_machine_moment_nm = std::sqrt(sum_m2 / static_cast<double>(std::max<std::int64_t>(steps, 1)));
  r.machine_moment_std_end_nm = moment_end.stddev();
  r.drive_moment_error_end_nm = drive_err.mean();
  r.oscillation_early_rad_s = early.stddev();
  r.oscillation_late_rad_s = late.stddev();
  if (has_event) {
    double last_out = -1.0;
    for (std::size_t i = 0; i < after_event.size(); ++i) {
      if (std::abs(after_event[i] - r.offset_end_rad_s) >= 0.1)
        last_out = static_cast<double>(i) * recovery_decimation * h;
    }
    r.recovery_time_s = last_out < 0.0 ? 0.0 : last_out + recovery_decimation * h;
  }
  r.saturated = r.max_command_nm >= setup.limits.machine_moment_nm;
  r.tripped = monitor.tripped();
  r.trip_reason = monitor.reason();
  r.trip_time_s = r.tripped ? static_cast<double>(monitor.trip_step()) * h : -1.0;
  // Unstable: tripped, non-finite, the error oscillation grew by more than 20 % between the early
  // window and the last second (measurement noise alone keeps the ratio near 1), or it is
  // sustained at more than 0.5 rad/s RMS (five times the recovery band): an unstable loop that the
  // moment limit holds in a limit cycle.
  const double early_std = r.oscillation_early_rad_s, late_std = r.oscillation_late_rad_s;
  const bool growing = late_std > 1e-4 && late_std > 1.2 * early_std;
  const bool sustained = late_std > 0.5 && late_std > 0.8 * early_std;
  r.stable = r.stable && !r.tripped && !growing && !sustained;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace velbench::scenario
