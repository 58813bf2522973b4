// SPDX-License-Identifier: Apache-2.0
// Roller dynamometer of ch. 3 (issue 8). Section numbers refer to
// ../shared/spec/ch3-roller-dyno-lugre.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/roller/lugre.hpp"
#include "velbench/roller/roller_dyno.hpp"

namespace {

using namespace velbench;
using namespace velbench::roller;

// §9 reference table: F/F_z of eq. 3.7/3.9 with g of eq. 3.8, mu_h 1.29, mu_c 0.93, v_s 3.72,
// sigma2 0.2 (printed to 5 decimals: tolerance half a unit of the last digit).
struct RefRow {
  bool drive;
  double sigma0, length, speed, slip, value;
};
constexpr RefRow kSpecTable[] = {
    {true, 210, 0.200, 10, 0.001, 0.02277},    {true, 210, 0.200, 10, 0.005, 0.10936},
    {true, 210, 0.200, 10, 0.020, 0.37790},    {true, 210, 0.200, 10, 0.100, 1.04050},
    {false, 130, 0.200, 10, -0.001, -0.01492}, {false, 130, 0.200, 10, -0.005, -0.07311},
    {false, 130, 0.200, 10, -0.020, -0.27057}, {false, 130, 0.200, 10, -0.100, -0.92736},
    {true, 210, 0.194, 10, 0.020, 0.36979},    {false, 130, 0.194, 10, -0.020, -0.26456},
};

TEST(RollerLugre, ClosedFormMatchesSpecReferenceValuesSection9) {
  const LugreParams p;
  for (const RefRow& r : kSpecTable) {
    const double f = r.drive ? LugreDriveForce(p, r.sigma0, r.length, r.speed, r.slip)
                             : LugreBrakeForce(p, r.sigma0, r.length, r.speed, r.slip);
    EXPECT_NEAR(f, r.value, 5e-6 + 1e-12) << (r.drive ? "drive" : "brake") << " L=" << r.length << " s=" << r.slip;
  }
}

TEST(RollerLugre, DistributedModelMatchesClosedFormTo1e9Section3_6) {
  // §3.6.1 distributed steady state, integrated along the patch, against eq. 3.7 (drive: belt
  // speed r_e omega, v_r = r_e omega s_d) and eq. 3.9 (brake: belt speed V (1 + s_b), v_r = V s_b).
  const LugreParams p;
  const RollerGeometry g;
  double worst = 0.0;
  for (const double length : {p.patch_length_flat_m, RollerPatchLength(p.patch_length_flat_m, g)}) {
    for (const double speed : {0.5, 3.0, 10.0, 33.0}) {
      for (const double s : {1e-6, 1e-4, 1e-3, 5e-3, 0.02, 0.1, 0.3, 0.8}) {
        const double fd = LugreDriveForce(p, p.sigma0_drive, length, speed, s);
        const double nd = LugreDistributedForce(p, p.sigma0_drive, length, speed, speed * s);
        const double fb = LugreBrakeForce(p, p.sigma0_brake, length, speed, -s);
        const double nb = LugreDistributedForce(p, p.sigma0_brake, length, speed * (1.0 - s), -speed * s);
        EXPECT_NEAR(fd, nd, 1e-9) << "drive L=" << length << " v=" << speed << " s=" << s;
        EXPECT_NEAR(fb, nb, 1e-9) << "brake L=" << length << " v=" << speed << " s=" << -s;
        worst = std::max({worst, std::abs(fd - nd), std::abs(fb - nb)});
      }
    }
  }
  std::printf("LuGre closed form vs distributed (RK4, 4000 cells): max |diff| = %.3g (normalised)\n", worst);
  // The spec's table values from the distributed model too.
  for (const RefRow& r : kSpecTable) {
    const double belt = r.drive ? r.speed : r.speed * (1.0 + r.slip);
    EXPECT_NEAR(LugreDistributedForce(p, r.sigma0, r.length, belt, r.speed * r.slip), r.value, 5e-6 + 1e-12);
  }
}

TEST(RollerLugre, SmallSlipLimitAndSignSection9) {
  // §9: slip stiffness at s -> 0 is F_z (sigma0 L / 2 + sigma2 r_e omega); sgn(0) = 0.
  const LugreParams p;
  const double s = 1e-9;
  EXPECT_NEAR(LugreDriveForce(p, 210, 0.2, 10, s) / s, 210 * 0.2 / 2 + 0.2 * 10, 1e-5);
  EXPECT_EQ(LugreDriveForce(p, 210, 0.2, 10, 0.0), 0.0);
  EXPECT_EQ(LugreBrakeForce(p, 130, 0.2, 10, 0.0), 0.0);
  // Odd in the slip at the same |v_r| and belt speed (uniform load).
  EXPECT_NEAR(LugreDistributedForce(p, 210, 0.2, 10, 0.3), -LugreDistributedForce(p, 210, 0.2, 10, -0.3), 1e-15);
  // Braking slip clamped above -1 (locked wheel) stays finite.
  EXPECT_TRUE(std::isfinite(LugreBrakeForce(p, 130, 0.2, 10, -1.0)));
}

TEST(RollerLugre, DriveBrakeParametrisationAndModeLogicSection3_8) {
  const LugreParams p;
  const double L = 0.194;
  // Positive slip -> driving set (sigma0 210, speed r_e omega), negative -> braking (sigma0 130, V_x).
  EXPECT_EQ(ClassifyMode(0.01, 10.0, 10.1), FrictionMode::kDrive);
  EXPECT_EQ(ClassifyMode(-0.01, 10.0, 9.9), FrictionMode::kBrake);
  EXPECT_EQ(ClassifyMode(0.01, 0.0, 0.0), FrictionMode::kStandstill);
  EXPECT_EQ(ClassifyMode(-0.5, 0.0, 0.0), FrictionMode::kStandstill);
  EXPECT_EQ(ClassifyMode(0.0, 10.0, 10.0), FrictionMode::kStandstill);
  EXPECT_EQ(ClassifyMode(0.2, 0.0, 0.05), FrictionMode::kDrive);  // pulling away from rest
  EXPECT_DOUBLE_EQ(LugreRollerForce(p, L, 0.02, 10.0, 10.2), LugreDriveForce(p, 210, L, 10.2, 0.02));
  EXPECT_DOUBLE_EQ(LugreRollerForce(p, L, -0.02, 10.0, 9.8), LugreBrakeForce(p, 130, L, 10.0, -0.02));
  EXPECT_EQ(LugreRollerForce(p, L, 0.3, 0.0, 0.0), 0.0);
  // §8.8 option: s_d = kappa' / (1 + kappa').
  EXPECT_DOUBLE_EQ(LugreRollerForce(p, L, 0.1, 10.0, 11.0, true), LugreDriveForce(p, 210, L, 11.0, 0.1 / 1.1));
  // Only sigma0 differs: at equal slip the braking force magnitude is smaller (softer bristles).
  EXPECT_LT(std::abs(LugreBrakeForce(p, 130, L, 10, -0.02)), LugreDriveForce(p, 210, L, 10, 0.02));
}

TEST(RollerLugre, AnalyticSlopeMatchesFiniteDifference) {
  const LugreParams p;
  for (const bool convert : {false, true}) {
    for (const double k : {-0.5, -0.1, -0.02, -1e-3, -1e-5, 1e-5, 1e-3, 0.02, 0.1, 0.5}) {
      double slope = 0.0;
      const double f = LugreRollerForceWithSlope(p, 0.194, k, 10.0, 10.0 * (1.0 + k), convert, &slope);
      EXPECT_NEAR(f, LugreRollerForce(p, 0.194, k, 10.0, 10.0 * (1.0 + k), convert), 1e-10);
      const double d = 1e-7 * std::max(1e-2, std::abs(k));
      const double fd = (LugreRollerForce(p, 0.194, k + d, 10.0, 10.0 * (1.0 + k), convert) -
                         LugreRollerForce(p, 0.194, k - d, 10.0, 10.0 * (1.0 + k), convert)) /
                        (2 * d);
      EXPECT_NEAR(slope, fd, 1e-5 * std::max(1.0, std::abs(fd))) << "slip " << k << " convert " << convert;
    }
  }
}

TEST(RollerCorrections, PatchLengthAndRollingResistanceTableSection3_7) {
  // §3.7 table: r = 0.3114 m, e_Calpha 0.10, e_FR 0.52 (printed to 4 digits).
  struct Row {
    double radius, patch, rr;
  };
  for (const Row& row :
       {Row{0.25, 0.1886, 1.284}, Row{0.50, 0.1940, 1.151}, Row{0.6096, 0.1951, 1.125}, Row{0.795, 0.1962, 1.097}}) {
    RollerGeometry g;
    g.roller_radius_m = row.radius;
    EXPECT_NEAR(RollerPatchLength(0.2, g), row.patch, 5e-5) << row.radius;
    EXPECT_NEAR(RollerRollingResistanceFactor(g), row.rr, 5e-4) << row.radius;
  }
  // §8.2: the printed formula gives 0.429, not the 0.52 used.
  EXPECT_NEAR(RollingResistanceCorrectionFromFormula(2.2, 1.0), 0.429, 5e-4);
}

TEST(RollerCorrections, RollingResistanceOnTheRollerIs15PercentAboveTheRoadSection3_1) {
  // §3.1 / R15: with R_r = 0.5 m (chosen, §8.1) eq. 3.2 gives +15 %; the dyno run's driven
  // tires do 15 % more rolling-resistance work than with the flat-road F_R at the same history.
  const RollerGeometry g;  // R_r = 0.5 m
  const double factor = RollerRollingResistanceFactor(g);
  EXPECT_NEAR(factor - 1.0, 0.15, 0.005);
  std::printf("roller rolling-resistance factor (R_r = %.2f m): %.4f (+%.2f %%)\n", g.roller_radius_m, factor,
              100 * (factor - 1));
  RollerOptions o;
  o.compare_street = false;
  o.record_interval_s = 0.0;
  const RollerSummary s = RunRollerDyno(vehicle::LoadVehicle("a_class_research_ev"), io::LoadDriveCycle("nedc"), o);
  EXPECT_NEAR(s.rr_roller_j / s.rr_flat_j, factor, 1e-12);
  std::printf("NEDC driven-tire RR work: roller %.1f kJ, flat %.1f kJ (+%.2f %%)\n", s.rr_roller_j / 1e3,
              s.rr_flat_j / 1e3, 100 * (s.rr_roller_j / s.rr_flat_j - 1));
}

TEST(RollerRestraint, LoadTransferAndTractionLimitSection3_2) {
  const vehicle::BodyParams b;  // Table 2.8
  // §9 restraint check: F_rest = 2000 N at h_rest = 0.3 m -> F_z,f = 6424 - 231.7 = 6192 N.
  const vehicle::AxleLoads l = RestraintAxleLoads(b, 2000.0, 0.3);
  EXPECT_NEAR(l.front_n, 6192.5, 1.0);
  // Table 2.8: S_f + S_r = 2.58 m but l_w = 2.59 m, so eq. 3.3's loads sum to m g 2.58/2.59.
  EXPECT_NEAR(l.front_n + l.rear_n, b.mass_kg * b.gravity_m_s2 * (b.cg_to_front_m + b.cg_to_rear_m) / b.wheelbase_m,
              1e-9);
  EXPECT_NEAR(TractionLimit(b, 1.0, 0.0, 0.3), 6424.2, 0.5);
  // Braking (F_rest < 0) loads the front.
  EXPECT_GT(RestraintAxleLoads(b, -2000.0, 0.3).front_n, l.front_n);
  // Eq. 3.4 intersected with F_rest = F_x (Fig. 3.3) at h_rest = 0.3 m: 5757 N (mu 1) and
  // 4160 N (mu 0.7), as §8.5 computes; the figures' 5015 N / 3775 N are NOT reproduced (§8.5:
  // they would need m g S_r / l_w = 6543 N and a lever of 0.79 m).
  const double f1 = MaxTransmissibleTraction(b, 1.0, 0.3), f07 = MaxTransmissibleTraction(b, 0.7, 0.3);
  EXPECT_NEAR(f1, 5757.0, 1.0);
  EXPECT_NEAR(f07, 4160.0, 1.0);
  EXPECT_NEAR(f1, TractionLimit(b, 1.0, f1, 0.3), 1e-9);  // it is the intersection
  EXPECT_GT(std::abs(f1 - 5015.0) / 5015.0, 0.1);
  EXPECT_GT(std::abs(f07 - 3775.0) / 3775.0, 0.09);
  std::printf("max traction at h_rest 0.3 m: mu 1 -> %.0f N (fig. 5015), mu 0.7 -> %.0f N (fig. 3775)\n", f1, f07);
}

struct CycleResult {
  RollerSummary none, lugre;
};

CycleResult RunBoth(const std::string& name,
                    RollerOptions::RoadLoadSource source = RollerOptions::RoadLoadSource::kStreetFit,
                    core::TimeSeries* lugre_series = nullptr) {
  const vehicle::VehicleParams v = vehicle::LoadVehicle("a_class_research_ev");
  const io::DriveCycle c = io::LoadDriveCycle(name);
  RollerOptions o;
  o.road_load_source = source;
  CycleResult r;
  o.friction = RollerOptions::Friction::kNone;
  r.none = RunRollerDyno(v, c, o);
  o.friction = RollerOptions::Friction::kLugre;
  r.lugre = RunRollerDyno(v, c, o, lugre_series);
  const char* source_name = source == RollerOptions::RoadLoadSource::kStreetFit ? "street-fit" : "dyno-set";
  EXPECT_EQ(r.none.road_load_source, source_name);
  EXPECT_EQ(r.lugre.road_load_source, source_name);
  std::printf("road load %s:\n", source_name);
  for (const RollerSummary* s : {&r.none, &r.lugre}) {
    std::printf(
        "%-20s %-5s E_bat %.1f Wh (street %.1f Wh, %+.2f %%), P_mean %.0f W, P RMSE %.0f W, rho %.4f, "
        "speed RMSE %.2f km/h, slip [%.4f, %.4f] rms %.5f, RLS %.1f + %.3f v + %.4f v2, wall %.3f s\n",
        s->cycle.c_str(), s->friction.c_str(), s->battery_j / 3600, s->street_battery_j / 3600,
        s->deviation.energy_diff_pct, s->mean_battery_power_w, s->deviation.rmse_w, s->deviation.pearson,
        s->speed_rmse_kmh, s->min_slip, s->max_slip, s->rms_slip, s->road_load.f0_n, s->road_load.f1_n_per_m_s,
        s->road_load.f2_n_per_m2_s2, s->wall_s);
  }
  return r;
}

void CheckRun(const RollerSummary& s) {
  EXPECT_TRUE(s.street_compared);
  EXPECT_FALSE(s.interrupted);
  // The driver follows the cycle on the roller as in the street model (R1/R2: 1.2 / 1.0 km/h).
  EXPECT_LT(s.speed_rmse_kmh, 1.0);
  EXPECT_LT(s.max_speed_error_kmh, 3.0);
  // EnergyMeter's booking closes.
  const vehicle::StreetEnergy& e = s.energy;
  const double rhs =
      e.wheel_j + e.loss_gear_j + e.loss_motor_j + e.loss_inverter_j + e.loss_brake_j + e.loss_battery_j + e.aux_j;
  EXPECT_NEAR(e.battery_j, rhs, 1e-9 * std::abs(e.battery_j));
  EXPECT_GT(s.deviation.pearson, 0.95);
  EXPECT_EQ(s.traction_limit_steps, 0);
}

// The comparison the issue asks for (§5 R7->R10, R8->R12: the dissertation's LuGre model cut the
// RMSE against the measured battery power by 59 % / 36 %). Here the reference is the street
// model, not a measurement. Measured outcome (docs/roller.md): with the calibrated (street-fit)
// bench road load the LuGre run deviates MORE from the street model than the Pacejka-only run,
// because the LuGre slip stiffness F_z (sigma0 L/2 + sigma2 r_e omega) ~ 7e4 N per unit slip is
// about a third of C_Fkappa = 2.0e5 N: more slip, more slip loss, on top of the roller's +15 %
// rolling resistance, which already puts the roller above the street. These assertions record
// that mechanism; they are not a claim that LuGre improves the agreement.
void CheckLugreMechanism(const CycleResult& r) {
  EXPECT_GT(r.lugre.rms_slip, 2.0 * r.none.rms_slip);
  EXPECT_GT(r.lugre.battery_j, r.none.battery_j);
  EXPECT_GT(r.none.battery_j, r.none.street_battery_j);  // roller above street (RR +15 %)
}

TEST(RollerDyno, NedcWithAndWithoutLugreAgainstStreetSection5) {
  core::TimeSeries series;
  const CycleResult r = RunBoth("nedc", RollerOptions::RoadLoadSource::kStreetFit, &series);
  CheckRun(r.none);
  CheckRun(r.lugre);
  CheckLugreMechanism(r);
  EXPECT_NEAR(r.lugre.roller_patch_length_m, 0.19405, 1e-5);
  // Slip time series at 10 Hz with the street battery power alongside.
  EXPECT_EQ(series.rows(), 11790u);
  const std::size_t slip = series.column("slip"), street = series.column("P_battery_street_w");
  double max_slip = 0.0;
  for (std::size_t i = 0; i < series.rows(); ++i) {
    max_slip = std::max(max_slip, series.at(i, slip));
    EXPECT_TRUE(std::isfinite(series.at(i, street)));
  }
  EXPECT_GT(max_slip, 0.01);
}

TEST(RollerDyno, Wltc2ThreePhaseWithAndWithoutLugreAgainstStreetSection5) {
  const io::DriveCycle c = io::LoadDriveCycle("wltc_class2_3phase");
  EXPECT_NEAR(c.duration_s(), 1477.0, 1.0);  // §8.18: the 3-phase cycle
  const CycleResult r = RunBoth("wltc_class2_3phase");
  CheckRun(r.none);
  CheckRun(r.lugre);
  CheckLugreMechanism(r);
}

TEST(RollerDyno, UncalibratedDynoSetRoadLoadBothCyclesSection3_3) {
  // The static dyno-set coefficients (F0 = f_RR F_z,r, F2 = aero; no tire warm-up) put the
  // roller below the street; the extra LuGre slip loss then happens to close part of that gap.
  for (const char* name : {"nedc", "wltc_class2_3phase"}) {
    const CycleResult r = RunBoth(name, RollerOptions::RoadLoadSource::kDynoSet);
    CheckRun(r.none);
    CheckRun(r.lugre);
    EXPECT_LT(r.none.battery_j, r.none.street_battery_j);
  }
}

}  // namespace
