// SPDX-License-Identifier: Apache-2.0
#pragma once
// `velbench fit`: offline identification from logs (issue 7 items 1-2; docs/identification.md).
//
//   velbench fit plant|battery|coastdown --log FILE [--json]
//   velbench fit synth plant|battery|coastdown --out FILE [--seed N] [--noise X]
//
// Exit status: 0 a well-conditioned, converged fit; 2 a malformed or unidentifiable log (the
// message names file and line); 3 the fit ran but is ill-conditioned or did not converge (the
// summary is printed, with the warning).
#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace velbench::app {

struct FitCommandOptions {
  std::string action;      ///< plant | battery | coastdown | synth (set by the subcommand)
  std::string synth_kind;  ///< synth: plant | battery | coastdown
  std::string log;         ///< the log to fit
  std::string out;         ///< synth: the log to write
  std::string config;      ///< plant: start values from this bench configuration's plant
  bool json = false;
  std::uint64_t seed = 1;
  std::optional<double> noise;                            ///< synth: measurement noise std (default per kind)
  double segment_s = 0.05;                                ///< plant: multiple-shooting segment
  bool no_hub = false;                                    ///< plant: ignore omega_hub_rad_s
  double knot_spacing = 0.1;                              ///< battery: SOC between OCV knots
  std::optional<double> mass_kg, rotational_mass_factor;  ///< coastdown: override the log's metadata
};

int RunFitCommand(const FitCommandOptions& options);
CLI::App* AddFitCommand(CLI::App& app, FitCommandOptions& options);

}  // namespace velbench::app
