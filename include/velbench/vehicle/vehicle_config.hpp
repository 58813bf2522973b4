// SPDX-License-Identifier: Apache-2.0
#pragma once
// Vehicle files (config/vehicles/*.yaml), parsed and validated once; errors name file, line and
// key (ConfigError). Sections body, driveline, powertrain and battery are required with every key;
// rolling_resistance, tire, brake and driver are optional and default to the dissertation's test
// vehicle (Table 2.8). Keys: docs/vehicles.md.
//
// Usage:
//   VehicleParams v = LoadVehicleConfig(ConfigPath("vehicles/a_class_research_ev.yaml"));

#include <string>

#include "velbench/io/config_reader.hpp"

#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::vehicle {

/// `overrides` set keys by dotted path first ("battery.temperature_C"), see io::ConfigOverride.
VehicleParams LoadVehicleConfig(const std::string& path, const io::ConfigOverrides& overrides = {});
/// A shipped vehicle by name (config/vehicles/NAME.yaml) or a path.
VehicleParams LoadVehicle(const std::string& name_or_path, const io::ConfigOverrides& overrides = {});
std::string DefaultVehiclePath();

}  // namespace velbench::vehicle
