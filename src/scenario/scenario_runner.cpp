// SPDX-License-Identifier: Apache-2.0
#include "velbench/scenario/scenario_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/core/random.hpp"
#include "velbench/loop/bench_loop.hpp"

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

// The simulated bench with the scenario's measurement noise: uniform noise on each encoder speed,
// drawn left then right every period before the loop sees it (none at amplitude 0).
class NoisySimulatedBench final : public bench::BenchHardware {
 public:
  NoisySimulatedBench(const bench::TwoWheelParams& params, core::Random& rng, double amplitude_rad_s)
      : sim_(params), rng_(rng), a_(amplitude_rad_s) {}
  bool Configure() override { return sim_.Configure(); }
  bool Activate() override { return sim_.Activate(); }
  void Deactivate() override { sim_.Deactivate(); }
  bench::HardwareState state() const override { return sim_.state(); }
  const std::string& error() const override { return sim_.error(); }
  void Read(bench::BenchMeasurements& out) override {
    sim_.Read(out);
    if (a_ > 0.0) {
      for (bench::SideMeasurement& m : out.side) m.encoder_speed_rad_s += rng_.Uniform(-a_, a_);
    }
  }
  void Write(const bench::BenchCommands& c) override { sim_.Write(c); }
  const bench::TwoWheelBench& bench() const { return sim_.bench(); }

 private:
  bench::SimulatedTwoWheelBench sim_;
  core::Random& rng_;
  double a_;
};

// The run's metrics, accumulated from each period's snapshot (the state at t_k, before the step).
class ScenarioMetrics {
 public:
  ScenarioMetrics(const ScenarioSpec& spec, double duration_s, double step_s) : h_(step_s) {
    const double T = duration_s;
    has_event_ = spec.event_time_s >= 0.0;
    t_ev_ = has_event_ ? spec.event_time_s : 0.0;
    before_ = {t_ev_ - 0.5, t_ev_};
    end_ = {T - 0.5, T + 1.0};
    early_ = {t_ev_ + 1.0, t_ev_ + 2.0};
    late_ = {T - 1.0, T + 1.0};
    moment_end_ = {T - 1.0, T + 1.0};
    drive_err_ = {T - 0.5, T + 1.0};
    if (!has_event_) early_ = {1.0, 2.0};
    if (spec.stability_reference_s >= 0.0) early_ = {spec.stability_reference_s, spec.stability_reference_s + 1.0};
    // Recovery: the last time after the event at which |e - e_end| >= 0.1; e_end is known only at
    // the end, so record e after the event at the recording-independent 1 kHz decimation.
    if (has_event_) after_event_.reserve(static_cast<std::size_t>(std::max(0.0, T - t_ev_) / 1e-3) + 2);
    recovery_decimation_ = std::max(1, static_cast<int>(std::llround(1e-3 / h_)));
  }

  void Add(const loop::BenchSnapshot& x, RunSummary& r) {
    const double t = x.t_s;
    const bench::SideMeasurement& wl = x.measured.side[0];
    const bench::SideMeasurement& wr = x.measured.side[1];
    const double el = wl.machine_speed_rad_s - x.references.omega_ref_rad_s[0];
    const double er = wr.machine_speed_rad_s - x.references.omega_ref_rad_s[1];
    const double e_max = std::max(std::abs(el), std::abs(er));
    if (!std::isfinite(e_max)) r.stable = false;
    r.peak_error_rad_s = std::max(r.peak_error_rad_s, e_max);
    sum_e2_ += 0.5 * (el * el + er * er);
    if (has_event_ && t >= t_ev_) {
      sum_e2_after_ += 0.5 * (el * el + er * er);
      ++n_after_;
      r.peak_error_after_event_rad_s = std::max(r.peak_error_after_event_rad_s, e_max);
      if (x.step % recovery_decimation_ == 0) after_event_.push_back(el);
    }
    before_.Add(t, el);
    end_.Add(t, el);
    early_.Add(t, el);
    late_.Add(t, el);
    moment_end_.Add(t, wl.machine_moment_nm);
    drive_err_.Add(t, x.references.drive_moment_ref_nm - x.hub_moment_sum_nm);
    r.max_command_nm = std::max(
        {r.max_command_nm, std::abs(x.command.machine_moment_nm[0]), std::abs(x.command.machine_moment_nm[1])});
    const double mm = std::max(std::abs(wl.machine_moment_nm), std::abs(wr.machine_moment_nm));
    r.max_machine_moment_nm = std::max(r.max_machine_moment_nm, mm);
    sum_m2_ += 0.5 * (wl.machine_moment_nm * wl.machine_moment_nm + wr.machine_moment_nm * wr.machine_moment_nm);
  }

  void Finish(std::int64_t steps, RunSummary& r) const {
    r.offset_before_event_rad_s = has_event_ ? before_.mean() : 0.0;
    r.offset_end_rad_s = end_.mean();
    r.rms_error_rad_s = std::sqrt(sum_e2_ / static_cast<double>(std::max<std::int64_t>(steps, 1)));
    r.rms_error_after_event_rad_s = n_after_ > 0 ? std::sqrt(sum_e2_after_ / static_cast<double>(n_after_)) : 0.0;
    r.rms_machine_moment_nm = std::sqrt(sum_m2_ / static_cast<double>(std::max<std::int64_t>(steps, 1)));
    r.machine_moment_std_end_nm = moment_end_.stddev();
    r.drive_moment_error_end_nm = drive_err_.mean();
    r.oscillation_early_rad_s = early_.stddev();
    r.oscillation_late_rad_s = late_.stddev();
    if (has_event_) {
      double last_out = -1.0;
      for (std::size_t i = 0; i < after_event_.size(); ++i) {
        if (std::abs(after_event_[i] - r.offset_end_rad_s) >= 0.1)
          last_out = static_cast<double>(i) * recovery_decimation_ * h_;
      }
      r.recovery_time_s = last_out < 0.0 ? 0.0 : last_out + recovery_decimation_ * h_;
    }
  }

 private:
  double h_;
  bool has_event_ = false;
  double t_ev_ = 0.0;
  WindowStats before_, end_, early_, late_, moment_end_, drive_err_;
  std::vector<double> after_event_;
  int recovery_decimation_ = 1;
  double sum_m2_ = 0.0, sum_e2_ = 0.0, sum_e2_after_ = 0.0;
  std::int64_t n_after_ = 0;
};

// The simulation's truths at t_k that no sensor reports: the shaft twists and the differential
// friction (held from the previous period), read before the step.
struct PlantTruth {
  Eigen::Matrix<double, 5, 1> left, right;
  double friction_nm = 0.0;
};
PlantTruth TruthOf(const bench::TwoWheelBench& b) {
  return {b.side(bench::kLeft).wheel().plant_state(), b.side(bench::kRight).wheel().plant_state(),
          b.friction_moment_nm()};
}

void AppendRow(const loop::BenchSnapshot& x, const PlantTruth& p, TimeSeries& series) {
  const bench::SideMeasurement& wl = x.measured.side[0];
  const bench::SideMeasurement& wr = x.measured.side[1];
  const std::array<double, 2>& w_ref = x.references.omega_ref_rad_s;
  const double row[] = {x.t_s,
                        w_ref[0],
                        w_ref[1],
                        wl.machine_speed_rad_s,
                        wr.machine_speed_rad_s,
                        wl.encoder_speed_rad_s,
                        wr.encoder_speed_rad_s,
                        wl.machine_speed_rad_s - w_ref[0],
                        wr.machine_speed_rad_s - w_ref[1],
                        x.command.machine_moment_nm[0],
                        x.command.machine_moment_nm[1],
                        wl.machine_moment_nm,
                        wr.machine_moment_nm,
                        x.references.drive_moment_ref_nm,
                        x.command.drive_moment_nm,
                        x.hub_moment_sum_nm,
                        p.friction_nm,
                        p.left[bench::kTwistS],
                        p.left[bench::kTwistAx],
                        p.right[bench::kTwistS],
                        p.right[bench::kTwistAx],
                        x.tripped ? 1.0 : 0.0};
  series.values.insert(series.values.end(), std::begin(row), std::end(row));
}

// Unstable: tripped, non-finite, the error oscillation grew by more than 20 % between the early
// window and the last second (measurement noise alone keeps the ratio near 1), or it is sustained
// at more than 0.5 rad/s RMS (five times the recovery band): an unstable loop that the moment
// limit holds in a limit cycle.
void JudgeStability(RunSummary& r) {
  const double early_std = r.oscillation_early_rad_s, late_std = r.oscillation_late_rad_s;
  const bool growing = late_std > 1e-4 && late_std > 1.2 * early_std;
  const bool sustained = late_std > 0.5 && late_std > 0.8 * early_std;
  r.stable = r.stable && !r.tripped && !growing && !sustained;
}

}  // namespace

RunSummary RunScenario(const loop::BenchSetup& setup, const ScenarioSpec& spec, const RunOptions& options,
                       TimeSeries* series) {
  if (!(spec.duration_s > 0.0)) throw std::invalid_argument("scenario duration must be > 0");
  const auto wall_start = std::chrono::steady_clock::now();
  const double h = setup.step_s;
  core::Random rng(options.seed);
  NoisySimulatedBench hardware(setup.bench, rng, spec.noise_amplitude_rad_s);
  hardware.Configure();
  hardware.Activate();
  loop::BenchLoop loop(setup, hardware, {.controller = options.controller});

  RunSummary r;
  r.scenario = spec.name;
  r.controller = options.controller;
  r.seed = options.seed;
  const auto steps = static_cast<std::int64_t>(std::llround(spec.duration_s / h));
  r.steps = steps;
  r.duration_s = static_cast<double>(steps) * h;
  ScenarioMetrics metrics(spec, r.duration_s, h);
  const bool record = series != nullptr && options.record_every > 0;
  if (series != nullptr) {
    series->columns = kColumns;
    series->values.clear();
    if (record) series->values.reserve(kColumns.size() * static_cast<std::size_t>(steps / options.record_every + 1));
  }

  for (std::int64_t k = 0; k < steps; ++k) {
    if (options.stop != nullptr && options.stop->requested()) {
      r.interrupted = true;
      r.steps = k;
      r.duration_s = static_cast<double>(k) * h;
      break;
    }
    const double t = static_cast<double>(k) * h;
    loop::LoopReferences ref;
    ref.omega_ref_rad_s = {spec.speed_left(t), spec.speed_right(t)};
    ref.drive_moment_ref_nm = spec.drive_moment(t);
    const bool record_row = record && k % options.record_every == 0;
    const PlantTruth truth = record_row ? TruthOf(hardware.bench()) : PlantTruth{};
    const loop::BenchSnapshot& x = loop.Step(ref);
    metrics.Add(x, r);
    if (record_row) AppendRow(x, truth, *series);
  }

  metrics.Finish(steps, r);
  r.saturated = r.max_command_nm >= setup.limits.machine_moment_nm;
  r.tripped = loop.monitor().tripped();
  r.trip_reason = loop.monitor().reason();
  r.trip_time_s = r.tripped ? static_cast<double>(loop.monitor().trip_step()) * h : -1.0;
  JudgeStability(r);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace velbench::scenario
