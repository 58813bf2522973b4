// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the sweep's files share (src/sweep/ only).
#include <cstdint>
#include <string>

#include "velbench/io/config_reader.hpp"
#include "velbench/sweep/sweep.hpp"

namespace velbench::sweep {

/// Seeds are integers in [0, 2^53]: exact in a Parquet double column and in Python's JSON.
constexpr long long kMaxSeed = 1LL << 53;

/// A number as YAML text that reads back to the same double ("%.17g").
std::string NumberText(double v);

/// configs x controllers x cycles x grid values x seeds x draws.
long long PointCount(const SweepSpec& spec);

/// The study's configuration loader (and, for the bench, the controller design) with `overrides`.
void LoadConfigFor(Study study, const std::string& config, const io::ConfigOverrides& overrides);

}  // namespace velbench::sweep
