// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a plant identification log (fit::ReadPlantLog, `velbench fit plant LOG.csv`).
// Errors are fit::FitLogError; checks: fit_log_fuzz.hpp, the optional hub speed empty or full.

#include "fit_log_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fit = velbench::fit;
  return velbench::fuzz::FuzzFitLog(data, size, "plant.csv", fit::ReadPlantLog, [](const fit::PlantLog& log) {
    velbench::fuzz::CheckFitLog(log, {&log.machine_moment_nm, &log.side_moment_nm, &log.omega_machine_rad_s});
    if (!log.omega_hub_rad_s.empty()) velbench::fuzz::CheckFitLog(log, {&log.omega_hub_rad_s});
  });
}
