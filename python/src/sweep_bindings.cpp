// SPDX-License-Identifier: Apache-2.0
// velbench._velbench: the sweep functions (docs/sweeps.md; python/velbench/sweep/ runs the points
// as Dask tasks). Points cross as dicts (sweep::PointToJson), so they pickle to any worker.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "velbench/sweep/sweep.hpp"

namespace nb = nanobind;

namespace {

using velbench::python::JsonToPython;
namespace sweep = velbench::sweep;

// A point dict as JSON (through Python's json: the dicts are small and plain).
nlohmann::json PointJson(const nb::dict& point) {
  const nb::object dumps = nb::module_::import_("json").attr("dumps");
  return nlohmann::json::parse(nb::cast<std::string>(dumps(point)));
}

nb::dict SpecToPython(const sweep::SweepSpec& s) {
  nb::list grid, drawn;
  for (const sweep::GridAxis& a : s.grid) grid.append(a.key);
  for (const sweep::DrawnParameter& d : s.drawn) drawn.append(d.key);
  nb::dict out;
  out["path"] = s.path;
  out["name"] = s.name;
  out["study"] = s.study == sweep::Study::kScenario ? "scenario" : "street";
  out["metric"] = s.metric;
  out["grid"] = grid;
  out["drawn"] = drawn;
  out["draws"] = s.draws;
  return out;
}

}  // namespace

void BindSweep(nb::module_& m) {
  nb::class_<sweep::SweepSpec>(m, "SweepSpec", "A sweep spec file read and checked whole (load_sweep_spec).")
      .def_prop_ro("info", &SpecToPython, "path, name, study, metric, the grid's and the drawn keys, draws");
  m.def("load_sweep_spec", &sweep::LoadSweepSpec, nb::arg("path"),
        "Reads and checks a sweep spec (docs/sweeps.md); a bad key, type or range raises\n"
        "velbench.ConfigError naming the spec's file, line and key, before any point runs.\n\n"
        "    >>> spec = load_sweep_spec('config/sweeps/delay_boundary.yaml')\n"
        "    >>> spec.info['metric']\n"
        "    'stable'\n");
  m.def(
      "expand_sweep",
      [](const sweep::SweepSpec& spec) {
        nb::list points;
        for (const sweep::SweepPoint& p : sweep::ExpandSweep(spec)) points.append(JsonToPython(sweep::PointToJson(p)));
        return points;
      },
      nb::arg("spec"),
      "The spec's points as dicts, in a fixed order (index, hash, seed, overrides, ...).\n\n"
      "    >>> points = expand_sweep(spec)\n"
      "    >>> points[0]['hash']  # 16 hex digits over the point's inputs\n");
  m.def(
      "run_sweep_point",
      [](const nb::dict& point) {
        const sweep::SweepPoint p = sweep::PointFromJson(PointJson(point));
        nlohmann::json result;
        {
          nb::gil_scoped_release no_gil;
          result = sweep::RunSweepPoint(p);
        }
        return JsonToPython(result);
      },
      nb::arg("point"),
      "Runs one point (GIL released): {'metrics': {...}, 'wall_s': the C++ run's wall time}.\n"
      "A bad value raises velbench.ConfigError at the spec's line.\n\n"
      "    >>> run_sweep_point(points[0])['metrics']['stable']\n");
}
