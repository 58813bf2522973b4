// SPDX-License-Identifier: Apache-2.0
// velbench.ConfigError, BenchConfig, Vehicle, load_bench_config, load_vehicle, analyze.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/report/analysis_json.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::python {
namespace {

// io::ConfigError as velbench.ConfigError (a ValueError): str() is the CLI's message
// ("config/bench/default.yaml:12: plant.J_W_kgm2: must be in ..."); file, line, key attributes.
void BindConfigError(nb::module_& m) {
  static nb::exception<io::ConfigError> error(m, "ConfigError", PyExc_ValueError);
  error.doc() =
      "A configuration file or override that cannot be used, located as the CLI locates it.\n\n"
      "Attributes: file (the file, or 'override'), line (0: none), key (dotted path).\n\n"
      "    >>> try:\n"
      "    ...     velbench.load_bench_config(overrides={'plant.J_W_kgm2': -1})\n"
      "    ... except velbench.ConfigError as e:\n"
      "    ...     print(e.file, e.line, e.key)\n";
  nb::register_exception_translator(
      [](const std::exception_ptr& p, void* type) {
        try {
          std::rethrow_exception(p);
        } catch (const io::ConfigError& e) {
          nb::object value = nb::handle(static_cast<PyObject*>(type))(e.what());
          value.attr("file") = e.file();
          value.attr("line") = e.line();
          value.attr("key") = e.key();
          PyErr_SetObject(static_cast<PyObject*>(type), value.ptr());
        }
      },
      error.ptr());
}

loop::BenchConfig LoadBench(const std::optional<std::string>& path, const std::optional<nb::dict>& overrides) {
  const io::ConfigOverrides o = OverridesFromPython(overrides);
  nb::gil_scoped_release no_gil;
  return loop::LoadBenchConfig(path ? *path : loop::DefaultBenchConfigPath(), o);
}

vehicle::VehicleParams LoadVehicle(const std::optional<std::string>& name_or_path,
                                   const std::optional<nb::dict>& overrides) {
  const io::ConfigOverrides o = OverridesFromPython(overrides);
  nb::gil_scoped_release no_gil;
  return vehicle::LoadVehicle(name_or_path ? *name_or_path : vehicle::DefaultVehiclePath(), o);
}

nb::object Analyze(const std::optional<loop::BenchConfig>& config, const std::vector<double>& extra_delay_s) {
  nlohmann::json j;
  {
    nb::gil_scoped_release no_gil;
    const loop::BenchConfig cfg = ConfigOrDefault(config);
    j = report::AnalysisJson(cfg, report::AnalyzeBenchConfig(cfg, extra_delay_s));
  }
  return SummaryToPython(std::move(j));
}

}  // namespace

void BindConfig(nb::module_& m) {
  BindConfigError(m);
  nb::class_<loop::BenchConfig>(m, "BenchConfig",
                                "A bench configuration (config/bench/*.yaml) with its overrides applied.\n\n"
                                "    >>> cfg = velbench.load_bench_config(overrides={'plant.J_W_kgm2': 0.2})\n"
                                "    >>> cfg.name, cfg.source_file, cfg.step_s\n")
      .def_ro("name", &loop::BenchConfig::name)
      .def_ro("source_file", &loop::BenchConfig::source_file)
      .def_prop_ro(
          "step_s", [](const loop::BenchConfig& c) { return c.loop.step_s; }, "the loop's period in s")
      .def("__repr__", [](const loop::BenchConfig& c) { return "<velbench.BenchConfig '" + c.source_file + "'>"; });
  nb::class_<vehicle::VehicleParams>(m, "Vehicle",
                                     "A street vehicle (config/vehicles/*.yaml) with its overrides applied.\n\n"
                                     "    >>> leaf = velbench.load_vehicle('nissan_leaf_40kwh')\n"
                                     "    >>> leaf.name\n")
      .def_ro("name", &vehicle::VehicleParams::name)
      .def_ro("initial_soc", &vehicle::VehicleParams::initial_soc)
      .def("__repr__", [](const vehicle::VehicleParams& v) { return "<velbench.Vehicle '" + v.name + "'>"; });

  m.def("load_bench_config", &LoadBench, nb::arg("path") = nb::none(), nb::arg("overrides") = nb::none(),
        "Reads a bench configuration (default: config/bench/default.yaml) and sets keys by their\n"
        "dotted path first. A bad file, value or key raises ConfigError naming file, line and key.\n\n"
        "    >>> cfg = velbench.load_bench_config(overrides={'plant.J_W_kgm2': 0.2})\n");
  m.def("load_vehicle", &LoadVehicle, nb::arg("name_or_path") = nb::none(), nb::arg("overrides") = nb::none(),
        "Reads a vehicle: a shipped name (config/vehicles/NAME.yaml) or a file (default: the\n"
        "dissertation's research vehicle), with keys set by dotted path.\n\n"
        "    >>> v = velbench.load_vehicle('nissan_leaf_40kwh', {'battery.initial_soc': 0.5})\n");
  m.def("analyze", &Analyze, nb::arg("config") = nb::none(), nb::arg("extra_delay_s") = std::vector<double>{},
        "Designs the controllers and analyses their loops: the dict of `velbench analyze --json`\n"
        "(gains, poles, margins with and without the delays, the largest stable T_m; with\n"
        "extra_delay_s the same per extra dead time on T_m, key 'extra_delay'). docs/analyze.md.\n\n"
        "    >>> a = velbench.analyze(velbench.load_bench_config(overrides={'plant.J_W_kgm2': 0.2}))\n"
        "    >>> a['controllers']['LQI']['max_stable_Tm_s']\n");
}

}  // namespace velbench::python
