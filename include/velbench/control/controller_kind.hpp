// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench controllers by name: the key of the controller registry (controller_registry.hpp),
// which holds everything else about each one (name, LCM code, factory, analysis entry).
//
// Usage:
//   AxleControllerKind k = ParseAxleControllerKind("lqi*");   // AxleControllerKind::kLqiStar
//   std::printf("%s\n", ToString(k));                         // "LQI*"

#include <string>

namespace velbench::control {

/// One value per registry row (a new controller adds one here and its row in controller_registry.cpp).
enum class AxleControllerKind { kPi, kLq, kLqi, kLqiStar };

/// The registry name: "PI", "LQ", "LQI", "LQI*".
const char* ToString(AxleControllerKind kind);
/// A registry name or alias, case-insensitive ("LQI*", "lqi*", "LQISTAR"). Throws
/// std::invalid_argument naming the registry's names.
AxleControllerKind ParseAxleControllerKind(const std::string& name);

}  // namespace velbench::control
