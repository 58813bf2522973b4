// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a coast-down log (fit::ReadCoastdownLog, `velbench fit coastdown LOG.csv`).
// Errors are fit::FitLogError; checks: fit_log_fuzz.hpp and finite metadata when given.

#include "fit_log_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fit = velbench::fit;
  return velbench::fuzz::FuzzFitLog(
      data, size, "coastdown.csv", fit::ReadCoastdownLog, [](const fit::CoastdownLog& log) {
        velbench::fuzz::CheckFitLog(log, {&log.speed_m_s});
        velbench::fuzz::Require(!log.mass_kg || std::isfinite(*log.mass_kg), "a finite mass_kg");
        velbench::fuzz::Require(!log.rotational_mass_factor || std::isfinite(*log.rotational_mass_factor),
                                "a finite rotational_mass_factor");
      });
}
