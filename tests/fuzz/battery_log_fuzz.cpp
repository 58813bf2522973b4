// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a battery identification log (fit::ReadBatteryLog, `velbench fit battery LOG.csv`).
// Errors are fit::FitLogError; checks: fit_log_fuzz.hpp and 0 <= soc <= 1.

#include "fit_log_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fit = velbench::fit;
  return velbench::fuzz::FuzzFitLog(data, size, "battery.csv", fit::ReadBatteryLog, [](const fit::BatteryLog& log) {
    velbench::fuzz::CheckFitLog(log, {&log.current_a, &log.voltage_v, &log.soc});
    for (const double soc : log.soc) velbench::fuzz::Require(soc >= 0.0 && soc <= 1.0, "soc in [0, 1]");
  });
}
