// SPDX-License-Identifier: Apache-2.0
#pragma once
// The common part of the fit-log fuzz targets (plant_log, battery_log, coastdown_log): read the
// input as a log file with `read` (fit::ReadPlantLog, ...), catch fit::FitLogError only, and check
// the promises of fit/fit_log.hpp common to all three logs: at least 3 rows, every column one
// value per row, every value finite, a finite sample period > 0.
//
//   extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
//     return FuzzFitLog(data, size, "plant.csv", fit::ReadPlantLog, [](const fit::PlantLog& log) {...});
//   }

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "velbench/fit/fit_log.hpp"

namespace velbench::fuzz {

/// Every column of `log` (`columns`) holds `log.size()` >= 3 finite values; the step is finite, > 0.
template <class Log>
void CheckFitLog(const Log& log, const std::vector<const std::vector<double>*>& columns) {
  Require(log.size() >= 3, "at least 3 rows");
  Require(std::isfinite(log.step_s) && log.step_s > 0.0, "a finite sample period > 0");
  for (const std::vector<double>* column : columns) {
    Require(column->size() == log.size(), "one value per row in every column");
    for (const double x : *column) Require(std::isfinite(x), "finite values");
  }
}

template <class Read, class Check>
int FuzzFitLog(const std::uint8_t* data, std::size_t size, const std::string& file_name, Read read, Check check) {
  const std::string path = InputFile(data, size, file_name);
  try {
    check(read(path));
  } catch (const fit::FitLogError&) {
    // the located error a user sees
  }
  return 0;
}

}  // namespace velbench::fuzz
