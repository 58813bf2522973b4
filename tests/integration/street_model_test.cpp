// SPDX-License-Identifier: Apache-2.0
// The street model over whole drive cycles (ch. 2): energy balance, forward tracking, step
// convergence against ARKODE, plausibility against a published figure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "velbench/io/config_reader.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::vehicle {
namespace {

VehicleParams Vehicle(const std::string& name) {
  return vehicle::LoadVehicleConfig(std::string(VELBENCH_SOURCE_DIR) + "/config/vehicles/" + name + ".yaml");
}

// Issue 4: battery energy = wheel energy + every loss + auxiliary energy, to 1e-6, over WLTC 3b.
TEST(StreetModel, EnergyBalanceClosesOverWltc3b) {
  const io::DriveCycle cycle = io::LoadDriveCycle("wltc_class3b");
  for (auto mode : {StreetOptions::Mode::kBackward, StreetOptions::Mode::kForward}) {
    StreetOptions o;
    o.mode = mode;
    const StreetSummary s = StreetModel(Vehicle("a_class_research_ev"), o).Run(cycle);
    EXPECT_LT(s.BalanceResidual(), 1e-6) << s.mode;
    EXPECT_EQ(s.voltage_limited_steps, 0);
    EXPECT_GT(s.energy.battery_j, 0.0);
    EXPECT_LT(s.final_soc, s.initial_soc);
    EXPECT_GT(s.energy.regen_j, 0.0);
    if (mode == StreetOptions::Mode::kBackward) {
      EXPECT_NEAR(s.distance_m, cycle.DistanceM(), 1.0);
    }
  }
}

// Issue 4: the forward mode follows WLTC 3b within the regulation's tolerance (+-2 km/h, +-1 s).
TEST(StreetModel, ForwardFollowsWltc3bWithinTolerance) {
  StreetOptions o;
  o.mode = StreetOptions::Mode::kForward;
  for (const char* vehicle : {"a_class_research_ev", "nissan_leaf_40kwh"}) {
    const StreetSummary s = StreetModel(Vehicle(vehicle), o).Run(io::LoadDriveCycle("wltc_class3b"));
    EXPECT_EQ(s.tolerance_violations, 0) << vehicle;
    EXPECT_LT(s.max_speed_error_kmh, 2.0) << vehicle;
    EXPECT_NEAR(s.distance_m, io::LoadDriveCycle("wltc_class3b").DistanceM(), 0.005 * s.distance_m);
  }
}

// Forward and backward agree on the energy to within the modelling difference (the forward
// mode carries the wheel inertias physically; lambda* of eq. 2.5 does not include J_W).
TEST(StreetModel, ForwardAndBackwardEnergyAgree) {
  const io::DriveCycle cycle = io::LoadDriveCycle("wltc_class3b");
  StreetOptions o;
  const double backward = StreetModel(Vehicle("a_class_research_ev"), o).Run(cycle).energy.battery_j;
  o.mode = StreetOptions::Mode::kForward;
  const double forward = StreetModel(Vehicle("a_class_research_ev"), o).Run(cycle).energy.battery_j;
  EXPECT_NEAR(forward / backward, 1.0, 0.02);
}

// The fixed-step (linearly implicit) wheel/tire integration against the adaptive ARKODE
// reference on the first 300 s of WLTC 3b (forward mode: backward mode's wheels are quasi-static,
// there is nothing stiff to integrate), and the step convergence of the consumption (backward).
TEST(StreetModel, FixedStepAgreesWithArkodeAndConverges) {
  const io::DriveCycle cycle = io::LoadDriveCycle("wltc_class3b").Truncated(300.0, "wltc3b_300s");
  const VehicleParams v = Vehicle("a_class_research_ev");
  StreetOptions o;
  o.mode = StreetOptions::Mode::kForward;
  o.step_s = 1e-2;
  const double fixed_forward = StreetModel(v, o).Run(cycle).energy.battery_j;
  o.wheel_integrator = StreetOptions::WheelIntegrator::kArkode;
  const double arkode = StreetModel(v, o).Run(cycle).energy.battery_j;
  EXPECT_NEAR(fixed_forward / arkode, 1.0, 1e-3);
  o.mode = StreetOptions::Mode::kBackward;
  o.wheel_integrator = StreetOptions::WheelIntegrator::kFixed;
  const double fixed = StreetModel(v, o).Run(cycle).energy.battery_j;
  o.step_s = 1e-3;
  const double fine = StreetModel(v, o).Run(cycle).energy.battery_j;
  o.step_s = 1e-1;
  const double coarse = StreetModel(v, o).Run(cycle).energy.battery_j;
  EXPECT_NEAR(fixed / fine, 1.0, 2e-3);
  EXPECT_NEAR(coarse / fine, 1.0, 1e-2);
}

// Issue 4 plausibility: the Nissan Leaf 40 kWh on WLTC 3b within 10 % of its published WLTP
// combined figure, 19.4 kWh/100 km with 16-inch wheels (Nissan Austria, via pushevs.com,
// 2018-01-11; plug-to-wheel). The dissertation's research vehicle has no published WLTP figure.
TEST(StreetModel, LeafConsumptionWithinTenPercentOfPublishedWltp) {
  const StreetSummary s =
      StreetModel(Vehicle("nissan_leaf_40kwh"), StreetOptions{}).Run(io::LoadDriveCycle("wltc_class3b"));
  EXPECT_NEAR(s.consumption_wh_per_km, 194.0, 19.4);
}

TEST(VehicleConfig, BadValuesNameFileLineAndKey) {
  EXPECT_THROW(vehicle::LoadVehicle("no_such_vehicle"), io::ConfigError);
  std::ifstream in(std::string(VELBENCH_SOURCE_DIR) + "/config/vehicles/a_class_research_ev.yaml");
  std::string line, text;
  int mass_line = 0, n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find("mass_kg:") != std::string::npos) {
      line = "  mass_kg: -1528";
      mass_line = n;
    }
    text += line + "\n";
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / ("velbench_vehicle_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  try {
    vehicle::LoadVehicleConfig(path);
    ADD_FAILURE() << "expected ConfigError";
  } catch (const io::ConfigError& e) {
    EXPECT_EQ(e.line(), mass_line);
    EXPECT_EQ(e.key(), "body.mass_kg");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace velbench::vehicle
