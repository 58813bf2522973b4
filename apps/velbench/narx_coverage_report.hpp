// SPDX-License-Identifier: Apache-2.0
#pragma once
// Text and JSON forms of the NARX coverage report (include/velbench/narx/narx_coverage.hpp) for
// `velbench narx coverage` (everything) and `velbench narx train` (ranges and warnings only).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "velbench/narx/narx_coverage.hpp"

namespace velbench::app {

/// min, percentiles, max and mean per signal, one row each.
void PrintCoverageRanges(std::FILE* out, const narx::NarxCoverage& c);
/// Ranges, both histograms and the SD-vs-M_e grid. With `train`, grid cells that hold samples
/// here but none in the training record are marked '*'.
void PrintCoverageReport(std::FILE* out, const narx::NarxCoverage& c, const narx::NarxCoverage* train = nullptr);
/// Training vs validation range per signal, the unseen-cell fraction and the warnings.
void PrintCoverageComparison(std::FILE* out, const narx::NarxCoverageComparison& c);
/// The warnings on stderr, each prefixed "warning: ".
void WarnCoverage(const narx::NarxCoverageComparison& c);

nlohmann::json CoverageJson(const narx::NarxCoverage& c);
nlohmann::json CoverageComparisonJson(const narx::NarxCoverageComparison& c);

}  // namespace velbench::app
