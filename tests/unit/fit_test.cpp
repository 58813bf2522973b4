// SPDX-License-Identifier: Apache-2.0
// Offline identification (issue 7 items 1-2): the three fits recover known parameters from
// synthetic logs with stated noise, bad logs are rejected with file:line, and an excitation that
// cannot identify the parameters is reported, never returned as a good fit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "velbench/fit/battery_fit.hpp"
#include "velbench/fit/coastdown_fit.hpp"
#include "velbench/fit/fit_log.hpp"
#include "velbench/fit/plant_fit.hpp"
#include "velbench/fit/synthetic_logs.hpp"
#include "velbench/loop/bench_config.hpp"

namespace velbench::fit {
namespace {

bench::ThreeMassPlant<double> DefaultTruth() {
  const loop::BenchConfig cfg = loop::LoadBenchConfig(std::string(VELBENCH_SOURCE_DIR) + "/config/bench/default.yaml");
  return bench::ThreeMassPlant<double>::FromTable(cfg.loop.plant);
}

// ±30 %, mixed signs, so no parameter starts on the right side of every other.
bench::ThreeMassPlant<double> Perturbed(const bench::ThreeMassPlant<double>& p) {
  return {p.J_T * 1.3, p.J_W * 0.7, p.J_Pt2W * 1.3, p.K_S * 0.7, p.D_S * 1.3, p.K_Ax * 1.3, p.D_Ax * 0.7};
}

void PrintParameters(const std::vector<FittedParameter>& ps, const std::vector<double>& truth) {
  for (std::size_t i = 0; i < ps.size(); ++i) {
    std::printf("  %-10s %14.6g +- %-11.3g truth %-12.6g error %+.3f %%\n", ps[i].name.c_str(), ps[i].value,
                ps[i].std_dev, truth[i], 100.0 * (ps[i].value / truth[i] - 1.0));
  }
}

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          ("velbench_fit_" + std::to_string(::getpid()) + "_" + info->name() + "_" + name))
      .string();
}

TEST(PlantFit, RecoversAllSevenFromTenSecondsAtTenKilohertz) {
  const auto truth = DefaultTruth();
  PlantSynthOptions synth;  // 10 s, 10 kHz, 0.01 rad/s on machine and hub speed
  const PlantLog log = SynthesizePlantLog(truth, synth);
  PlantFitOptions options;
  options.initial = Perturbed(truth);
  const PlantFitSummary s = FitPlant(log, options);
  const std::vector<double> want = {truth.J_T, truth.J_W, truth.J_Pt2W, truth.K_S, truth.D_S, truth.K_Ax, truth.D_Ax};
  std::printf(
      "plant fit: %d iterations, %.2f s, rmse %.4g rad/s, fit %.3f %%, free run %.4g rad/s, gap %.3g, cond %.3g\n",
      s.solver.iterations, s.solver.wall_s, s.machine_speed.rmse, s.machine_speed.fit_percent, s.free_run_rmse_rad_s,
      s.max_continuity_gap, s.conditioning.condition_number);
  PrintParameters(s.parameters, want);
  EXPECT_TRUE(s.solver.converged) << s.solver.message;
  EXPECT_FALSE(s.conditioning.ill_conditioned) << s.conditioning.warning;
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(s.parameters[i].value / want[i], 1.0, 0.02) << s.parameters[i].name;
    // The stated std must be honest: the error is within 4 sigma.
    EXPECT_LT(std::abs(s.parameters[i].value - want[i]), 4.0 * s.parameters[i].std_dev) << s.parameters[i].name;
  }
  EXPECT_NEAR(s.noise_estimate_rad_s, synth.noise_rad_s, 0.1 * synth.noise_rad_s);
}

// Zero input: nothing moves, nothing can be learnt; a clear error before any optimisation.
TEST(PlantFit, ZeroExcitationIsAnError) {
  PlantLog log;
  log.source = "zero.csv";
  log.step_s = 1e-4;
  log.machine_moment_nm.assign(20000, 0.0);
  log.side_moment_nm.assign(20000, 0.0);
  log.omega_machine_rad_s.assign(20000, 0.0);
  try {
    FitPlant(log, {});
    FAIL() << "expected IdentificationError";
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("no excitation"), std::string::npos) << e.what();
  }
}

TEST(PlantFit, TooShortIsAnError) {
  PlantSynthOptions synth;
  synth.duration_s = 0.5;
  const PlantLog log = SynthesizePlantLog(DefaultTruth(), synth);
  EXPECT_THROW(FitPlant(log, {}), IdentificationError);
}

// A 1 Hz machine moment only (far below the 17 and 208 Hz modes, no side moment): the shaft
// constants do not show in the data. The fit must say so instead of returning numbers.
TEST(PlantFit, LowFrequencyOnlyExcitationIsIllConditioned) {
  const auto truth = DefaultTruth();
  PlantSynthOptions synth;
  synth.duration_s = 2.0;
  synth.low_frequency_only_nm = 100.0;
  const PlantLog log = SynthesizePlantLog(truth, synth);
  PlantFitOptions options;
  options.initial = Perturbed(truth);
  options.max_iterations = 15;  // the verdict does not depend on convergence; keep the test fast
  const PlantFitSummary s = FitPlant(log, options);
  std::printf("low-frequency excitation: %s\n", s.conditioning.warning.c_str());
  EXPECT_TRUE(s.conditioning.ill_conditioned);
  EXPECT_NE(s.conditioning.warning.find("ILL-CONDITIONED"), std::string::npos);
}

TEST(BatteryFit, RecoversTwoRcCircuitAndOcvWithinFivePercent) {
  const EquivalentCircuit truth = DefaultBatteryTruth();
  BatterySynthOptions synth;  // 1 Hz, 20 mV voltage noise, SOC 0.9 -> 0.2
  const BatteryLog log = SynthesizeBatteryLog(truth, synth);
  for (const bool heuristic_start : {true, false}) {
    BatteryFitOptions options;
    if (!heuristic_start) {  // ±30 % start, mixed signs
      EquivalentCircuit start = truth;
      start.R0_ohm *= 1.3;
      start.R1_ohm *= 0.7;
      start.C1_f *= 1.3;
      start.R2_ohm *= 0.7;
      start.C2_f *= 1.3;
      options.initial = start;
    }
    const BatteryFitSummary s = FitBattery(log, options);
    std::printf("battery fit (%s start): %d iterations, %.3f s, rmse %.4g V, cond %.3g\n",
                heuristic_start ? "heuristic" : "±30 %", s.solver.iterations, s.solver.wall_s, s.voltage.rmse,
                s.conditioning.condition_number);
    std::vector<double> want = {truth.R0_ohm, truth.R1_ohm, truth.C1_f, truth.R2_ohm, truth.C2_f};
    for (double soc : s.circuit.ocv_soc) want.push_back(truth.Ocv(soc));
    PrintParameters(s.parameters, want);
    EXPECT_TRUE(s.solver.converged) << s.solver.message;
    EXPECT_FALSE(s.conditioning.ill_conditioned) << s.conditioning.warning;
    ASSERT_EQ(s.parameters.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_NEAR(s.parameters[i].value / want[i], 1.0, 0.05) << s.parameters[i].name;
      EXPECT_LT(std::abs(s.parameters[i].value - want[i]), 4.0 * s.parameters[i].std_dev) << s.parameters[i].name;
    }
  }
}

TEST(BatteryFit, ConstantCurrentIsAnError) {
  BatteryLog log;
  log.source = "flat.csv";
  log.step_s = 1.0;
  log.current_a.assign(3600, 10.0);
  log.voltage_v.assign(3600, 370.0);
  for (int k = 0; k < 3600; ++k) log.soc.push_back(0.9 - 0.5 * k / 3600.0);
  EXPECT_THROW(FitBattery(log, {}), IdentificationError);
}

TEST(CoastdownFit, RecoversRoadLoadWithinTwoPercent) {
  const RoadLoadCoefficients truth = DefaultCoastdownTruth();
  CoastdownSynthOptions synth;  // 130 -> 11 km/h, 100 Hz, 0.01 m/s noise
  const CoastdownLog log = SynthesizeCoastdownLog(truth, synth);
  const CoastdownFitSummary s = FitCoastdown(log, {});
  std::printf("coast-down fit: %d iterations, %.3f s, rmse %.4g m/s, regression start %.4g %.4g %.4g\n",
              s.solver.iterations, s.solver.wall_s, s.speed.rmse, s.regression.F0_n, s.regression.F1_n_per_m_s,
              s.regression.F2_n_per_m2_s2);
  const std::vector<double> want = {truth.F0_n, truth.F1_n_per_m_s, truth.F2_n_per_m2_s2};
  PrintParameters(s.parameters, want);
  EXPECT_TRUE(s.solver.converged) << s.solver.message;
  EXPECT_FALSE(s.conditioning.ill_conditioned) << s.conditioning.warning;
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(s.parameters[i].value / want[i], 1.0, 0.02) << s.parameters[i].name;
    EXPECT_LT(std::abs(s.parameters[i].value - want[i]), 4.0 * s.parameters[i].std_dev) << s.parameters[i].name;
  }
}

TEST(CoastdownFit, NarrowSpeedRangeAndMissingMassAreErrors) {
  CoastdownSynthOptions synth;
  synth.v0_m_s = 20.0;
  synth.v_end_m_s = 15.0;
  CoastdownLog log = SynthesizeCoastdownLog(DefaultCoastdownTruth(), synth);
  EXPECT_THROW(FitCoastdown(log, {}), IdentificationError);
  log = SynthesizeCoastdownLog(DefaultCoastdownTruth(), {});
  log.mass_kg.reset();
  try {
    FitCoastdown(log, {});
    FAIL() << "expected IdentificationError";
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
}

// Logs written by the writers read back to the same numbers (shortest round-trip decimals).
TEST(FitLog, RoundTripsAllThreeLogs) {
  PlantSynthOptions ps;
  ps.duration_s = 0.01;
  const PlantLog plant = SynthesizePlantLog(DefaultTruth(), ps);
  const std::string p1 = TempPath("plant.csv");
  WritePlantLog(p1, plant, {"synthetic: test"});
  const PlantLog back = ReadPlantLog(p1);
  EXPECT_EQ(back.omega_machine_rad_s, plant.omega_machine_rad_s);
  EXPECT_EQ(back.omega_hub_rad_s, plant.omega_hub_rad_s);
  EXPECT_EQ(back.side_moment_nm, plant.side_moment_nm);
  EXPECT_NEAR(back.step_s, 1e-4, 1e-12);
  std::filesystem::remove(p1);

  const CoastdownLog coast = SynthesizeCoastdownLog(DefaultCoastdownTruth(), {});
  const std::string p2 = TempPath("coast.csv");
  WriteCoastdownLog(p2, coast);
  const CoastdownLog cb = ReadCoastdownLog(p2);
  EXPECT_EQ(cb.speed_m_s, coast.speed_m_s);
  ASSERT_TRUE(cb.mass_kg && cb.rotational_mass_factor);
  EXPECT_EQ(*cb.mass_kg, *coast.mass_kg);
  EXPECT_EQ(*cb.rotational_mass_factor, *coast.rotational_mass_factor);
  std::filesystem::remove(p2);
}

// Every malformed log names its file and line.
TEST(FitLog, BadLogsAreRejectedWithFileAndLine) {
  struct Case {
    const char* what;
    std::string text;
    int line;
    const char* message;
  };
  const std::string head = "time_s,current_a,voltage_v,soc\n";
  const std::vector<Case> cases = {
      {"NaN", head + "0,1,370,0.5\n1,1,nan,0.5\n2,1,370,0.5\n3,1,370,0.5\n", 3, "not finite"},
      {"non-monotonic time", head + "0,1,370,0.5\n1,1,370,0.5\n0.5,1,370,0.5\n3,1,370,0.5\n", 4, "not increasing"},
      {"gap", head + "0,1,370,0.5\n1,1,370,0.5\n2,1,370,0.5\n5,1,370,0.5\n6,1,370,0.5\n", 5, "gap"},
      {"text cell", head + "0,1,370,0.5\n1,x,370,0.5\n2,1,370,0.5\n", 3, "not a number"},
      {"short row", head + "0,1,370,0.5\n1,1,370\n2,1,370,0.5\n", 3, "expected 4 cells"},
      {"unknown column", "time_s,current_a,voltage_v,soc,temp\n0,1,370,0.5,1\n", 1, "unknown column"},
      {"missing column", "time_s,current_a,voltage_v\n0,1,370\n", 1, "missing column"},
      {"soc in percent", head + "0,1,370,50\n1,1,370,50\n2,1,370,50\n", 2, "outside [0, 1]"},
      {"no header", "0,1,370,0.5\n", 1, "no header"},
      // Fuzz finding (coastdown_log): -1e308, 0, 1e308 gave an infinite sample period.
      {"time beyond 1e9 s", head + "-1e308,1,370,0.5\n0,1,370,0.5\n1e308,1,370,0.5\n", 2,
       "time_s -1e+308 is outside +-1e+09 s"},
  };
  for (const auto& c : cases) {
    const std::string path = TempPath("bad.csv");
    {
      std::ofstream out(path);
      out << "# a comment line\n" << c.text;
    }
    try {
      ReadBatteryLog(path);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const FitLogError& e) {
      EXPECT_EQ(e.line(), c.line + 1) << c.what << ": " << e.what();  // +1: the comment line
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.what << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
    }
    std::filesystem::remove(path);
  }
  EXPECT_THROW(ReadPlantLog("/nonexistent/velbench_fit.csv"), FitLogError);
}

}  // namespace
}  // namespace velbench::fit
