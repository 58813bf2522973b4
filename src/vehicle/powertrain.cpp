// SPDX-License-Identifier: Apache-2.0
#include "velbench/vehicle/powertrain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace velbench::vehicle {
namespace {

struct EfficiencyCoefficients {
  double c1, c2, c3, d1, d2, e1, e2;
};

// Table 2.1 (Genikomsakis & Mitrentsis 2017, after the US DOE motor-load curves).
constexpr EfficiencyCoefficients kInductionMotor{0.924300, 0.000127, 0.012730, 0.080000, 0.860000, -0.073600, 0.975200};
constexpr EfficiencyCoefficients kInductionGenerator{0.925473, 0.000148,  0.014849, 0.075312,
                                                     0.858605, -0.062602, 0.971034};
constexpr EfficiencyCoefficients kSynchronousMotor{0.942269, 0.000061,  0.006118, 0.060000,
                                                   0.905000, -0.076000, 1.007000};
constexpr EfficiencyCoefficients kSynchronousGenerator{0.942545, 0.000067,  0.006732, 0.057945,
                                                       0.904254, -0.066751, 1.002698};

}  // namespace

double MotorEfficiency(MotorType type, bool generating, double load_fraction) {
  const EfficiencyCoefficients& k = type == MotorType::kInduction
                                        ? (generating ? kInductionGenerator : kInductionMotor)
                                        : (generating ? kSynchronousGenerator : kSynchronousMotor);
  const double x = std::abs(load_fraction);
  if (x < 0.25) return (k.c1 * x + k.c2) / (x + k.c3);
  if (x < 0.75) return k.d1 * x + k.d2;
  return k.e1 * x + k.e2;
}

double RegenFactor(const PowertrainParams& p, double v) {
  const double av = std::abs(v);
  if (av < p.regen_speed_low_m_s) return 0.0;
  if (av > p.regen_speed_high_m_s) return 1.0;
  return (av - p.regen_speed_low_m_s) / (p.regen_speed_high_m_s - p.regen_speed_low_m_s);
}

double MaxMotorTorque(const PowertrainParams& p, double motor_speed_rad_s) {
  const double aw = std::abs(motor_speed_rad_s);
  if (aw * 60.0 / (2.0 * std::numbers::pi) > p.max_speed_rpm) return 0.0;
  return aw > 0.0 ? std::min(p.peak_torque_nm, p.peak_power_w / aw) : p.peak_torque_nm;
}

PowerFlow ComputePowerFlow(const PowertrainParams& p, double wheel_power_w, double vehicle_speed_m_s,
                           double motor_speed_rad_s, bool split_braking) {
  PowerFlow f;
  f.wheel_w = wheel_power_w;
  f.aux_w = p.aux_power_w;
  if (wheel_power_w >= 0.0) {
    f.shaft_w = wheel_power_w / p.gear_efficiency;
    f.motor_efficiency = MotorEfficiency(p.motor_type, false, f.shaft_w / p.rated_power_w);
    f.ac_w = f.shaft_w / (f.motor_efficiency * p.size_factor);
    f.dc_w = f.ac_w / p.inverter_efficiency;
    f.loss_gear_w = f.shaft_w - wheel_power_w;
    f.loss_motor_w = f.ac_w - f.shaft_w;
    f.loss_inverter_w = f.dc_w - f.ac_w;
  } else {
    double offered = split_braking ? wheel_power_w * RegenFactor(p, vehicle_speed_m_s) : wheel_power_w;  // <= 0
    // The motor cannot take more than its torque/power limits allow (spec §10.3).
    const double max_shaft = MaxMotorTorque(p, motor_speed_rad_s) * std::abs(motor_speed_rad_s);
    if (split_braking && -offered * p.gear_efficiency > max_shaft) {
      offered = -max_shaft / p.gear_efficiency;
      f.regen_limited = true;
    }
    f.loss_brake_w = offered - wheel_power_w;  // >= 0: friction brakes
    f.shaft_w = offered * p.gear_efficiency;
    f.motor_efficiency = MotorEfficiency(p.motor_type, true, f.shaft_w / p.rated_power_w);
    f.ac_w = f.shaft_w * f.motor_efficiency * p.size_factor;
    f.dc_w = f.ac_w * p.inverter_efficiency;
    // All of offered, shaft, ac, dc are <= 0 with |dc| <= |ac| <= |shaft| <= |offered|, so each
    // difference below is a loss >= 0, and wheel + losses = dc as in traction.
    f.loss_gear_w = f.shaft_w - offered;
    f.loss_motor_w = f.ac_w - f.shaft_w;
    f.loss_inverter_w = f.dc_w - f.ac_w;
  }
  f.battery_w = f.dc_w + f.aux_w;
  return f;
}

}  // namespace velbench::vehicle
