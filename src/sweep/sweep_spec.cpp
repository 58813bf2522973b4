// SPDX-License-Identifier: Apache-2.0
// The sweep spec file (docs/sweeps.md): read with io::ConfigFile, every swept key checked against
// the configuration loaders before any point runs.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "sweep_internal.hpp"

#include "velbench/io/config_path.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/control/controller_kind.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/report/scenario_json.hpp"
#include "velbench/report/replay_json.hpp"
#include "velbench/scenario/scenario_library.hpp"
#include "velbench/sweep/sweep.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::sweep {
namespace {

using io::ConfigError;
using io::ConfigNode;

constexpr long long kMaxPoints = 10'000'000;

// A shipped file relative to the configuration directory ("bench/default.yaml"), else a path
// (absolute, or relative to the spec's folder).
std::string ResolveConfig(const std::string& spec_path, const std::string& name) {
  std::error_code error;
  if (!name.empty() && name.front() != '/' && std::filesystem::exists(io::ConfigPath(name), error))
    return io::ConfigPath(name);
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (std::filesystem::path(spec_path).parent_path() / p).string();
}

// Two equal entries would be two runs of one point (one hash): an error at `key`.
void RejectDuplicates(const ConfigNode& n, const std::string& key, const std::vector<std::string>& values) {
  std::set<std::string> seen;
  for (const std::string& v : values)
    if (!seen.insert(v).second) n.Fail(key, "'" + v + "' is given twice (two runs of one point)");
}

// A list, or `fallback` when the key is absent.
std::vector<std::string> TextsOr(const ConfigNode& n, const std::string& key, std::vector<std::string> fallback) {
  if (n.Has(key)) {
    std::vector<std::string> values = n.Texts(key);
    RejectDuplicates(n, key, values);
    return values;
  }
  (void)n.TextOr(key, "", {});  // absent: marks the key as known
  return fallback;
}

void ReadScenarioStudy(const ConfigNode& root, SweepSpec& spec) {
  spec.scenario = root.Text("scenario", {});
  const scenario::ScenarioEntry* entry = scenario::FindScenario(spec.scenario);
  if (entry == nullptr || entry->kind != scenario::ScenarioKind::kSingleRun) {
    std::string names;
    for (const auto& e : scenario::ScenarioLibrary())
      if (e.kind == scenario::ScenarioKind::kSingleRun) names += (names.empty() ? "" : ", ") + e.name;
    root.Fail("scenario", "'" + spec.scenario + "' is not a single-run scenario (one of: " + names + ")");
  }
  spec.duration_s = root.InRangeOr("duration_s", 0.0, {0.0, 3600.0});
  spec.configs = {ResolveConfig(spec.path, root.TextOr("bench", "bench/default.yaml", {}))};
  spec.controllers = TextsOr(root, "controllers", {"LQI*"});
  for (const std::string& c : spec.controllers) {
    try {
      (void)control::ParseAxleControllerKind(c);
    } catch (const std::invalid_argument& e) {
      root.Fail("controllers", e.what());
    }
  }
}

void ReadStreetStudy(const ConfigNode& root, SweepSpec& spec) {
  const std::vector<std::string> vehicles = TextsOr(root, "vehicles", {"a_class_research_ev"});
  for (const std::string& v : vehicles) {
    const std::string shipped = "vehicles/" + v + ".yaml";
    spec.configs.push_back(v.find('/') == std::string::npos && v.find('.') == std::string::npos
                               ? io::ConfigPath(shipped)
                               : ResolveConfig(spec.path, v));
  }
  spec.cycles = root.Texts("cycles");
  RejectDuplicates(root, "cycles", spec.cycles);
  for (const std::string& c : spec.cycles) {
    try {
      (void)io::LoadDriveCycle(c);
    } catch (const std::exception& e) {
      root.Fail("cycles", std::string("drive cycle '") + c + "': " + e.what());
    }
  }
  spec.street_mode = root.TextOr("mode", "backward", {"backward", "forward"});
}

std::vector<std::string> ReadAxisValues(const ConfigNode& axis) {
  if (axis.Has("values")) {
    std::vector<std::string> values = axis.Texts("values");
    RejectDuplicates(axis, "values", values);
    return values;
  }
  const double from = axis.Number("from");
  const double to = axis.Number("to");
  const auto steps = static_cast<int>(axis.Integer("steps", 1, 1'000'000));
  if (steps > 1 && from == to) axis.Fail("to", "equals 'from': the range is empty (give steps: 1)");
  std::vector<std::string> values;
  for (int i = 0; i < steps; ++i) {
    const double t = steps == 1 ? 0.0 : static_cast<double>(i) / (steps - 1);
    values.push_back(NumberText(i + 1 == steps && steps > 1 ? to : from + (to - from) * t));
  }
  RejectDuplicates(axis, "steps", values);  // from and to closer than `steps` doubles
  return values;
}

void ReadGrid(const ConfigNode& root, SweepSpec& spec) {
  const auto grid = root.OptionalChild("grid");
  if (!grid) return;
  for (const std::string& key : grid->Keys()) {
    const ConfigNode axis = grid->Child(key);
    spec.grid.push_back({key, ReadAxisValues(axis), grid->LineOf(key)});
    axis.RejectUnknownKeys();
  }
  if (spec.grid.empty()) root.Fail("grid", "no keys: give at least one, or leave 'grid' out");
}

DrawnParameter ReadDrawn(const ConfigNode& params, const std::string& key) {
  const ConfigNode n = params.Child(key);
  DrawnParameter d;
  d.key = key;
  d.line = params.LineOf(key);
  if (n.Text("distribution", {"uniform", "normal"}) == "uniform") {
    d.a = n.Number("from");
    d.b = n.Number("to");
    if (!(d.a < d.b)) n.Fail("to", "must be greater than 'from' (the range is empty)");
  } else {
    d.distribution = DrawnParameter::Distribution::kNormal;
    d.a = n.Number("mean");
    d.b = n.InRange("std", {0.0, 1e300});
  }
  d.scale = n.BoolOr("scale", false);
  n.RejectUnknownKeys();
  return d;
}

void ReadMonteCarlo(const ConfigNode& root, SweepSpec& spec) {
  const auto mc = root.OptionalChild("monte_carlo");
  if (!mc) return;
  spec.draws = static_cast<int>(mc->Integer("draws", 1, kMaxPoints));
  const ConfigNode params = mc->Child("parameters");
  for (const std::string& key : params.Keys()) spec.drawn.push_back(ReadDrawn(params, key));
  if (spec.drawn.empty()) mc->Fail("parameters", "no keys: give at least one parameter to draw");
  mc->RejectUnknownKeys();
}

void ReadSet(const ConfigNode& root, SweepSpec& spec) {
  const auto set = root.OptionalChild("set");
  if (!set) return;
  for (const std::string& key : set->Keys()) spec.set.push_back({key, set->Text(key, {}), spec.path, set->LineOf(key)});
}

void ReadSeeds(const ConfigNode& root, SweepSpec& spec) {
  spec.seed = static_cast<std::uint64_t>(root.IntegerOr("seed", 1, 0, kMaxSeed));
  for (const std::string& s : TextsOr(root, "seeds", {})) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || s.front() == '-' || v > static_cast<unsigned long long>(kMaxSeed))
      root.Fail("seeds", "'" + s + "' is not a seed (an integer in [0, 2^53])");
    spec.seeds.push_back(v);
  }
}

// The configuration's own value of `key` (a number), for a parameter drawn as a scale.
double NominalValue(const std::string& config, const std::string& spec_path, const DrawnParameter& d) {
  const io::ConfigFile file(config);
  ConfigNode node = file.root();
  std::string rest = d.key;
  for (std::size_t dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    if (!node.Has(rest.substr(0, dot))) break;
    node = node.Child(rest.substr(0, dot));
    rest.erase(0, dot + 1);
  }
  if (rest.find('.') != std::string::npos || !node.Has(rest)) {
    throw ConfigError(spec_path, d.line, d.key,
                      "scale: true needs the key's value in " + config + ", which does not set it");
  }
  return node.Number(rest);
}

// Loads every configuration once per swept value (the other keys at their first values): an
// unknown key, a wrong type or a value out of range fails here, naming the spec.
void ValidateOverrides(SweepSpec& spec) {
  for (const std::string& config : spec.configs) {
    io::ConfigOverrides first = spec.set;
    for (const GridAxis& a : spec.grid) first.push_back({a.key, a.values.front(), spec.path, a.line});
    for (DrawnParameter& d : spec.drawn) {
      double v = d.a;
      if (d.scale) v *= d.nominal[config] = NominalValue(config, spec.path, d);
      first.push_back({d.key, NumberText(v), spec.path, d.line});
    }
    LoadConfigFor(spec.study, config, first);
    for (std::size_t i = 0; i < spec.grid.size(); ++i) {
      io::ConfigOverrides each = first;
      for (const std::string& v : spec.grid[i].values) {
        each[spec.set.size() + i].value = v;
        LoadConfigFor(spec.study, config, each);
      }
    }
  }
}

void ReadMetric(const ConfigNode& root, SweepSpec& spec) {
  const nlohmann::json names = spec.study == Study::kScenario ? report::ScenarioRunJson(scenario::RunSummary{})
                                                              : report::StreetJson(vehicle::StreetSummary{});
  spec.metric = root.TextOr(
      "metric", spec.study == Study::kScenario ? "peak_error_after_event_rad_s" : "consumption_wh_per_km", {});
  if (!names.contains(spec.metric) || !(names[spec.metric].is_number() || names[spec.metric].is_boolean())) {
    std::string list;
    for (const auto& [k, v] : names.items())
      if (v.is_number() || v.is_boolean()) list += (list.empty() ? "" : ", ") + k;
    root.Fail("metric", "'" + spec.metric + "' is not a metric of this study (one of: " + list + ")");
  }
}

}  // namespace

void LoadConfigFor(Study study, const std::string& config, const io::ConfigOverrides& overrides) {
  if (study == Study::kScenario) {
    (void)loop::BenchSetup::FromConfig(loop::LoadBenchConfig(config, overrides));
  } else {
    (void)vehicle::LoadVehicleConfig(config, overrides);
  }
}

SweepSpec LoadSweepSpec(const std::string& path) {
  const io::ConfigFile file(path);
  const ConfigNode& root = file.root();
  SweepSpec spec;
  spec.path = path;
  spec.name = root.TextOr("name", std::filesystem::path(path).stem().string(), {});
  spec.study = root.Text("study", {"scenario", "street"}) == "scenario" ? Study::kScenario : Study::kStreet;
  if (spec.study == Study::kScenario) {
    ReadScenarioStudy(root, spec);
  } else {
    ReadStreetStudy(root, spec);
  }
  ReadSeeds(root, spec);
  ReadSet(root, spec);
  ReadGrid(root, spec);
  ReadMonteCarlo(root, spec);
  ReadMetric(root, spec);
  root.RejectUnknownKeys();
  if (PointCount(spec) > kMaxPoints) root.Fail("grid", "more than 10,000,000 points");
  ValidateOverrides(spec);
  return spec;
}

}  // namespace velbench::sweep
