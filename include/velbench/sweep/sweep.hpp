// SPDX-License-Identifier: Apache-2.0
#pragma once
// Parameter sweeps (docs/sweeps.md): a spec file names a study (a bench scenario or the street
// consumption), grids and Monte Carlo draws over any configuration key by its dotted path, and
// lists of controllers, vehicles, cycles and seeds. The spec is read and checked whole before any
// point runs; the points are expanded deterministically, each with its own seed, so a point gives
// the same row wherever it runs (python/velbench/sweep/ runs them as Dask tasks).
//
// Usage:
//   const SweepSpec spec = LoadSweepSpec("config/sweeps/delay_boundary.yaml");  // throws io::ConfigError
//   for (const SweepPoint& p : ExpandSweep(spec)) {
//     nlohmann::json row = RunSweepPoint(p);   // {"metrics": {...}, "wall_s": ...}
//   }

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "velbench/io/config_reader.hpp"

namespace velbench::sweep {

enum class Study { kScenario, kStreet };

/// One grid axis: a configuration key and its values (YAML text), from a list or from/to/steps.
struct GridAxis {
  std::string key;  ///< dotted path into the bench (scenario) or vehicle (street) configuration
  std::vector<std::string> values;
  int line = 0;  ///< the spec's line naming the key
};

/// One Monte Carlo parameter: drawn per point, absolute or as a factor on the configuration's value.
struct DrawnParameter {
  enum class Distribution { kUniform, kNormal };
  std::string key;
  Distribution distribution = Distribution::kUniform;
  double a = 0.0, b = 0.0;                ///< uniform: from, to; normal: mean, std
  bool scale = false;                     ///< the drawn value multiplies the configuration's own value
  std::map<std::string, double> nominal;  ///< scale: the value in each configuration file
  int line = 0;
};

struct SweepSpec {
  std::string path;  ///< the spec file (named in errors of the points' values)
  std::string name;
  Study study = Study::kScenario;
  std::string scenario;                  ///< study scenario: a single-run scenario of the library
  double duration_s = 0.0;               ///< > 0: shortens (or lengthens) the scenario
  std::vector<std::string> configs;      ///< bench file (scenario) or vehicle files (street), resolved paths
  std::vector<std::string> controllers;  ///< scenario: controller names
  std::vector<std::string> cycles;       ///< street: drive cycle names or paths
  std::string street_mode = "backward";  ///< street: backward | forward
  std::vector<std::uint64_t> seeds;      ///< empty: one seed per point derived from `seed`
  std::uint64_t seed = 1;
  io::ConfigOverrides set;  ///< the same for every point (`set:`)
  std::vector<GridAxis> grid;
  int draws = 0;  ///< Monte Carlo draws per grid point (0: none)
  std::vector<DrawnParameter> drawn;
  std::string metric;  ///< the metric the summary and the plot show
};

/// One point: everything a run needs, and the inputs that identify it.
struct SweepPoint {
  std::int64_t index = 0;
  Study study = Study::kScenario;
  std::string scenario, config, controller, cycle, street_mode;
  double duration_s = 0.0;
  std::uint64_t seed = 1;
  int draw = -1;                  ///< Monte Carlo draw index within its grid point (-1: none)
  io::ConfigOverrides overrides;  ///< `set:`, then the grid's and the draws' values
  std::string hash;               ///< 16 hex digits over the inputs (not the index)
};

/// Reads and checks `path`: every key, type and range, the scenario/controllers/vehicles/cycles
/// by name, and every swept key against the configuration loaders (loaded once with each key at
/// its first value). Errors: io::ConfigError naming the spec's file, line and key.
SweepSpec LoadSweepSpec(const std::string& path);

/// All points in a fixed order: configs x controllers x cycles x grid (first axis slowest) x
/// seeds x draws. Seeds and drawn values depend only on the spec's seed and the point's index.
std::vector<SweepPoint> ExpandSweep(const SweepSpec& spec);

/// The metrics of one point (scenario: report::ScenarioRunJson; street: the consumption
/// figures, without their own "wall_s") and "wall_s", the wall time of the whole C++ run (loading
/// the configuration, the design and the simulation). A bad value: io::ConfigError at the spec.
nlohmann::json RunSweepPoint(const SweepPoint& point);

/// The point's inputs as JSON (the Parquet row's input columns and the hash's text) and back.
nlohmann::json PointToJson(const SweepPoint& point);
SweepPoint PointFromJson(const nlohmann::json& j);

}  // namespace velbench::sweep
