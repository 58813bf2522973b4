// SPDX-License-Identifier: Apache-2.0
// Unit tests of the battery equivalent-circuit model (spec ch2 §11, reference values §14).
//
// Usage: built into vehicle_test; run `vehicle_test --gtest_filter='Battery*'`.

#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/energy_meter.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace velbench::vehicle {
namespace {

constexpr double kRoomK = 298.15;
constexpr double kRoomC = 25.0;

double Rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

// spec ch2 §14: cell V_OC,dis at 25 °C (T in °C, §11.3).
TEST(BatteryOcv, DischargeBranchMatchesSpecTable) {
  const BatteryParams p;
  const std::array<double, 5> soc = {0.1, 0.2, 0.5, 0.8, 0.9};
  const std::array<double, 5> want = {3.1794, 3.2247, 3.2590, 3.2931, 3.3058};
  for (std::size_t k = 0; k < soc.size(); ++k) {
    EXPECT_NEAR(Battery::OcvDischargeCell(p, soc[k], kRoomC), want[k], 5e-4) << "SOC " << soc[k];
  }
}

// spec ch2 §14 with the b2 sign fixed (§11.3, §15 item 12).
TEST(BatteryOcv, ChargeBranchMatchesSpecTable) {
  const BatteryParams p;
  const std::array<double, 5> soc = {0.1, 0.2, 0.5, 0.8, 0.9};
  const std::array<double, 5> want = {3.3144, 3.3524, 3.3873, 3.4243, 3.4418};
  for (std::size_t k = 0; k < soc.size(); ++k) {
    EXPECT_NEAR(Battery::OcvChargeCell(p, soc[k], kRoomC), want[k], 5e-4) << "SOC " << soc[k];
  }
}

// spec ch2 §11.3: with b2 = +35 the charge branch stays bounded up to SOC = 1 (the literal sign
// reaches ~1e15 V), and the SOC clamp to 1 - 1e-6 keeps exp(-a6/(1 - SOC)) finite.
TEST(BatteryOcv, BranchesStayFiniteAtTheSocBounds) {
  const BatteryParams p;
  for (double soc : {0.0, 1.0, 1.5, -0.5}) {
    const double dis = Battery::OcvDischargeCell(p, soc, kRoomC);
    const double ch = Battery::OcvChargeCell(p, soc, kRoomC);
    EXPECT_TRUE(std::isfinite(dis) && std::isfinite(ch)) << "SOC " << soc;
    EXPECT_GT(dis, 2.0);
    EXPECT_LT(ch, 4.0);
  }
  // Out-of-range SOC is clamped, not extrapolated.
  EXPECT_EQ(Battery::OcvDischargeCell(p, 1.5, kRoomC), Battery::OcvDischargeCell(p, 1.0, kRoomC));
  EXPECT_EQ(Battery::OcvChargeCell(p, -0.5, kRoomC), Battery::OcvChargeCell(p, 0.0, kRoomC));
}

// spec ch2 §14: pack V_OC,dis at SOC 0.5, 25 °C is 114 x 3.259 = 371.5 V; N_s scaling of §11.7.
TEST(BatteryOcv, PackOpenCircuitVoltageAtHalfSoc) {
  const BatteryParams p;
  EXPECT_NEAR(114.0 * Battery::OcvDischargeCell(p, 0.5, kRoomC), 371.5, 0.05);
  Battery battery(p, 0.5, kRoomK);
  const BatteryStep s = battery.StepCurrent(0.0, 0.0);  // at rest, I* = 0 -> discharge branch
  EXPECT_NEAR(s.ocv_v, 371.5, 0.05);
  EXPECT_DOUBLE_EQ(s.ocv_v, 114.0 * Battery::OcvDischargeCell(p, 0.5, kRoomC));
}

// spec ch2 §14: R_s, C_s, R_l (1C), C_l, R_o at SOC 0.5, 298.15 K, Δϑ = 0 (eq. 2.70-2.74).
TEST(BatteryLam, CellParametersAtHalfSoc) {
  const BatteryParams p;
  EXPECT_LT(Rel(Battery::RsCell(p, 0.5, kRoomK), 15.08e-3), 0.005);
  EXPECT_LT(Rel(Battery::CsCell(p, 0.5, kRoomK), 863.2), 0.005);
  EXPECT_LT(Rel(Battery::RlCell(p, 0.5, kRoomK, 1.0), 34.76e-3), 0.005);
  EXPECT_LT(Rel(Battery::ClCell(p, 0.5, kRoomK), 4423.0), 0.005);
  EXPECT_LT(Rel(Battery::RoCell(p, 0.5, kRoomK), 82.41e-3), 0.005);
}

// spec ch2 §14: cell time constants tau_S = R_s C_s = 13.0 s, tau_L = R_l C_l = 153.8 s (1C).
TEST(BatteryLam, TimeConstantsAtHalfSoc) {
  const BatteryParams p;
  EXPECT_NEAR(Battery::RsCell(p, 0.5, kRoomK) * Battery::CsCell(p, 0.5, kRoomK), 13.0, 0.05);
  EXPECT_NEAR(Battery::RlCell(p, 0.5, kRoomK, 1.0) * Battery::ClCell(p, 0.5, kRoomK), 153.8, 0.05);
}

// spec ch2 §14: R_l,cell at SOC 0.5 vs C-rate (printed to 0.1 mOhm, so +-0.05 mOhm).
TEST(BatteryLam, SlowResistanceVersusCRate) {
  const BatteryParams p;
  const std::array<double, 6> rate = {0.05, 0.1, 0.5, 1.0, 2.0, 3.0};
  const std::array<double, 6> want_mohm = {205.4, 131.1, 49.9, 34.8, 25.4, 21.7};
  for (std::size_t k = 0; k < rate.size(); ++k) {
    EXPECT_NEAR(Battery::RlCell(p, 0.5, kRoomK, rate[k]) * 1e3, want_mohm[k], 0.05) << "C-rate " << rate[k];
  }
  // spec ch2 §15 item 20: the C-rate is clamped at min_c_rate, so R_l stays finite at rest.
  EXPECT_EQ(Battery::RlCell(p, 0.5, kRoomK, 0.0), Battery::RlCell(p, 0.5, kRoomK, p.min_c_rate));
}

// spec ch2 §14: R_o,cell at SOC 0.5 vs temperature (ϑ in K in eq. 2.74).
TEST(BatteryLam, OhmicResistanceVersusTemperature) {
  const BatteryParams p;
  const std::array<double, 5> t_C = {0.0, 10.0, 23.0, 25.0, 40.0};
  const std::array<double, 5> want_mohm = {142.8, 98.9, 83.7, 82.4, 76.2};
  for (std::size_t k = 0; k < t_C.size(); ++k) {
    EXPECT_NEAR(Battery::RoCell(p, 0.5, 273.15 + t_C[k]) * 1e3, want_mohm[k], 0.05) << t_C[k] << " °C";
  }
}

// spec ch2 §11.1 / §14: 364.8 V nominal, 69 Ah, about 25.2 kWh.
TEST(BatteryPack, NominalVoltageAndCapacity) {
  const Battery battery(BatteryParams{}, 0.5, kRoomK);
  EXPECT_DOUBLE_EQ(battery.nominal_voltage_v(), 364.8);
  EXPECT_DOUBLE_EQ(battery.capacity_ah(), 69.0);
  EXPECT_NEAR(battery.nominal_voltage_v() * battery.capacity_ah() / 1e3, 25.2, 0.05);
}

// spec ch2 §11.7 / §14: the pack resistance is R_o N_s/N_p = 0.188 Ohm (not x 5700). With dt = 0
// no state moves, so the voltage difference of two currents is the instantaneous resistance.
TEST(BatteryPack, InstantaneousResistanceScalesWithSeriesOverParallel) {
  Battery battery(BatteryParams{}, 0.5, kRoomK);
  const double v0 = battery.StepCurrent(0.0, 0.0).voltage_v;
  const double v100 = battery.StepCurrent(100.0, 0.0).voltage_v;
  EXPECT_NEAR((v0 - v100) / 100.0, 0.188, 5e-4);
  EXPECT_EQ(battery.soc(), 0.5);
  EXPECT_EQ(battery.temperature_K(), kRoomK);
}

// spec ch2 §11.6 / §11.8: constant-power discharge, 20 kW for 30 min at dt = 1 s.
TEST(BatteryStepPower, ConstantPowerDischargeLowersSocMonotonically) {
  const BatteryParams p;
  Battery battery(p, 0.9, kRoomK);
  const double v_min = p.cell_v_min * p.cells_series, v_max = p.cell_v_max * p.cells_series;
  double soc_prev = battery.soc();
  double charge_as = 0.0;
  for (int k = 0; k < 1800; ++k) {
    const BatteryStep s = battery.StepPower(20e3, 1.0);
    ASSERT_LT(s.soc, soc_prev) << "step " << k;
    ASSERT_GT(s.current_a, 0.0);
    ASSERT_GE(s.voltage_v, v_min);
    ASSERT_LE(s.voltage_v, v_max);
    ASSERT_FALSE(s.voltage_limited);
    soc_prev = s.soc;
    charge_as += s.current_a * 1.0;
  }
  // Coulomb counting (2.69) with the 1/3600 of §15 item 23: 10 kWh out of ~25 kWh.
  EXPECT_NEAR(battery.soc(), 0.9 - charge_as / (3600.0 * 69.0), 1e-12);
  EXPECT_GT(battery.soc(), 0.4);
  EXPECT_LT(battery.soc(), 0.55);
}

// spec ch2 §2 (I < 0 while charging) / §11.6: -10 kW for 30 min raises the SOC every step.
TEST(BatteryStepPower, ConstantPowerChargeRaisesSoc) {
  const BatteryParams p;
  Battery battery(p, 0.3, kRoomK);
  const double v_min = p.cell_v_min * p.cells_series, v_max = p.cell_v_max * p.cells_series;
  double soc_prev = battery.soc();
  double charge_as = 0.0;
  for (int k = 0; k < 1800; ++k) {
    const BatteryStep s = battery.StepPower(-10e3, 1.0);
    ASSERT_GT(s.soc, soc_prev) << "step " << k;
    ASSERT_LT(s.current_a, 0.0);
    ASSERT_GE(s.voltage_v, v_min);
    ASSERT_LE(s.voltage_v, v_max);
    ASSERT_FALSE(s.voltage_limited);
    soc_prev = s.soc;
    charge_as += s.current_a * 1.0;
  }
  // 5 kWh at the terminals (~13 Ah at ~390 V on the charge branch) on 69 Ah: ~0.3 -> ~0.49.
  EXPECT_NEAR(battery.soc(), 0.3 - charge_as / (3600.0 * 69.0), 1e-12);
  EXPECT_GT(battery.soc(), 0.45);
  EXPECT_LT(battery.soc(), 0.52);
}

// spec ch2 §11.8 item 1 / §15 item 19: V_S and V_L are drops under discharge. The terminal voltage
// sits below the OCV in discharge and above it in charge, and the gap widens while the RC links
// charge up (with the printed "+V_S + V_L" it would shrink in discharge).
TEST(BatteryStepCurrent, VoltageUnderLoadBelowOcvInDischargeAboveInCharge) {
  for (double current_a : {69.0, -69.0}) {  // +-1C
    Battery battery(BatteryParams{}, 0.5, kRoomK);
    const BatteryStep first = battery.StepCurrent(current_a, 0.1);
    BatteryStep last = first;
    for (int k = 0; k < 600; ++k) last = battery.StepCurrent(current_a, 0.1);  // 60 s
    const double gap_first = first.voltage_v - first.ocv_v, gap_last = last.voltage_v - last.ocv_v;
    if (current_a > 0.0) {
      EXPECT_LT(gap_first, 0.0);
      EXPECT_LT(gap_last, gap_first - 1.0);  // R_s I_cell alone is ~0.034 Ohm x 69 A = 2.4 V
    } else {
      EXPECT_GT(gap_first, 0.0);
      EXPECT_GT(gap_last, gap_first + 1.0);
    }
  }
}

// spec ch2 §11.3 (branch selection by I*): after a sustained charge the charge OCV is in use.
TEST(BatteryStepCurrent, BranchFollowsTheFilteredCurrent) {
  const BatteryParams p;
  Battery battery(p, 0.5, kRoomK);
  BatteryStep s = battery.StepCurrent(-30.0, 1.0);
  for (int k = 0; k < 120; ++k) s = battery.StepCurrent(-30.0, 1.0);
  const BatteryStep now = battery.StepCurrent(0.0, 0.0);
  EXPECT_DOUBLE_EQ(now.ocv_v,
                   p.cells_series * Battery::OcvChargeCell(p, battery.soc(), battery.temperature_K() - 273.15));
}

// spec ch2 §11.8 (2.77): the exact exponential update makes the RC response independent of the
// step size for a held current (only the slow SOC/temperature drift of the parameters differs).
TEST(BatteryStepCurrent, RcResponseIndependentOfStepSize) {
  Battery coarse(BatteryParams{}, 0.6, kRoomK), fine(BatteryParams{}, 0.6, kRoomK);
  for (int k = 0; k < 600; ++k) coarse.StepCurrent(60.0, 0.1);   // 60 s at 100 ms
  for (int k = 0; k < 60000; ++k) fine.StepCurrent(60.0, 1e-3);  // 60 s at 1 ms
  const double v_coarse = coarse.StepCurrent(60.0, 0.0).voltage_v;
  const double v_fine = fine.StepCurrent(60.0, 0.0).voltage_v;
  EXPECT_NEAR(v_coarse, v_fine, 1e-3);  // 1 mV on ~365 V
  EXPECT_NEAR(coarse.soc(), fine.soc(), 1e-12);
}

// spec ch2 §10.4 (algebraic loop): unlimited requests are met exactly.
TEST(BatteryStepPower, DeliversTheRequestedPower) {
  for (double power_w : {1.0, 5e3, 20e3, 45e3, -1.0, -20e3}) {
    Battery battery(BatteryParams{}, 0.6, kRoomK);
    for (int k = 0; k < 100; ++k) {
      const BatteryStep s = battery.StepPower(power_w, 1e-2);
      ASSERT_FALSE(s.voltage_limited) << power_w << " W";
      ASSERT_LT(std::abs(s.voltage_v * s.current_a - power_w), 1e-6 * std::abs(power_w)) << power_w << " W";
      ASSERT_EQ(s.power_w, s.voltage_v * s.current_a);
    }
  }
}

// spec ch2 §10.4 / §11.8: an absurd power is cut so that V sits at the pack limit.
TEST(BatteryStepPower, AbsurdPowerIsVoltageLimited) {
  const BatteryParams p;
  const double v_min = p.cell_v_min * p.cells_series, v_max = p.cell_v_max * p.cells_series;
  {
    Battery battery(p, 0.5, kRoomK);
    const BatteryStep s = battery.StepPower(5e6, 1e-3);
    EXPECT_TRUE(s.voltage_limited);
    EXPECT_NEAR(s.voltage_v, v_min, 1e-9 * v_min);
    EXPECT_GT(s.current_a, 0.0);
    EXPECT_LT(s.power_w, 5e6);
    EXPECT_NEAR(s.power_w, s.voltage_v * s.current_a, 1e-9 * s.power_w);
  }
  {
    Battery battery(p, 0.5, kRoomK);
    const BatteryStep s = battery.StepPower(-5e6, 1e-3);
    EXPECT_TRUE(s.voltage_limited);
    EXPECT_NEAR(s.voltage_v, v_max, 1e-9 * v_max);
    EXPECT_LT(s.current_a, 0.0);
    EXPECT_GT(s.power_w, -5e6);
  }
}

// spec ch2 §10.4 / §11.4: per step, V_OC I dt = P dt + loss dt.
TEST(BatteryStepPower, EnergyBookkeepingPerStep) {
  Battery battery(BatteryParams{}, 0.7, kRoomK);
  const double dt_s = 0.05;
  for (int k = 0; k < 2000; ++k) {
    const double power_w = 30e3 * std::sin(0.01 * k);  // traction and recuperation
    const BatteryStep s = battery.StepPower(power_w, dt_s);
    const double chemical_j = s.ocv_v * s.current_a * dt_s;
    const double terminal_plus_loss_j = s.power_w * dt_s + s.loss_w * dt_s;
    ASSERT_LE(std::abs(chemical_j - terminal_plus_loss_j), 1e-9 * std::max(std::abs(chemical_j), 1e-12)) << k;
  }
}

// spec ch2 §11.4 (2.67): sustained 120 A (max continuous, §11.1) heats the pack.
TEST(BatteryThermal, TemperatureRisesUnderSustainedCurrent) {
  Battery battery(BatteryParams{}, 0.9, kRoomK);
  double t_prev = battery.temperature_K();
  for (int k = 0; k < 600; ++k) {
    const BatteryStep s = battery.StepCurrent(120.0, 1.0);
    ASSERT_GT(s.loss_w, 0.0);
    ASSERT_GT(s.temperature_K, t_prev) << "step " << k;
    t_prev = s.temperature_K;
  }
  EXPECT_GT(battery.temperature_K(), kRoomK + 1.0);
}

// spec ch2 §11.4 (2.67): at rest the module relaxes toward the ambient without overshoot.
TEST(BatteryThermal, RelaxesTowardAmbientAtRest) {
  const BatteryParams p;
  Battery battery(p, 0.5, 318.15);
  double t_prev = battery.temperature_K();
  for (int k = 0; k < 3600; ++k) {
    const BatteryStep s = battery.StepCurrent(0.0, 1.0);
    ASSERT_EQ(s.loss_w, 0.0);
    ASSERT_LT(s.temperature_K, t_prev);
    ASSERT_GT(s.temperature_K, p.ambient_K);
    t_prev = s.temperature_K;
  }
  EXPECT_LT(battery.temperature_K(), 318.15 - 2.0);
}

// Constructor validation (spec ch2 §11: counts, capacities, masses positive; SOC in [0, 1]).
TEST(BatteryParamsValidation, InvalidParametersThrow) {
  const auto make = [](auto mutate, double soc0 = 0.5, double temperature_K = kRoomK) {
    BatteryParams p;
    mutate(p);
    return Battery(p, soc0, temperature_K);
  };
  const auto keep = [](BatteryParams&) {};
  EXPECT_NO_THROW(make(keep));
  EXPECT_THROW(make([](BatteryParams& p) { p.cells_series = 0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.cells_parallel = -1; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.modules = 0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.cell_capacity_ah = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.cell_capacity_ah = std::nan(""); }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.module_mass_kg = -12.0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.module_cp_j_per_kgk = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.min_c_rate = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.n_cycles = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.current_filter_s = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.cell_v_max = p.cell_v_min; }), std::invalid_argument);
  EXPECT_THROW(make([](BatteryParams& p) { p.emissivity = 1.5; }), std::invalid_argument);
  EXPECT_THROW(make(keep, -0.01), std::invalid_argument);
  EXPECT_THROW(make(keep, 1.01), std::invalid_argument);
  EXPECT_THROW(make(keep, std::nan("")), std::invalid_argument);
  EXPECT_THROW(make(keep, 0.5, 250.0), std::invalid_argument);  // below c39 = 260.8 K (2.74)
  EXPECT_THROW(make([](BatteryParams& p) { p.ambient_K = 200.0; }), std::invalid_argument);
  EXPECT_NO_THROW(make(keep, 0.0));
  EXPECT_NO_THROW(make(keep, 1.0));

  Battery battery(BatteryParams{}, 0.5, kRoomK);
  EXPECT_THROW(battery.StepPower(1e3, -1e-3), std::invalid_argument);
  EXPECT_THROW(battery.StepCurrent(std::nan(""), 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::vehicle

// The shared energy booking (street model and bench replay): every joule lands in one account,
// also when the run stops between intervals.
TEST(EnergyMeter, BalanceClosesAlsoWhenStoppedEarly) {
  const velbench::vehicle::VehicleParams v;
  velbench::vehicle::EnergyMeter meter(v, 1e-3, {.split_braking = true});
  for (int k = 0; k < 12345; ++k) {
    const double t = k * 1e-3;
    meter.Step(20e3 * std::sin(0.7 * t), 10.0 + 5.0 * std::sin(0.3 * t), 600.0);
  }
  meter.Finish();
  velbench::vehicle::StreetSummary s;
  s.energy = meter.energy();
  EXPECT_LT(s.BalanceResidual(), 1e-12);
  const double T = 12.345;  // integral of the speed: 10 T + (5 / 0.3)(1 - cos(0.3 T))
  EXPECT_NEAR(meter.stats().distance_m, 10.0 * T + 5.0 / 0.3 * (1.0 - std::cos(0.3 * T)), 0.01);
  EXPECT_LT(meter.battery().soc, v.initial_soc);
}
