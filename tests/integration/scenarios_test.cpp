// SPDX-License-Identifier: Apache-2.0
// The time-domain and sensitivity findings of ch. 4.3.4-4.3.8 (spec ch4b) on the simulated
// two-wheel bench at 10 kHz with the configured dead times, in lockstep time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "velbench/loop/bench_config.hpp"
#include "velbench/scenario/scenario_library.hpp"

using velbench::loop::BenchSetup;

namespace velbench::scenario {
namespace {

using control::AxleControllerKind;

BenchSetup DefaultSetup() {
  return BenchSetup::FromConfig(loop::LoadBenchConfig(std::string(VELBENCH_SOURCE_DIR) + "/config/bench/default.yaml"));
}

RunSummary RunNamed(const std::string& name, AxleControllerKind kind, TimeSeries* series = nullptr,
                    int record_every = 10, std::uint64_t seed = 1) {
  const ScenarioEntry* e = FindScenario(name);
  EXPECT_NE(e, nullptr) << name;
  BenchSetup setup = DefaultSetup();
  if (e->adjust) e->adjust(setup);
  RunOptions o;
  o.controller = kind;
  o.seed = seed;
  o.record_every = record_every;
  return RunScenario(setup, e->make(), o, series);
}

// Mean / max |.| of a column over [t0, t1).
struct Window {
  const TimeSeries& s;
  double Mean(const std::string& col, double t0, double t1) const {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < s.rows(); ++i) {
      const double t = s.at(i, 0);
      if (t >= t0 && t < t1) {
        sum += s.at(i, s.column(col));
        ++n;
      }
    }
    return n ? sum / n : NAN;
  }
  double MaxAbs(const std::string& col, double t0, double t1) const {
    double m = 0.0;
    for (std::size_t i = 0; i < s.rows(); ++i) {
      const double t = s.at(i, 0);
      if (t >= t0 && t < t1) m = std::max(m, std::abs(s.at(i, s.column(col))));
    }
    return m;
  }
};

// ch4b §6.2 / §9.5: LQI after the +500 -> -500 N·m inversion: peak ~5.7 rad/s, back within
// 0.1 rad/s in under 0.5 s (text: about 5 rad/s, corrected within 0.5 s).
TEST(Scenarios, LqiTorqueInversionPeakAndRecovery) {
  const RunSummary r = RunNamed("torque-inversion", AxleControllerKind::kLqi);
  EXPECT_NEAR(r.peak_error_after_event_rad_s, 5.7, 0.3);
  EXPECT_LT(r.recovery_time_s, 0.5);
  EXPECT_LT(std::abs(r.offset_before_event_rad_s), 0.01);  // zero steady error (ch4b §12.7)
  EXPECT_LT(std::abs(r.offset_end_rad_s), 0.01);
  EXPECT_TRUE(r.stable);
}

// ch4b §9.4: LQ keeps a steady offset of 3.6 rad/s per 500 N·m side moment (the text prints
// 0.37 rad/s; the linear DC gain is 0.00725 rad/s per N·m).
TEST(Scenarios, LqSteadyOffsetPer500Nm) {
  const RunSummary r = RunNamed("torque-inversion", AxleControllerKind::kLq);
  EXPECT_NEAR(r.offset_before_event_rad_s, 3.6, 0.1);  // driving: faster than the reference
  EXPECT_NEAR(r.offset_end_rad_s, -3.6, 0.1);          // braking: slower
}

// ch4b §6.2 (Figs 4.24/4.25), §12.8 and §12.10: LQ's offset follows the moment in sign and in
// proportion; LQI tracks at every level.
TEST(Scenarios, DisturbanceLevelsLqProportionalLqiZero) {
  std::map<AxleControllerKind, std::vector<double>> offsets;
  for (auto kind : {AxleControllerKind::kLq, AxleControllerKind::kLqi}) {
    TimeSeries s;
    RunNamed("disturbance-levels", kind, &s);
    const Window w{s};
    for (int i = 0; i < 5; ++i) offsets[kind].push_back(w.Mean("e_left_rad_s", 4.5 + 3.0 * i, 5.0 + 3.0 * i));
  }
  const auto& lq = offsets[AxleControllerKind::kLq];  // per side: -500, -250, 0, 250, 500 N·m
  EXPECT_LT(lq[0], 0.0);
  EXPECT_GT(lq[4], 0.0);
  EXPECT_NEAR(lq[3] / lq[4], 0.5, 0.02);
  EXPECT_NEAR(lq[1] / lq[0], 0.5, 0.02);
  EXPECT_LT(std::abs(lq[2]), 1e-3);
  for (double e : offsets[AxleControllerKind::kLqi]) EXPECT_LT(std::abs(e), 0.01);
}

// ch4b §5.2 / §12.12: with +-0.5 rad/s noise on the speed feedback and the 0.9 ms delay, PI's
// moment fluctuates far more than LQ's and LQI's (reconstruction: 3.4x; text: +-1000 vs +-3 N·m
// with an unstated noise generator).
TEST(Scenarios, NoiseMomentPiFarAboveLqAndLqi) {
  const double pi = RunNamed("noise", AxleControllerKind::kPi).machine_moment_std_end_nm;
  const double lq = RunNamed("noise", AxleControllerKind::kLq).machine_moment_std_end_nm;
  const double lqi = RunNamed("noise", AxleControllerKind::kLqi).machine_moment_std_end_nm;
  EXPECT_GT(pi, 3.0 * lq);
  EXPECT_GT(pi, 3.0 * lqi);
  EXPECT_LT(lq, 10.0);
  EXPECT_LT(lqi, 10.0);
}

// ch4b §6.1: T_m random in 0.5-5 ms (200 draws, fixed seed): LQI stays stable up to 5 ms; PI
// loses stability beyond about 3.5 ms (frequency analysis: 3.52 ms continuous). Chapter 4 models
// the measurement as the pure delay M(s) = e^(-s T_m) (eq. 4.6), so the encoder is ideal here:
// the default bench's encoder (a difference quotient over one step) adds h/2 = 0.05 ms, which
// takes the 4.99 ms draw past LQI's 5.1 ms limit (docs/scenarios.md).
TEST(Scenarios, RandomDelayMonteCarlo) {
  BenchSetup setup = DefaultSetup();
  setup.bench.left.encoder = setup.bench.right.encoder = bench::EncoderParams{};
  RunOptions o;
  o.seed = 2024;
  o.controller = AxleControllerKind::kLqi;
  const auto lqi = RunDelaySweep(setup, TorqueInversion(), o, 200);
  ASSERT_EQ(lqi.size(), 200u);
  double max_tm = 0.0;
  for (const auto& d : lqi) {
    EXPECT_TRUE(d.run.stable) << "LQI unstable at T_m = " << d.T_m_s;
    max_tm = std::max(max_tm, d.T_m_s);
  }
  EXPECT_GT(max_tm, 4.9e-3);  // the draws do reach 5 ms
  o.controller = AxleControllerKind::kPi;
  const auto pi = RunDelaySweep(setup, TorqueInversion(), o, 200);
  double largest_stable = 0.0, smallest_unstable = 1.0;
  for (const auto& d : pi) {
    if (d.run.stable)
      largest_stable = std::max(largest_stable, d.T_m_s);
    else
      smallest_unstable = std::min(smallest_unstable, d.T_m_s);
  }
  EXPECT_LT(largest_stable, smallest_unstable) << "stability is not monotone in T_m";
  EXPECT_NEAR(0.5 * (largest_stable + smallest_unstable), 3.5e-3, 0.1e-3);
}

// ch4b §6.3-§6.4: J_Pt2W and K_Ax each +-50 % and paired (plant perturbed, controller nominal):
// LQI stays stable, keeps zero steady error, and its worst-case peak error after the inversion
// grows less, relative to its own nominal run, than LQ's (docs/sensitivity.md has the table).
TEST(Scenarios, ParameterUncertaintyLqiRobust) {
  const BenchSetup setup = DefaultSetup();
  RunOptions o;
  o.seed = 7;
  std::map<AxleControllerKind, std::map<std::string, double>> worst_growth;
  for (auto kind : {AxleControllerKind::kLq, AxleControllerKind::kLqi}) {
    o.controller = kind;
    const auto draws = RunParameterUncertainty(setup, TorqueInversion(), o, 30);
    ASSERT_EQ(draws.size(), 91u);
    const double nominal = draws.front().run.peak_error_after_event_rad_s;
    for (const auto& d : draws) {
      EXPECT_TRUE(d.run.stable) << control::ToString(kind) << " " << d.group << " J x" << d.J_Pt2W_scale << " K x"
                                << d.K_Ax_scale;
      if (kind == AxleControllerKind::kLqi) {
        EXPECT_LT(std::abs(d.run.offset_end_rad_s), 0.05);
      }
      double& g = worst_growth[kind][d.group];
      g = std::max(g, d.run.peak_error_after_event_rad_s / nominal);
    }
  }
  for (const char* group : {"J_Pt2W", "K_Ax", "paired"}) {
    EXPECT_LT(worst_growth[AxleControllerKind::kLqi][group], worst_growth[AxleControllerKind::kLq][group]) << group;
  }
}

// ch4b §7 (S2, Figs 4.33-4.37) and §12.17-19: both wheels through the differential.
TEST(Scenarios, TwoWheelManeuver) {
  TimeSeries lq, lqi;
  EXPECT_TRUE(RunNamed("two-wheel", AxleControllerKind::kLq, &lq).stable);
  EXPECT_TRUE(RunNamed("two-wheel", AxleControllerKind::kLqi, &lqi).stable);
  // LQI |e| < 0.1 rad/s while driving at constant references (0.5 s away from mode changes).
  const Window w{lqi};
  for (auto [t0, t1] : std::vector<std::pair<double, double>>{
           {7.5, 19.5}, {21.5, 29.5}, {31.5, 34.5}, {37.5, 42.5}, {45.5, 47.5}, {53.5, 64.5}}) {
    EXPECT_LT(w.MaxAbs("e_left_rad_s", t0, t1), 0.1) << t0;
    EXPECT_LT(w.MaxAbs("e_right_rad_s", t0, t1), 0.1) << t0;
  }
  // LQ's offset grows with the driving moment (394 -> 894 N·m uphill).
  const Window v{lq};
  EXPECT_GT(v.Mean("e_left_rad_s", 25.0, 29.5), 2.0 * v.Mean("e_left_rad_s", 15.0, 19.5));
  EXPECT_GT(v.Mean("e_left_rad_s", 15.0, 19.5), 0.0);
  // Positive driving moment: negative twists, axle/CV twist ratio K_S/K_Ax = 22.3 (ch4b §7.2).
  const double ax = w.Mean("twist_ax_left_rad", 25.0, 29.5);
  const double cv = w.Mean("twist_cv_left_rad", 25.0, 29.5);
  EXPECT_LT(ax, 0.0);
  EXPECT_LT(cv, 0.0);
  EXPECT_NEAR(ax / cv, 22.0, 3.0);
  // The left/right split (35-45 s) makes the differential friction work.
  EXPECT_GT(w.MaxAbs("M_F_nm", 37.5, 42.5), 10.0);
}

// ch4b §3.4 / §12.20: LQI* brings the hub moment to the reference also while the wheels
// accelerate (where the hub sees M_drive minus the inertial moment), and leaves speed tracking
// practically unchanged.
TEST(Scenarios, LqiStarRemovesMomentReductionAndKeepsTracking) {
  TimeSeries lqi, star;
  RunNamed("two-wheel", AxleControllerKind::kLqi, &lqi);
  RunNamed("two-wheel", AxleControllerKind::kLqiStar, &star);
  auto moment_error_at = [](const TimeSeries& s, double t) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < s.rows(); ++i)
      if (std::abs(s.at(i, 0) - t) < std::abs(s.at(best, 0) - t)) best = i;
    return s.at(best, s.column("M_drive_ref_nm")) - s.at(best, s.column("M_sum_nm"));
  };
  // Peak acceleration of the 60 -> 100 rad/s transition (48-53 s) is at 50.5 s.
  const double e_lqi = moment_error_at(lqi, 50.5);
  const double e_star = moment_error_at(star, 50.5);
  EXPECT_GT(e_lqi, 50.0);  // (J_Pt2W + J_W) * 2 * 16 rad/s^2: a real moment reduction
  EXPECT_LT(std::abs(e_star), 0.05 * e_lqi);
  // Constant-moment segments: steady hub-moment error below 1 % of the reference.
  const Window w{star};
  for (auto [t0, t1] : std::vector<std::pair<double, double>>{{15.0, 19.5}, {25.0, 29.5}, {32.0, 34.5}, {56.0, 64.5}}) {
    const double ref = std::abs(w.Mean("M_drive_ref_nm", t0, t1));
    EXPECT_LT(std::abs(w.Mean("M_drive_ref_nm", t0, t1) - w.Mean("M_sum_nm", t0, t1)), 0.01 * ref) << t0;
  }
  // Speed: LQI* and LQI differ insignificantly outside transients (< 0.05 rad/s RMS).
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < star.rows(); ++i) {
    const double t = star.at(i, 0);
    if ((t > 7.5 && t < 19.5) || (t > 21.5 && t < 29.5) || (t > 53.5 && t < 64.5)) {
      const double d = star.at(i, star.column("w_M_left_rad_s")) - lqi.at(i, lqi.column("w_M_left_rad_s"));
      sum += d * d;
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(sum / n), 0.05);
}

// Saturation and anti-windup in the speed loops: with a 1500 N·m machine limit the S1 ramp
// saturates, and LQI still recovers without a windup overshoot.
TEST(Scenarios, SpeedLoopSaturationWithoutWindup) {
  BenchSetup setup = DefaultSetup();
  setup.limits.machine_moment_nm = 1500.0;
  setup.safety.machine_moment_limit_nm = 1500.0;
  setup.safety.max_tracking_error_rad_s = 1e9;  // the loop is under test here, not the monitor
  RunOptions o;
  o.controller = AxleControllerKind::kLqi;
  const RunSummary r = RunScenario(setup, TorqueInversion(), o);
  EXPECT_TRUE(r.saturated);
  EXPECT_LE(r.max_command_nm, 1500.0);
  EXPECT_TRUE(r.stable);
  EXPECT_LT(r.peak_error_rad_s, 20.0);  // the ramp lags while saturated, with no windup overshoot after it
  EXPECT_NEAR(r.peak_error_after_event_rad_s, 5.7, 0.3);  // the inversion itself does not saturate
  EXPECT_LT(std::abs(r.offset_before_event_rad_s), 0.01);
  EXPECT_LT(std::abs(r.offset_end_rad_s), 0.01);
}

// Spec ch4a §3.3 / ch4b: the published gains on the J_W = 0.464 plant with 0.9 ms dead time are
// unstable; the safety monitor trips and the machine moments ramp to zero.
TEST(Scenarios, MismatchTripsSafetyMonitorAndRampsToZero) {
  TimeSeries s;
  const RunSummary r = RunNamed("mismatch", AxleControllerKind::kLqi, &s, 1);
  ASSERT_TRUE(r.tripped);
  EXPECT_FALSE(r.stable);
  EXPECT_EQ(r.trip_reason, bench::TripReason::kDivergence);
  // The first tripped row already carries a ramped command; 0.1 s later (25 kN·m/s) all are zero.
  const std::size_t trip_row = static_cast<std::size_t>(std::llround(r.trip_time_s / 1e-4));
  ASSERT_LT(trip_row + 1001, s.rows());
  EXPECT_EQ(s.at(trip_row - 1, s.column("tripped")), 0.0);
  EXPECT_EQ(s.at(trip_row, s.column("tripped")), 1.0);  // rows carry the applied commands
  const double before = std::abs(s.at(trip_row - 1, s.column("u_left_nm")));
  EXPECT_LE(std::abs(s.at(trip_row, s.column("u_left_nm"))), std::max(0.0, before - 25000.0 * 1e-4) + 1e-9);
  for (std::size_t i = trip_row + 1001; i < s.rows(); ++i) {
    EXPECT_EQ(s.at(i, s.column("u_left_nm")), 0.0);
    EXPECT_EQ(s.at(i, s.column("u_right_nm")), 0.0);
    EXPECT_EQ(s.at(i, s.column("M_drive_cmd_nm")), 0.0);
  }
}

// Same scenario and seed -> bit-identical series; another seed -> different noise.
TEST(Scenarios, SameSeedIsBitIdentical) {
  TimeSeries a, b, c;
  RunNamed("noise", AxleControllerKind::kLqiStar, &a, 1, 42);
  RunNamed("noise", AxleControllerKind::kLqiStar, &b, 1, 42);
  RunNamed("noise", AxleControllerKind::kLqiStar, &c, 1, 43);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(0, std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)));
  EXPECT_NE(0, std::memcmp(a.values.data(), c.values.data(), a.values.size() * sizeof(double)));
}

}  // namespace
}  // namespace velbench::scenario
