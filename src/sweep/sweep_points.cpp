// SPDX-License-Identifier: Apache-2.0
// Expanding a sweep into points (fixed order, per-point seeds and draws) and running one point.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sweep_internal.hpp"
#include "velbench/core/fnv1a.hpp"
#include "velbench/control/controller_kind.hpp"
#include "velbench/core/random.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/report/scenario_json.hpp"
#include "velbench/report/replay_json.hpp"
#include "velbench/scenario/scenario_library.hpp"
#include "velbench/sweep/sweep.hpp"
#include "velbench/vehicle/street_model.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::sweep {
namespace {

// The seed of point `index`: a function of the spec's seed and the index only.
std::uint64_t DeriveSeed(std::uint64_t spec_seed, std::int64_t index) {
  core::Random rng(spec_seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(index));
  return static_cast<std::uint64_t>(rng.Uniform01() * 0x1.0p53);
}

double Draw(const DrawnParameter& d, core::Random& rng) {
  if (d.distribution == DrawnParameter::Distribution::kUniform) return rng.Uniform(d.a, d.b);
  const double u1 = 1.0 - rng.Uniform01();  // (0, 1]: log is finite
  const double u2 = rng.Uniform01();
  return d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);  // Box-Muller
}

std::string Hash(const SweepPoint& p) {
  nlohmann::json j = PointToJson(p);
  j.erase("index");
  j.erase("hash");
  for (auto& o : j["overrides"]) {  // the values identify the point, not where the spec named them
    o.erase("source");
    o.erase("line");
  }
  const std::string text = j.dump();
  return core::Fnv1a64Hex(text);
}

// Grid point `g` (mixed radix, the first axis slowest) as overrides.
io::ConfigOverrides GridOverrides(const SweepSpec& spec, long long g) {
  io::ConfigOverrides out;
  for (std::size_t i = spec.grid.size(); i-- > 0;) {
    const GridAxis& a = spec.grid[i];
    const auto n = static_cast<long long>(a.values.size());
    out.insert(out.begin(), {a.key, a.values[static_cast<std::size_t>(g % n)], spec.path, a.line});
    g /= n;
  }
  return out;
}

// a * b, held at kTooMany (the count only has to say "too many" beyond the limit).
long long TimesAtMost(long long a, std::size_t b) {
  constexpr long long kTooMany = 1LL << 40;
  const auto m = static_cast<long long>(std::max<std::size_t>(1, b));
  return a > kTooMany / m ? kTooMany : a * m;
}

long long GridSize(const SweepSpec& spec) {
  long long n = 1;
  for (const GridAxis& a : spec.grid) n = TimesAtMost(n, a.values.size());
  return n;
}

}  // namespace

std::string NumberText(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

long long PointCount(const SweepSpec& spec) {
  long long n = TimesAtMost(GridSize(spec), spec.configs.size());
  n = TimesAtMost(n, spec.controllers.size());
  n = TimesAtMost(n, spec.cycles.size());
  n = TimesAtMost(n, spec.seeds.size());
  return TimesAtMost(n, static_cast<std::size_t>(std::max(1, spec.draws)));
}

std::vector<SweepPoint> ExpandSweep(const SweepSpec& spec) {
  const std::vector<std::string> none{""};
  const auto& controllers = spec.controllers.empty() ? none : spec.controllers;
  const auto& cycles = spec.cycles.empty() ? none : spec.cycles;
  const std::vector<std::uint64_t> derived{0};
  const auto& seeds = spec.seeds.empty() ? derived : spec.seeds;
  std::vector<SweepPoint> points;
  points.reserve(static_cast<std::size_t>(PointCount(spec)));
  for (const std::string& config : spec.configs)
    for (const std::string& controller : controllers)
      for (const std::string& cycle : cycles)
        for (long long g = 0; g < GridSize(spec); ++g)
          for (const std::uint64_t seed : seeds)
            for (int draw = 0; draw < std::max(1, spec.draws); ++draw) {
              SweepPoint p;
              p.index = static_cast<std::int64_t>(points.size());
              p.study = spec.study;
              p.scenario = spec.scenario;
              p.config = config;
              p.controller = controller;
              p.cycle = cycle;
              p.street_mode = spec.street_mode;
              p.duration_s = spec.duration_s;
              p.seed = spec.seeds.empty() ? DeriveSeed(spec.seed, p.index) : seed;
              p.draw = spec.draws > 0 ? draw : -1;
              p.overrides = spec.set;
              for (auto& o : GridOverrides(spec, g)) p.overrides.push_back(o);
              core::Random rng(DeriveSeed(spec.seed, p.index) ^ 0xD1B54A32D192ED03ULL);
              for (const DrawnParameter& d : spec.drawn) {
                const double v = Draw(d, rng);
                p.overrides.push_back({d.key, NumberText(d.scale ? v * d.nominal.at(config) : v), spec.path, d.line});
              }
              p.hash = Hash(p);
              points.push_back(std::move(p));
            }
  return points;
}

namespace {

nlohmann::json RunScenarioPoint(const SweepPoint& p) {
  scenario::PreparedScenario prepared =
      scenario::PrepareScenario(p.scenario, loop::LoadBenchConfig(p.config, p.overrides));
  if (p.duration_s > 0.0) prepared.spec.duration_s = p.duration_s;
  scenario::RunOptions run;
  run.controller = control::ParseAxleControllerKind(p.controller);
  run.seed = p.seed;
  run.record_every = 0;
  return report::ScenarioRunJson(scenario::RunScenario(prepared.setup, prepared.spec, run));
}

nlohmann::json RunStreetPoint(const SweepPoint& p) {
  const vehicle::VehicleParams v = vehicle::LoadVehicleConfig(p.config, p.overrides);
  vehicle::StreetOptions options = vehicle::StreetOptionsFromText(p.street_mode);
  options.record_interval_s = 0.0;
  return report::StreetJson(vehicle::StreetModel(v, options).Run(io::LoadDriveCycle(p.cycle)));
}

}  // namespace

nlohmann::json RunSweepPoint(const SweepPoint& point) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json metrics = point.study == Study::kScenario ? RunScenarioPoint(point) : RunStreetPoint(point);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  metrics.erase("wall_s");  // the point's wall time is the whole run's, below
  return {{"metrics", std::move(metrics)}, {"wall_s", wall.count()}};
}

nlohmann::json PointToJson(const SweepPoint& p) {
  nlohmann::json overrides = nlohmann::json::array();
  for (const io::ConfigOverride& o : p.overrides)
    overrides.push_back({{"key", o.key}, {"value", o.value}, {"source", o.source}, {"line", o.line}});
  return {{"index", p.index},
          {"study", p.study == Study::kScenario ? "scenario" : "street"},
          {"scenario", p.scenario},
          {"config", p.config},
          {"controller", p.controller},
          {"cycle", p.cycle},
          {"street_mode", p.street_mode},
          {"duration_s", p.duration_s},
          {"seed", p.seed},
          {"draw", p.draw},
          {"overrides", std::move(overrides)},
          {"hash", p.hash}};
}

SweepPoint PointFromJson(const nlohmann::json& j) {
  SweepPoint p;
  p.index = j.at("index").get<std::int64_t>();
  p.study = j.at("study").get<std::string>() == "street" ? Study::kStreet : Study::kScenario;
  p.scenario = j.at("scenario").get<std::string>();
  p.config = j.at("config").get<std::string>();
  p.controller = j.at("controller").get<std::string>();
  p.cycle = j.at("cycle").get<std::string>();
  p.street_mode = j.at("street_mode").get<std::string>();
  p.duration_s = j.at("duration_s").get<double>();
  p.seed = j.at("seed").get<std::uint64_t>();
  p.draw = j.at("draw").get<int>();
  for (const auto& o : j.at("overrides"))
    p.overrides.push_back({o.at("key").get<std::string>(), o.at("value").get<std::string>(),
                           o.at("source").get<std::string>(), o.at("line").get<int>()});
  p.hash = j.at("hash").get<std::string>();
  return p;
}

}  // namespace velbench::sweep
