// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the shipped configuration lives: $VELBENCH_CONFIG_DIR if set (and not empty), else the
// build's config directory (CMake VELBENCH_CONFIG_DIR, the source tree's config/).
//
// Usage:
//   std::string dbc = ConfigPath("can/vehicle.dbc");

#include <string>

namespace velbench::io {

std::string ConfigPath(const std::string& relative);

}  // namespace velbench::io
