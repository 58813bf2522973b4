// SPDX-License-Identifier: Apache-2.0
// NARX torque model (ch. 5.3): the exact-math and file checks of spec ch5 §11 A and B5.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>

#include "velbench/core/fnv1a.hpp"
#include "velbench/core/random.hpp"
#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_evaluator.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/narx/narx_training.hpp"

// Counting operator new (tests/unit/counting_new.hpp): the paths under test must not allocate.
#include "counting_new.hpp"

namespace velbench::narx {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_narx_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// A random model in the trained models' value ranges (weights O(1), feedback contractive).
NarxModel RandomModel(int units, std::uint64_t seed) {
  core::Random rng(seed);
  NarxModel m = NarxModel::Zero(units);
  for (int j = 0; j < kRegressors; ++j) {
    m.mean[j] = rng.Uniform(-20.0, 20.0);
    m.scale[j] = rng.Uniform(0.5, 40.0);
    m.linear[j] = rng.Uniform(-1.0, 1.0);
  }
  for (int k = 1; k <= kOutputLags; ++k)
    m.linear[MomentIndex(k)] = rng.Uniform(-0.2, 0.2) * m.scale[MomentIndex(k)] / 4.0;
  m.y0 = rng.Uniform(-5.0, 5.0);
  for (int i = 0; i < units; ++i) {
    for (double& s : m.dilation[i]) s = rng.Uniform(-1.0, 1.0);
    m.translation[i] = rng.Uniform(-1.0, 1.0);
    m.output_weight[i] = rng.Uniform(-10.0, 10.0);
  }
  m.description = "random test model";
  return m;
}

NarxData RandomData(std::size_t n, std::uint64_t seed) {
  core::Random rng(seed);
  NarxData d;
  for (std::size_t k = 0; k < n; ++k)
    d.Push(0.01 * static_cast<double>(k), rng.Uniform(0.0, 35.0), rng.Uniform(0.0, 100.0), rng.Uniform(0.0, 120.0),
           rng.Uniform(-50.0, 200.0));
  return d;
}

// --- A1: logistic unit ----------------------------------------------------------------------------

TEST(NarxLogistic, A1_HalfAtZeroSymmetricAndFiniteUpTo1e3) {
  EXPECT_EQ(Logistic(0.0), 0.5);
  for (double z = -1000.0; z <= 1000.0; z += 0.37) {
    const double f = Logistic(z), g = Logistic(-z);
    ASSERT_TRUE(std::isfinite(f)) << z;
    ASSERT_GE(f, 0.0);
    ASSERT_LE(f, 1.0);
    ASSERT_NEAR(f + g, 1.0, 1e-15) << z;  // spec §11 A1
  }
  EXPECT_EQ(Logistic(1000.0), 1.0);
  EXPECT_EQ(Logistic(-1000.0), 0.0);
  EXPECT_TRUE(std::isfinite(Logistic(1e308)));
  EXPECT_TRUE(std::isfinite(Logistic(-1e308)));
  EXPECT_NEAR(Logistic(1.0), 1.0 / (1.0 + std::exp(-1.0)), 1e-16);
}

// --- A3: regressor order and impulse ----------------------------------------------------------------

TEST(NarxRegressors, A3_OrderAndNames) {
  EXPECT_EQ(kRegressors, 19);  // spec §6.3: m = 19
  EXPECT_EQ(VxIndex(0), 0);
  EXPECT_EQ(VxIndex(4), 4);
  EXPECT_EQ(PedalIndex(0), 5);
  EXPECT_EQ(OmegaIndex(0), 10);
  EXPECT_EQ(MomentIndex(1), 15);
  EXPECT_EQ(MomentIndex(4), 18);
  EXPECT_EQ(RegressorName(0), "vx_m_s[t-0]");
  EXPECT_EQ(RegressorName(9), "pedal_pct[t-4]");
  EXPECT_EQ(RegressorName(10), "omega_rad_s[t-0]");
  EXPECT_EQ(RegressorName(15), "me_nm[t-1]");
  EXPECT_EQ(RegressorName(18), "me_nm[t-4]");
}

TEST(NarxRegressors, A3_ImpulseAppearsInTheRightSlots) {
  NarxEvaluator ev(NarxModel::Zero(2));  // output 0: the moment lags hold only measured values
  const int t0 = 7;
  // One input at a time carries an impulse of 1 at sample t0; the measured moment one at t0 too.
  for (int signal = 0; signal < 4; ++signal) {
    ev.Reset(0.0);
    for (int t = 0; t < t0 + 8; ++t) {
      const double imp = t == t0 ? 1.0 : 0.0;
      const double me_prev = signal == 3 && t - 1 == t0 ? 1.0 : 0.0;  // M_e(t-1) = M_e(t0) at t = t0 + 1
      ev.Step(signal == 0 ? imp : 0.0, signal == 1 ? imp : 0.0, signal == 2 ? imp : 0.0, me_prev);
      const Regressors& r = ev.last_regressors();
      for (int j = 0; j < kRegressors; ++j) {
        double expected = 0.0;
        const int lag = t - t0;
        if (signal < 3 && lag >= 0 && lag < kInputLags && j == signal * kInputLags + lag) expected = 1.0;
        if (signal == 3 && lag >= 1 && lag <= kOutputLags && j == MomentIndex(lag)) expected = 1.0;
        ASSERT_EQ(r[j], expected) << "signal " << signal << " t " << t << " slot " << RegressorName(j);
      }
    }
  }
}

TEST(NarxRegressors, A3_DataRegressorsMatchTheEvaluator) {
  const NarxData d = RandomData(50, 3);
  NarxEvaluator ev(NarxModel::Zero(0));
  ev.Reset(d.me_nm[0]);
  for (std::size_t t = 0; t < d.size(); ++t) {
    ev.Step(d.vx_m_s[t], d.pedal_pct[t], d.omega_rad_s[t], d.me_nm[t == 0 ? 0 : t - 1]);
    const Regressors r = DataRegressors(d, t);
    for (int j = 0; j < kRegressors; ++j) ASSERT_EQ(ev.last_regressors()[j], r[j]) << t << " " << RegressorName(j);
  }
}

// --- A4: initial history ------------------------------------------------------------------------------

TEST(NarxEvaluator, A4_FirstSampleHold) {
  NarxEvaluator ev(NarxModel::Zero(1));
  ev.Reset(12.5);
  ev.Step(3.0, 20.0, 10.0);
  const Regressors& r = ev.last_regressors();
  for (int k = 0; k < kInputLags; ++k) {
    EXPECT_EQ(r[VxIndex(k)], 3.0);
    EXPECT_EQ(r[PedalIndex(k)], 20.0);
    EXPECT_EQ(r[OmegaIndex(k)], 10.0);
  }
  for (int k = 1; k <= kOutputLags; ++k) EXPECT_EQ(r[MomentIndex(k)], 12.5);
  ev.Step(4.0, 21.0, 11.0);
  EXPECT_EQ(r[VxIndex(0)], 4.0);
  for (int k = 1; k < kInputLags; ++k) EXPECT_EQ(r[VxIndex(k)], 3.0);
  EXPECT_EQ(r[MomentIndex(1)], 0.0);  // the zero model's own output
  for (int k = 2; k <= kOutputLags; ++k) EXPECT_EQ(r[MomentIndex(k)], 12.5);
  // Reset starts over: the same first sample gives the same regressors.
  ev.Reset(12.5);
  ev.Step(3.0, 20.0, 10.0);
  for (int k = 0; k < kInputLags; ++k) EXPECT_EQ(r[VxIndex(k)], 3.0);
}

// --- A5, A6: metrics ---------------------------------------------------------------------------------

TEST(NarxMetrics, A5_FitEq56) {
  const std::vector<double> y = {1.0, 3.0, -2.0, 5.0, 0.5};
  EXPECT_EQ(FitPercent(y, y), 100.0);
  double mean = 0.0;
  for (double v : y) mean += v / 5.0;
  EXPECT_NEAR(FitPercent(y, std::vector<double>(5, mean)), 0.0, 1e-12);
  std::vector<double> worse = y;
  for (double& v : worse) v = -v;
  EXPECT_LT(FitPercent(y, worse), 0.0);
  // By hand: |y - yhat| = 1 for one unit error, |y - mean| from the definition.
  std::vector<double> off = y;
  off[0] += 1.0;
  double dev = 0.0;
  for (double v : y) dev += (v - mean) * (v - mean);
  EXPECT_NEAR(FitPercent(y, off), 100.0 * (1.0 - 1.0 / std::sqrt(dev)), 1e-12);
  EXPECT_TRUE(std::isnan(FitPercent(std::vector<double>(4, 2.0), std::vector<double>(4, 2.0))));
}

TEST(NarxMetrics, A6_PearsonAndRmse) {
  const std::vector<double> y = {1.0, 2.0, 3.0, 4.0};
  const std::vector<double> h = {2.0, 4.0, 6.0, 8.0};
  EXPECT_NEAR(Pearson(y, h), 1.0, 1e-15);
  EXPECT_NEAR(Pearson(y, {4.0, 3.0, 2.0, 1.0}), -1.0, 1e-15);
  EXPECT_NEAR(Rmse(y, h), std::sqrt((1.0 + 4.0 + 9.0 + 16.0) / 4.0), 1e-15);
  EXPECT_TRUE(std::isnan(Pearson(y, {1.0, 1.0, 1.0, 1.0})));  // undefined for a constant signal
}

// --- A8: free run vs one step ------------------------------------------------------------------------

TEST(NarxEvaluator, A8_FreeRunUsesOwnOutputsOneStepUsesMeasured) {
  // M_e(t) = 0.5 M_e(t-1) + SD(t) on raw regressors (mean 0, scale 1).
  NarxModel m = NarxModel::Zero(0);
  m.linear[MomentIndex(1)] = 0.5;
  m.linear[PedalIndex(0)] = 1.0;
  NarxEvaluator ev(m);
  ev.Reset(0.0);
  double expected = 0.0;
  for (int t = 0; t < 10; ++t) {
    expected = 0.5 * expected + 1.0;
    EXPECT_DOUBLE_EQ(ev.Step(0.0, 1.0, 0.0), expected);
  }
  ev.Reset(0.0);
  for (int t = 0; t < 10; ++t) EXPECT_DOUBLE_EQ(ev.Step(0.0, 1.0, 0.0, 10.0), 6.0);
  // Switching back to free run continues from the last output.
  EXPECT_DOUBLE_EQ(ev.Step(0.0, 1.0, 0.0), 0.5 * 6.0 + 1.0);
  // SimulateOneStep / SimulateFreeRun are the two modes over a record.
  const NarxData d = RandomData(200, 5);
  const NarxModel r = RandomModel(3, 9);
  const auto one = SimulateOneStep(r, d), free = SimulateFreeRun(r, d);
  NarxEvaluator check(r);
  check.Reset(d.me_nm[0]);
  for (std::size_t t = 0; t < d.size(); ++t) {
    const Regressors x = DataRegressors(d, t);
    ASSERT_EQ(one[t], r.Output(x)) << t;  // bit-identical: both multiply by 1/scale
  }
  EXPECT_NE(one, free);
}

TEST(NarxEvaluator, OutputMatchesTheFormula) {
  const NarxModel m = RandomModel(10, 11);
  core::Random rng(2);
  Regressors r;
  for (double& x : r) x = rng.Uniform(-50.0, 50.0);
  double y = m.y0;
  for (int j = 0; j < kRegressors; ++j) y += m.linear[j] * (r[j] - m.mean[j]) / m.scale[j];
  for (int i = 0; i < m.units(); ++i) {
    double a = m.translation[i];
    for (int j = 0; j < kRegressors; ++j) a += m.dilation[i][j] * (r[j] - m.mean[j]) / m.scale[j];
    y += m.output_weight[i] / (1.0 + std::exp(-a));
  }
  EXPECT_NEAR(m.Output(r), y, 1e-12);
  EXPECT_EQ(m.parameter_count(), 230);  // spec §6.4: 20 + 21 n for n = 10
}

TEST(NarxEvaluator, StepDoesNotAllocate) {
  NarxEvaluator ev(RandomModel(50, 4));
  ev.Reset(1.0);
  const long long before = velbench::testing::Allocations();
  double sink = 0.0;
  for (int t = 0; t < 10000; ++t) {
    sink += ev.Step(10.0 + 0.001 * t, 30.0, 32.0);
    sink += ev.Step(10.0, 30.0, 32.0, 20.0);
  }
  ev.Reset(0.0);
  const long long after = velbench::testing::Allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// --- B5 and file errors --------------------------------------------------------------------------------

TEST(NarxFile, B5_SaveLoadResimulateBitIdentical) {
  for (int units : {0, 1, 10, 50}) {
    const NarxModel m = RandomModel(units, 100 + units);
    const std::string path = TempPath("roundtrip.narx");
    SaveNarxModel(m, path);
    const NarxModel back = LoadNarxModel(path);
    std::filesystem::remove(path);
    ASSERT_EQ(back.units(), units);
    // Bit for bit is the point of the round trip (NaN payloads and -0.0 included).
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
    EXPECT_EQ(std::memcmp(back.mean.data(), m.mean.data(), sizeof m.mean), 0);
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
    EXPECT_EQ(std::memcmp(back.linear.data(), m.linear.data(), sizeof m.linear), 0);
    EXPECT_EQ(back.y0, m.y0);
    EXPECT_EQ(back.description, m.description);
    EXPECT_EQ(FormatNarxModel(back), FormatNarxModel(m));
    const NarxData d = RandomData(500, 8);
    const auto a = SimulateFreeRun(m, d), b = SimulateFreeRun(back, d);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << units << " units";
  }
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseNarxModel(text, "m.narx");
  } catch (const NarxFileError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string WithChecksum(std::string body) { return body + "checksum fnv1a64 " + core::Fnv1a64Hex(body) + "\n"; }

TEST(NarxFile, ErrorsNameFileAndLine) {
  const std::string good = FormatNarxModel(RandomModel(3, 21));
  ASSERT_EQ(ErrorOf(good), "(no error)");
  // Version mismatch.
  std::string v2 = good;
  v2.replace(0, v2.find('\n'), "velbench-narx 2");
  EXPECT_NE(ErrorOf(v2).find("m.narx:1: version mismatch"), std::string::npos) << ErrorOf(v2);
  EXPECT_NE(ErrorOf("hello\n").find("m.narx:1: not a NARX model file"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("empty file"), std::string::npos);
  // Truncated in the middle of a line, and at a line boundary.
  const std::string cut = good.substr(0, good.size() / 2);
  EXPECT_NE(ErrorOf(cut).find("truncated file"), std::string::npos) << ErrorOf(cut);
  const std::string cut_line = good.substr(0, good.find("unit 1 "));
  EXPECT_NE(ErrorOf(cut_line).find("truncated file"), std::string::npos) << ErrorOf(cut_line);
  // Corrupted: one digit changed -> checksum mismatch on the checksum line.
  std::string corrupt = good;
  const std::size_t y0 = corrupt.find("\ny0 ") + 4;
  corrupt[y0] = corrupt[y0] == '1' ? '2' : '1';
  const int checksum_line = static_cast<int>(std::count(good.begin(), good.end(), '\n'));
  EXPECT_NE(ErrorOf(corrupt).find("m.narx:" + std::to_string(checksum_line) + ": checksum mismatch"), std::string::npos)
      << ErrorOf(corrupt);
  // Bad number, wrong count, unknown key, wrong units (with a valid checksum, so the parser
  // reaches them): each with its line.
  const std::string body = good.substr(0, good.find("checksum "));
  auto replace_line = [&](const std::string& key, const std::string& with) {
    std::string b = body;
    const std::size_t at = b.find("\n" + key) + 1;
    b.replace(at, b.find('\n', at) - at, with);
    return WithChecksum(b);
  };
  const std::string bad_number = replace_line("y0 ", "y0 1.2.3");
  EXPECT_NE(ErrorOf(bad_number).find("bad number '1.2.3'"), std::string::npos) << ErrorOf(bad_number);
  const std::string nan = replace_line("y0 ", "y0 nan");
  EXPECT_NE(ErrorOf(nan).find("not finite"), std::string::npos) << ErrorOf(nan);
  const std::string count = replace_line("linear ", "linear 1 2 3");
  EXPECT_NE(ErrorOf(count).find("expected 19 numbers, got 3"), std::string::npos) << ErrorOf(count);
  const std::string unknown = replace_line("y0 ", "gain 3");
  EXPECT_NE(ErrorOf(unknown).find("unknown key 'gain'"), std::string::npos) << ErrorOf(unknown);
  const std::string motor = replace_line("input omega", "input omega rad/s motor_speed");
  EXPECT_NE(ErrorOf(motor).find("m.narx:5: input 3"), std::string::npos) << ErrorOf(motor);
  const std::string units = replace_line("units ", "units 4");
  EXPECT_NE(ErrorOf(units).find("3 'unit' lines, 'units' says 4"), std::string::npos) << ErrorOf(units);
  EXPECT_NE(ErrorOf(good + "y0 1\n").find("content after the checksum line"), std::string::npos);
  EXPECT_THROW(LoadNarxModel(TempPath("does_not_exist.narx")), NarxFileError);
}

// --- B1 and data files -------------------------------------------------------------------------------

TEST(NarxData, B1_GeneratorIsDeterministic) {
  NarxDataOptions o = NarxDataOptions::Training(3);
  o.duration_s = 60.0;
  const NarxData a = GenerateNarxData(o), b = GenerateNarxData(o);
  ASSERT_EQ(a.size(), 6001u);
  EXPECT_EQ(a.me_nm, b.me_nm);
  EXPECT_EQ(a.pedal_pct, b.pedal_pct);
  o.seed = 4;
  EXPECT_NE(GenerateNarxData(o).me_nm, a.me_nm);
  NarxDataOptions v = NarxDataOptions::Validation(3);
  v.duration_s = 200.0;
  const NarxData val = GenerateNarxData(v);
  double max_pedal = 0.0;
  for (double p : val.pedal_pct) max_pedal = std::max(max_pedal, p);
  EXPECT_LE(max_pedal, 77.0);  // spec §6.6: the validation maneuver's max SD = 77 %
}

TEST(NarxData, ControlUnitLimits) {
  const NarxData d = GenerateNarxData(NarxDataOptions::Training(1));
  double max_me = -1e9, max_power = 0.0, min_me = 1e9;
  for (std::size_t k = 0; k < d.size(); ++k) {
    max_me = std::max(max_me, d.me_nm[k]);
    min_me = std::min(min_me, d.me_nm[k]);
    max_power = std::max(max_power, d.me_nm[k] * d.omega_rad_s[k] * 10.0);
  }
  EXPECT_LE(max_me, 210.0 + 1e-9);  // Table 2.2 peak torque
  EXPECT_GT(max_me, 200.0);
  EXPECT_LT(min_me, -10.0);           // regen on pedal release
  EXPECT_LT(max_power, 68e3 * 1.06);  // 68 kW (the lag and the slip let it overshoot a little)
}

TEST(NarxData, CsvRoundTripAndErrors) {
  NarxDataOptions o = NarxDataOptions::Training(2);
  o.duration_s = 5.0;
  const NarxData d = GenerateNarxData(o);
  const std::string path = TempPath("data.csv");
  WriteNarxCsv(d, path);
  const NarxData back = LoadNarxCsv(path);
  EXPECT_EQ(back.me_nm, d.me_nm);
  EXPECT_EQ(back.omega_rad_s, d.omega_rad_s);
  EXPECT_DOUBLE_EQ(back.sample_period_s, 0.01);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::vector<std::string> lines;
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  auto load_error = [&](const std::vector<std::string>& ls) {
    std::string text;
    for (const auto& l : ls) text += l + "\n";
    WriteText(path, text);
    try {
      LoadNarxCsv(path);
    } catch (const NarxDataError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  auto nan = lines;
  nan[10] = "0.09,nan,1,1,1";
  EXPECT_NE(load_error(nan).find(path + ":11: vx_m_s is not finite"), std::string::npos) << load_error(nan);
  auto gap = lines;
  gap.erase(gap.begin() + 20);
  // Line 21 now holds the sample after the gap.
  EXPECT_NE(load_error(gap).find(path + ":21: time step"), std::string::npos) << load_error(gap);
  auto bad = lines;
  bad[30] = "0.29,1,x,1,1";
  EXPECT_NE(load_error(bad).find(path + ":31: bad number in pedal_pct"), std::string::npos) << load_error(bad);
  EXPECT_NE(load_error({lines.begin(), lines.begin() + 50}).find("too short"), std::string::npos);
  // Fuzz finding (narx_data): with times around 1e10 s the step tolerance (1e-9 |t| = 10 s) let a
  // repeated time through as uniform with a 1 s step; it is named now.
  std::vector<std::string> late = {lines[0]};
  for (int k = 0; k < 100; ++k) late.push_back(std::to_string(10000000000 + k) + ",1,1,1,1");
  late.emplace_back("10000000099,1,1,1,1");
  EXPECT_NE(load_error(late).find(path + ":102: time 10000000099 s does not increase"), std::string::npos)
      << load_error(late);
  EXPECT_NE(load_error({"t_s,vx_m_s,pedal_pct,me_nm", "0,1,1,1"}).find(":1: missing column 'omega_rad_s'"),
            std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace velbench::narx
