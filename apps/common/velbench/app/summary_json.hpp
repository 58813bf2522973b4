// SPDX-License-Identifier: Apache-2.0
#pragma once
// The text of a --json summary, as every command of velbench and velbenchd prints (or writes) it:
// the summary with a "version" key (the CMake project version, velbench/version.hpp), indented by
// 2. One place, so that every summary says which velbench made it.

#include <nlohmann/json.hpp>
#include <string>

#include "velbench/version.hpp"

namespace velbench::app {

/// `summary` (a JSON object) with "version" added, dumped with an indent of 2.
inline std::string SummaryJsonText(nlohmann::json summary) {
  summary["version"] = kVersion;
  return summary.dump(2);
}

}  // namespace velbench::app
