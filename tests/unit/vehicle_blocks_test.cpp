// SPDX-License-Identifier: Apache-2.0
// Road load, tire, motor efficiency and power-flow blocks against the worked values of
// spec ch2 §14 (derived from the dissertation's Table 2.1 and 2.8).
#include <gtest/gtest.h>

#include <cmath>

#include "velbench/vehicle/powertrain.hpp"
#include "velbench/vehicle/road_load.hpp"
#include "velbench/vehicle/tire.hpp"

namespace velbench::vehicle {
namespace {

TEST(RoadLoad, RotationalMassFactorAndAxleLoads) {  // spec ch2 §14
  const VehicleParams v;
  EXPECT_NEAR(RotationalMassFactor(v.body, v.driveline), 1.020481, 1e-6);  // eq. 2.5
  const AxleLoads l = StraightAxleLoads(v.body, 0.0, 0.0);                 // eq. 2.34/2.35
  EXPECT_NEAR(l.front_n, 6424.1, 0.1);
  EXPECT_NEAR(l.rear_n, 8507.7, 0.1);
  const AxleLoads acc = StraightAxleLoads(v.body, 2.0, 0.0);  // load moves to the rear
  EXPECT_NEAR(acc.rear_n - l.rear_n, 1528.0 * 2.0 * 0.45 / 2.59, 1e-9);
  EXPECT_NEAR(AeroDrag(v.body, -20.0), -AeroDrag(v.body, 20.0), 1e-12);
  EXPECT_NEAR(GradeResistance(v.body, std::atan(0.05)), 1528.0 * 9.81 * std::sin(std::atan(0.05)), 1e-9);
}

TEST(RollingResistance, SteadyValuesAndColdTire) {  // eq. 2.7-2.10, spec ch2 §14
  const VehicleParams v;
  RollingResistance rr(v.rolling, v.ambient_K);
  const double load = 1528.0 * 9.81 / 4.0;
  EXPECT_NEAR(rr.SteadyForce(load), 56.21, 0.01);
  EXPECT_NEAR(rr.SteadyTemperature(load, 22.22) - v.ambient_K, 37.85, 0.02);
  EXPECT_NEAR(rr.Force(0, load, 22.22), 86.0, 0.1);  // cold tire: T_W = T_amb
  // Warming up: the force relaxes toward F_R* with the ~600 s thermal time constant.
  AxleLoads loads;
  loads.front_n = loads.rear_n = 2.0 * load;
  double f = 0.0;
  for (int k = 0; k < 36000; ++k) f = rr.Step(loads, 22.22, 0.1);  // one hour
  EXPECT_NEAR(f / 4.0, 56.21, 0.5);
  EXPECT_GT(rr.temperature_K(0), v.ambient_K + 37.0);
}

TEST(Tire, MagicFormulaMatchesWorkedValues) {  // eq. 2.11, spec ch2 §14
  const TireParams p;
  const double kappa[] = {0.005, 0.01, 0.02, 0.05, 0.1, 0.2};
  const double kn[] = {0.990, 1.897, 3.284, 4.819, 4.735, 0.987};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(MagicFormula(p.B_x, p.C_x, p.D_x_n, p.E_x, kappa[i]) / 1000.0, kn[i], 0.001) << kappa[i];
  EXPECT_NEAR(p.slip_stiffness(), 201.06e3, 10.0);
  EXPECT_NEAR(p.slip_stiffness() / p.carcass_stiffness_n_per_m, 1.5004, 1e-4);  // = sigma_kappa0
  const TransientTire t(p, 0.31);
  EXPECT_NEAR(t.peak_slip(), 0.0940, 1e-4);  // eq. 2.25 with A = 1
  double y = 0.0, dy = 0.0;
  MagicFormulaWithSlope(p.B_x, p.C_x, p.D_x_n, p.E_x, 0.03, &y, &dy);
  const double fd = (MagicFormula(p.B_x, p.C_x, p.D_x_n, p.E_x, 0.03 + 1e-7) -
                     MagicFormula(p.B_x, p.C_x, p.D_x_n, p.E_x, 0.03 - 1e-7)) /
                    2e-7;
  EXPECT_NEAR(dy, fd, 1e-3 * std::abs(fd));
}

TEST(Tire, TransientSlipSignAndLowSpeedMeasures) {  // eq. 2.18, 2.28/2.29
  TransientTire t(TireParams{}, 0.31);
  // Traction: r w > V gives V_sx < 0, du/dt > 0, so slip and force become positive.
  EXPECT_GT(t.DeflectionRate(0.0, 10.0, 10.5 / 0.31), 0.0);
  EXPECT_GT(t.Force(0.01, 10.0, 10.0 / 0.31), 0.0);
  EXPECT_EQ(t.LowSpeedDamping(3.0), 0.0);
  EXPECT_NEAR(t.LowSpeedDamping(0.0), 770.0, 1e-9);
  // Below V_low the deflection is clamped to sigma * kappa'_max.
  EXPECT_NEAR(t.EndOfStep(1.0, 1.0, 1.0 / 0.31), 1.5 * 0.0940, 1e-3);
}

TEST(Powertrain, MotorEfficiencyTable21) {  // eq. 2.64, spec ch2 §14
  const double x[] = {0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5};
  const double motor[] = {0.4122, 0.7388, 0.8211, 0.8800, 0.9000, 0.9200, 0.9016, 0.8648};
  const double gen[] = {0.3784, 0.7158, 0.8071, 0.8774, 0.8963, 0.9241, 0.9084, 0.8771};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(MotorEfficiency(MotorType::kInduction, false, x[i]), motor[i], 1e-4) << x[i];
    EXPECT_NEAR(MotorEfficiency(MotorType::kInduction, true, x[i]), gen[i], 1e-4) << x[i];
  }
}

TEST(Powertrain, RegenFactorAndLimits) {  // §10.3
  const PowertrainParams p;
  EXPECT_EQ(RegenFactor(p, 1.0), 0.0);
  EXPECT_NEAR(RegenFactor(p, (1.39 + 4.72) / 2.0), 0.5, 1e-12);
  EXPECT_EQ(RegenFactor(p, 10.0), 1.0);
  EXPECT_EQ(MaxMotorTorque(p, 100.0), 210.0);          // below the corner speed
  EXPECT_NEAR(MaxMotorTorque(p, 1000.0), 68.0, 1e-9);  // power limited
  EXPECT_EQ(MaxMotorTorque(p, 13001.0 * 2.0 * 3.141592653589793 / 60.0), 0.0);
}

// Every watt is booked once: wheel + gear + motor + inverter + brake = DC power, both ways,
// and every loss is non-negative (eq. 2.83).
TEST(Powertrain, PowerFlowBalancesInBothDirections) {
  const PowertrainParams p;
  for (double wheel : {25e3, 3e3, 0.0, -2e3, -30e3, -200e3}) {
    for (double v : {0.5, 3.0, 20.0}) {
      const PowerFlow f = ComputePowerFlow(p, wheel, v, v / 0.31 * 10.0);
      const double sum = f.wheel_w + f.loss_gear_w + f.loss_motor_w + f.loss_inverter_w + f.loss_brake_w;
      EXPECT_NEAR(sum, f.dc_w, 1e-9 * std::max(1.0, std::abs(f.dc_w))) << wheel << " " << v;
      EXPECT_GE(f.loss_gear_w, 0.0);
      EXPECT_GE(f.loss_motor_w, 0.0);
      EXPECT_GE(f.loss_inverter_w, 0.0);
      EXPECT_GE(f.loss_brake_w, 0.0);
      EXPECT_NEAR(f.battery_w, f.dc_w + 300.0, 1e-9);
    }
  }
  // Traction needs more than the wheel power; braking at low speed goes to the brakes only.
  EXPECT_GT(ComputePowerFlow(p, 10e3, 20.0, 645.0).dc_w, 10e3);
  EXPECT_EQ(ComputePowerFlow(p, -10e3, 1.0, 32.0).dc_w, 0.0);
  EXPECT_TRUE(ComputePowerFlow(p, -200e3, 20.0, 645.0).regen_limited);
}

}  // namespace
}  // namespace velbench::vehicle

#include "velbench/vehicle/magic_formula_table.hpp"

namespace velbench::vehicle {
namespace {

TEST(MagicFormulaTable, MatchesTheFormulaAndItsSlope) {
  const TireParams p;
  const MagicFormulaTable table(p);
  const MagicFormulaCurve curve(p);
  double worst_y = 0.0, worst_dy = 0.0;
  for (int i = -20000; i <= 20000; ++i) {
    const double x = 1.1 * i / 20000.0;  // also outside the table (exact fallback)
    double y = 0.0, dy = 0.0, ye = 0.0, dye = 0.0;
    table.Evaluate(x, &y, &dy);
    curve.ForceWithSlope(x, &ye, &dye);
    worst_y = std::max(worst_y, std::abs(y - ye));
    worst_dy = std::max(worst_dy, std::abs(dy - dye));
  }
  EXPECT_LT(worst_y, 1e-9 * p.D_x_n);
  EXPECT_LT(worst_dy, 1e-5 * p.slip_stiffness());
}

// E_x = 1.37 > 1: eq. 2.11 peaks at 4.96 kN near kappa 0.0695 and reverses beyond 0.22 (spec ch2
// §15 item 8). The model's curve follows it up to the peak and holds the peak beyond, in both
// directions, so a locked or spinning wheel keeps its friction instead of being pushed further.
TEST(MagicFormulaCurve, HoldsThePeakBeyondItWhereEAboveOneWouldReverseTheForce) {
  const TireParams p;
  const MagicFormulaCurve curve(p);
  EXPECT_NEAR(curve.peak_slip(), 0.0695, 5e-4);
  EXPECT_NEAR(curve.peak_force_n(), 4961.0, 1.0);
  EXPECT_NEAR(curve.Force(curve.peak_slip() - 1e-9), curve.peak_force_n(), 1e-3);  // continuous at the peak
  for (double x : {0.1, 0.22, 0.3, 0.5, 1.0, 5.0, 1e3}) {
    EXPECT_LT(MagicFormula(p.B_x, p.C_x, p.D_x_n, p.E_x, x), curve.peak_force_n()) << x;
    EXPECT_EQ(curve.Force(x), curve.peak_force_n()) << x;
    EXPECT_EQ(curve.Force(-x), -curve.peak_force_n()) << x;
    EXPECT_TRUE(curve.BeyondPeak(x));
  }
  for (double x : {0.0, 0.01, 0.05, -0.05}) {
    EXPECT_EQ(curve.Force(x), MagicFormula(p.B_x, p.C_x, p.D_x_n, p.E_x, x))
        << x;  // eq. 2.11 as printed below the peak
  }
  TireParams e_below_one = p;
  e_below_one.E_x = 0.5;  // the printed curve keeps its sign: used unchanged everywhere
  const MagicFormulaCurve plain(e_below_one);
  EXPECT_FALSE(std::isfinite(plain.peak_slip()));
  EXPECT_EQ(plain.Force(0.5), MagicFormula(p.B_x, p.C_x, p.D_x_n, 0.5, 0.5));
}

}  // namespace
}  // namespace velbench::vehicle
