// SPDX-License-Identifier: Apache-2.0
// Margins, sensitivity peaks and delay limits as reconstructed in ch4a §7.2 (published gains,
// J_W = 0.1243, alpha_t = 1800 rad/s, T_d = 0.2 ms, T_m = 0.7 ms, exact dead times).
#include "velbench/control/loop_analysis.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "test_support.hpp"

namespace velbench::control {
namespace {

class LoopAnalysisTest : public ::testing::Test {
 protected:
  PlantModel model = testing::DefaultModel();
  LoopController pi = LoopController::Pi(PiGains{});
  LoopController lq = LoopController::Lq(PublishedLq(), model);
  LoopController lqi = LoopController::Lqi(PublishedLqi(), model);
};

// ch4a §7.2, 0.9 ms row: PI M_S 2.38 @ 1348, min PM 59.2 deg @ 367, GM 5.7 dB @ 1374.
TEST_F(LoopAnalysisTest, PiWithDelayMarginsMatchSection72) {
  const FrequencyReport r = AnalyzeFrequency(model, pi, LoopDelays{});
  EXPECT_NEAR(r.Ms, 2.38, 0.01);
  EXPECT_NEAR(r.Ms_omega_rad_s, 1348.0, 5.0);
  EXPECT_NEAR(r.phase_margin_deg, 59.2, 0.5);
  EXPECT_NEAR(r.phase_margin_omega_rad_s, 367.0, 2.0);
  EXPECT_NEAR(r.gain_margin_db, 5.7, 0.1);
  EXPECT_NEAR(r.gain_margin_omega_rad_s, 1374.0, 5.0);
  EXPECT_GT(r.Ms, 2.0);                     // "M_S > 2 with the 0.9 ms delay" (4.3.3.1)
  ASSERT_EQ(r.gain_crossovers.size(), 3u);  // the 42 rad/s anti-resonance: three crossings
  EXPECT_NEAR(r.bandwidth_rad_s, 32.2, 0.3);
}

// ch4a §7.2 ideal rows: M_S = 1 (supremum as w -> inf) and no phase crossover.
TEST_F(LoopAnalysisTest, IdealLoopsHaveUnitSensitivityPeak) {
  for (const auto& c : {pi, lq, lqi}) {
    const FrequencyReport r = AnalyzeFrequency(model, c, LoopDelays::Ideal());
    EXPECT_NEAR(r.Ms, 1.0, 1e-3) << ToString(c.kind);
    EXPECT_TRUE(std::isinf(r.gain_margin_db)) << ToString(c.kind);
  }
  EXPECT_NEAR(AnalyzeFrequency(model, pi, LoopDelays::Ideal()).phase_margin_deg, 75.9, 0.5);
  EXPECT_NEAR(AnalyzeFrequency(model, lq, LoopDelays::Ideal()).phase_margin_deg, 90.4, 0.5);
  EXPECT_NEAR(AnalyzeFrequency(model, lqi, LoopDelays::Ideal()).phase_margin_deg, 82.3, 0.5);
}

// ch4a §7.2, 0.9 ms rows for LQ (74.4 deg @ 302) and LQI (71.8 deg @ 305); |S| < 1 below 1e5.
TEST_F(LoopAnalysisTest, LqAndLqiWithDelayMatchSection72) {
  const FrequencyReport rlq = AnalyzeFrequency(model, lq, LoopDelays{});
  const FrequencyReport rlqi = AnalyzeFrequency(model, lqi, LoopDelays{});
  EXPECT_NEAR(rlq.phase_margin_deg, 74.4, 0.5);
  EXPECT_NEAR(rlq.phase_margin_omega_rad_s, 302.0, 2.0);
  EXPECT_NEAR(rlqi.phase_margin_deg, 71.8, 0.5);
  EXPECT_NEAR(rlqi.phase_margin_omega_rad_s, 305.0, 2.0);
  EXPECT_LT(rlq.Ms, 1.0 + 1e-3);
  EXPECT_LT(rlqi.Ms, 1.0 + 1e-3);
  EXPECT_TRUE(std::isinf(rlq.gain_margin_db));
}

// ch4a §7.2 delay limits: T_m,max = 3.52 ms (PI), 5.48 ms (LQ), 5.10 ms (LQI), +-0.1 ms.
TEST_F(LoopAnalysisTest, LargestStableMeasurementDelayMatchesSection72) {
  EXPECT_NEAR(MaxStableMeasurementDelay(model, pi, LoopDelays{}), 3.5e-3, 0.1e-3);
  EXPECT_NEAR(MaxStableMeasurementDelay(model, lq, LoopDelays{}), 5.5e-3, 0.1e-3);
  EXPECT_NEAR(MaxStableMeasurementDelay(model, lqi, LoopDelays{}), 5.1e-3, 0.1e-3);
}

// The Pade eigenvalue limit agrees with the exact-delay Nyquist result: for PI the dead time
// multiplies the whole loop, so the extra delay it tolerates is min(PM_i / w_i).
TEST_F(LoopAnalysisTest, PadeDelayLimitAgreesWithNyquistDelayMargin) {
  const FrequencyReport r = AnalyzeFrequency(model, pi, LoopDelays{});
  double extra = 1e9;
  for (const auto& c : r.gain_crossovers) extra = std::min(extra, c.margin * std::numbers::pi / 180.0 / c.omega_rad_s);
  EXPECT_NEAR(MaxStableMeasurementDelay(model, pi, LoopDelays{}), 0.7e-3 + extra, 0.02e-3);
}

// ch4a §7.2, T_m = 5 ms: PI unstable (GM -3.4 dB @ 272), LQ and LQI barely stable.
TEST_F(LoopAnalysisTest, FiveMillisecondDelay) {
  LoopDelays d;
  d.T_m_s = 5e-3;
  const FrequencyReport r = AnalyzeFrequency(model, pi, d);
  EXPECT_NEAR(r.gain_margin_db, -3.4, 0.2);
  EXPECT_GT(ClosedLoopSpectralAbscissa(model, pi, d), 0.0);
  EXPECT_LT(ClosedLoopSpectralAbscissa(model, lq, d), 0.0);
  EXPECT_LT(ClosedLoopSpectralAbscissa(model, lqi, d), 0.0);
  EXPECT_NEAR(AnalyzeFrequency(model, lqi, d).gain_margin_db, 0.45, 0.1);
}

// ch4a §8: |N_PI(j 1e5)| = 4.678 (printed 4.678; kp * alpha_t / 1e5 at high frequency).
TEST_F(LoopAnalysisTest, NoiseGainAtSampleRate) {
  EXPECT_NEAR(AnalyzeFrequency(model, pi, LoopDelays{}).noise_gain_at_1e5, 4.68, 0.01);
  EXPECT_NEAR(AnalyzeFrequency(model, lq, LoopDelays{}).noise_gain_at_1e5, 0.0183, 0.0005);
  EXPECT_NEAR(AnalyzeFrequency(model, lqi, LoopDelays{}).noise_gain_at_1e5, 0.0197, 0.0005);
}

// ch4a §3.3: the published gains on a plant with J_W = 0.464 and 0.9 ms dead time are unstable,
// a pole pair near +1.1 +- j832 (LQ) and +2.3 +- j832 (LQI).
TEST_F(LoopAnalysisTest, PublishedGainsOnTableHubInertiaAreUnstable) {
  const PlantModel table_plant = testing::DefaultModel(0.464);
  EXPECT_NEAR(ClosedLoopSpectralAbscissa(table_plant, lq, LoopDelays{}), 1.1, 0.3);
  EXPECT_NEAR(ClosedLoopSpectralAbscissa(table_plant, lqi, LoopDelays{}), 2.3, 0.3);
  // Without the dead times both stay stable (same section).
  EXPECT_LT(ClosedLoopSpectralAbscissa(table_plant, lq, LoopDelays::Ideal()), 0.0);
  EXPECT_LT(ClosedLoopSpectralAbscissa(table_plant, lqi, LoopDelays::Ideal()), 0.0);
}

}  // namespace
}  // namespace velbench::control
