// SPDX-License-Identifier: Apache-2.0
// The runs: scenarios (single, delay sweep, parameter uncertainty), the street model, the VEL
// bench replay at levels 1-3, the roller dynamometer and the NARX evaluation. Each returns
// (summary dict, series dict of numpy arrays) and runs without the GIL.
#include <nanobind/stl/optional.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "velbench/control/controller_kind.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/narx/narx_training.hpp"
#include "velbench/replay/bench_references.hpp"
#include "velbench/replay/narx_motor_model.hpp"
#include "velbench/report/narx_json.hpp"
#include "velbench/report/replay_json.hpp"
#include "velbench/report/run_verdict.hpp"
#include "velbench/report/scenario_json.hpp"
#include "velbench/vehicle/street_model.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench::python {
namespace {

using Config = std::optional<loop::BenchConfig>;
using Vehicle = std::optional<vehicle::VehicleParams>;

// What a run hands back to Python once it holds the GIL again: the summary and the series.
using RunOutput = std::pair<nlohmann::json, core::TimeSeries>;

nb::tuple ToPython(RunOutput&& out) {
  return nb::make_tuple(SummaryToPython(std::move(out.first)), SeriesToPython(std::move(out.second)));
}

vehicle::VehicleParams VehicleOrDefault(const Vehicle& v) {
  return v ? *v : vehicle::LoadVehicle(vehicle::DefaultVehiclePath());
}

double CheckedRate(double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw std::invalid_argument("record_rate_hz must be > 0");
  return rate_hz;
}
double RecordInterval(double rate_hz) { return 1.0 / CheckedRate(rate_hz); }

// The draws of a Monte Carlo study as columns (one row per draw; the CSV of `velbench scenario --csv`).
core::TimeSeries DrawSeries(const std::vector<scenario::DelayDraw>& draws) {
  core::TimeSeries s{{"T_m_s", "stable", "peak_error_after_event_rad_s", "recovery_time_s", "tripped"}, {}};
  for (const auto& d : draws) {
    s.values.insert(s.values.end(), {d.T_m_s, d.run.stable ? 1.0 : 0.0, d.run.peak_error_after_event_rad_s,
                                     d.run.recovery_time_s, d.run.tripped ? 1.0 : 0.0});
  }
  return s;
}
core::TimeSeries DrawSeries(const std::vector<scenario::UncertaintyDraw>& draws) {
  core::TimeSeries s{{"J_Pt2W_scale", "K_Ax_scale", "stable", "peak_error_after_event_rad_s", "recovery_time_s",
                      "max_machine_moment_nm", "over_rating"},
                     {}};
  for (const auto& d : draws) {
    s.values.insert(s.values.end(),
                    {d.J_Pt2W_scale, d.K_Ax_scale, d.run.stable ? 1.0 : 0.0, d.run.peak_error_after_event_rad_s,
                     d.run.recovery_time_s, d.run.max_machine_moment_nm, d.over_rating ? 1.0 : 0.0});
  }
  return s;
}

RunOutput Scenario(const std::string& name, const Config& config, const std::string& controller, std::uint64_t seed,
                   double record_rate_hz, bool record, int draws) {
  const scenario::PreparedScenario prepared = scenario::PrepareScenario(name, ConfigOrDefault(config));
  const loop::BenchSetup& setup = prepared.setup;
  const scenario::ScenarioSpec& spec = prepared.spec;
  scenario::RunOptions run;
  run.controller = control::ParseAxleControllerKind(controller);
  run.seed = seed;
  run.record_every = scenario::RecordEvery(CheckedRate(record_rate_hz), setup.step_s);
  RunOutput out;
  switch (prepared.entry->kind) {
    case scenario::ScenarioKind::kSingleRun:
      out.first = report::ScenarioRunJson(scenario::RunScenario(setup, spec, run, record ? &out.second : nullptr));
      break;
    case scenario::ScenarioKind::kDelaySweep: {
      const int n = draws > 0 ? draws : scenario::kDefaultDelayDraws;
      const auto result = scenario::RunDelaySweep(setup, spec, run, n);
      out.first = report::DelaySweepJson(run, result, scenario::SummarizeDelaySweep(result, n));
      out.second = DrawSeries(result);
      break;
    }
    case scenario::ScenarioKind::kParameterUncertainty: {
      const int n = draws > 0 ? draws : scenario::kDefaultUncertaintyDrawsPerGroup;
      const auto result = scenario::RunParameterUncertainty(setup, spec, run, n);
      out.first = report::UncertaintyJson(run, n, scenario::SummarizeParameterUncertainty(result, n));
      out.second = DrawSeries(result);
      break;
    }
  }
  return out;
}

RunOutput Street(const std::string& cycle_name, const Vehicle& vehicle_in, const std::string& mode,
                 const std::string& integrator, double step_s, double record_rate_hz) {
  vehicle::StreetOptions opt = vehicle::StreetOptionsFromText(mode, integrator);
  const io::DriveCycle cycle = io::LoadDriveCycle(cycle_name);
  const vehicle::VehicleParams v = VehicleOrDefault(vehicle_in);
  opt.step_s = step_s;
  opt.record_interval_s = vehicle::StreetRecordInterval(CheckedRate(record_rate_hz), step_s);
  RunOutput out;
  const vehicle::StreetSummary s = vehicle::StreetModel(v, opt).Run(cycle, &out.second);
  out.first = report::StreetJson(s);
  report::JudgeRun(out.first, vehicle::CheckStreetResult(s), {s.interrupted, false, ""});
  return out;
}

// A level-1 pedal from a CAN log: the log, its DBC (none: the shipped one) and MESSAGE.SIGNAL.
struct PedalLogArgs {
  std::optional<std::string> log, dbc, signal;
};

RunOutput BenchReplay(int level, const std::optional<std::string>& cycle, const std::optional<std::string>& maneuver,
                      const std::optional<std::string>& narx, const PedalLogArgs& pedal_args, const Config& config,
                      const Vehicle& vehicle_in, double record_rate_hz) {
  if (level < 1 || level > 3) throw std::invalid_argument("run_bench_replay: level must be 1, 2 or 3");
  if ((level == 3) != narx.has_value())
    throw std::invalid_argument("run_bench_replay: narx=FILE goes with level 3 (and only there)");
  if ((level == 1) != maneuver.has_value() || (level >= 2) != cycle.has_value())
    throw std::invalid_argument("run_bench_replay: level 1 takes maneuver=FILE, levels 2 and 3 cycle=NAME|FILE");
  if (!pedal_args.log && (pedal_args.dbc || pedal_args.signal))
    throw std::invalid_argument("run_bench_replay: dbc= and pedal_signal= go with pedal_log=FILE");
  if (pedal_args.log && level != 1) throw std::invalid_argument("run_bench_replay: pedal_log=FILE is for level 1");
  const vehicle::VehicleParams v = VehicleOrDefault(vehicle_in);
  const loop::BenchSetup setup = loop::BenchSetup::FromConfig(ConfigOrDefault(config));
  replay::ManeuverInputs in;
  replay::BenchReferences& refs = in.refs;
  if (level == 1) {
    replay::PedalLogSource pedal;
    if (pedal_args.log) pedal.log = *pedal_args.log;
    if (pedal_args.dbc) pedal.dbc = *pedal_args.dbc;
    if (pedal_args.signal) pedal.signal = *pedal_args.signal;
    in = replay::LoadManeuverInputs(v, *maneuver, pedal_args.log ? &pedal : nullptr, 1e-3);
  } else {
    std::optional<replay::NarxMotorModel> model;
    if (level == 3) model.emplace(replay::LoadNarxMotorModel(*narx, vehicle::StreetOptions{}.load_step_s));
    refs = replay::StreetReferences(v, io::LoadDriveCycle(*cycle), 1e-3, nullptr, nullptr, nullptr,
                                    model ? &*model : nullptr);
  }
  replay::VelReplayOptions opt;
  opt.record_rate_hz = 1.0 / RecordInterval(record_rate_hz);
  replay::VelReplayResult r = replay::RunVelReplay(setup, v, refs, opt);
  RunOutput out;
  out.first = report::VelReplayJson(r, control::ToString(opt.controller), setup.step_s);
  if (in.pedal_log) out.first["pedal_log"] = report::PedalLogJson(*pedal_args.log, in);
  report::JudgeRun(out.first, replay::CheckReplayResult(r), {r.interrupted, r.tripped, r.trip_reason});
  out.second = std::move(r.series);
  return out;
}

RunOutput Roller(const std::string& cycle_name, const Vehicle& vehicle_in, const std::string& friction,
                 bool compare_street, std::optional<double> roller_radius_m, std::optional<double> restraint_height_m,
                 double record_rate_hz) {
  if (friction != "lugre" && friction != "none") throw std::invalid_argument("friction must be lugre or none");
  roller::RollerOptions opt;
  opt.friction = friction == "none" ? roller::RollerOptions::Friction::kNone : roller::RollerOptions::Friction::kLugre;
  if (roller_radius_m) opt.geometry.roller_radius_m = *roller_radius_m;
  if (restraint_height_m) opt.restraint_height_m = *restraint_height_m;
  opt.compare_street = compare_street;
  opt.record_interval_s = RecordInterval(record_rate_hz);
  const io::DriveCycle cycle = io::LoadDriveCycle(cycle_name);
  RunOutput out;
  const roller::RollerSummary s = roller::RunRollerDyno(VehicleOrDefault(vehicle_in), cycle, opt, &out.second);
  out.first = report::RollerSummaryJson(s, opt);
  report::JudgeRun(out.first, roller::CheckRollerResult(s), {s.interrupted, false, ""});
  return out;
}

RunOutput NarxEvaluate(const std::string& model_file, const std::string& data_file) {
  const narx::NarxModel m = narx::LoadNarxModel(model_file);
  const narx::NarxData d = narx::LoadNarxCsv(data_file);
  narx::CheckSamplePeriod(m, d, data_file);
  const auto free_run = narx::SimulateFreeRun(m, d);
  const auto one_step = narx::SimulateOneStep(m, d);
  RunOutput out;
  out.first = report::NarxEvalJson(model_file, d, narx::Metrics(d.me_nm, free_run), narx::Metrics(d.me_nm, one_step));
  out.second.columns = {"t_s", "me_nm", "me_free_run_nm", "me_one_step_nm"};
  out.second.values.reserve(4 * d.size());
  for (std::size_t k = 0; k < d.size(); ++k)
    out.second.values.insert(out.second.values.end(), {d.t_s[k], d.me_nm[k], free_run[k], one_step[k]});
  return out;
}

// `f` with the GIL released (the arguments are C++ values by then), its output back as Python.
template <typename F>
nb::tuple WithoutGil(F&& f) {
  RunOutput out;
  {
    nb::gil_scoped_release no_gil;
    out = f();
  }
  return ToPython(std::move(out));
}

void BindScenario(nb::module_& m) {
  m.def(
      "scenarios",
      [] {
        nb::dict out;
        for (const auto& e : scenario::ScenarioLibrary()) out[e.name.c_str()] = e.description;
        return out;
      },
      "The scenarios of ch. 4.3.4-4.3.7 by name, with their descriptions (`velbench scenario --list`).");
  m.def(
      "run_scenario",
      [](const std::string& name, const Config& config, const std::string& controller, std::uint64_t seed,
         double record_rate_hz, bool record, int draws) {
        return WithoutGil([&] { return Scenario(name, config, controller, seed, record_rate_hz, record, draws); });
      },
      nb::arg("name"), nb::arg("config") = nb::none(), nb::arg("controller") = "LQI*", nb::arg("seed") = 1,
      nb::arg("record_rate_hz") = 1000.0, nb::arg("record") = true, nb::arg("draws") = 0,
      "Runs a scenario on the simulated two-wheel bench (`velbench scenario NAME --json`).\n\n"
      "Returns (summary, series). A single run: the summary of `velbench scenario --json` and the\n"
      "recorded series at record_rate_hz as {column: numpy array} (views, no copy; record=False: none).\n"
      "delay-sweep and param-uncertainty (draws: 200 / 50 per group by default): their summary and\n"
      "one row per draw. The GIL is released while it runs.\n\n"
      "    >>> summary, series = velbench.run_scenario('torque-inversion', controller='PI', seed=2)\n"
      "    >>> summary['stable'], series['t_s'][-1]\n");
}

void BindReplays(nb::module_& m) {
  m.def(
      "run_street",
      [](const std::string& cycle, const Vehicle& vehicle, const std::string& mode, const std::string& integrator,
         double step_s, double record_rate_hz) {
        return WithoutGil([&] { return Street(cycle, vehicle, mode, integrator, step_s, record_rate_hz); });
      },
      nb::arg("cycle"), nb::arg("vehicle") = nb::none(), nb::arg("mode") = "backward", nb::arg("integrator") = "fixed",
      nb::arg("step_s") = 1e-3, nb::arg("record_rate_hz") = 10.0,
      "A drive cycle (shipped name or CSV) through the street vehicle model of ch. 2\n"
      "(`velbench replay --model street --json`): (summary with 'valid', series).\n\n"
      "    >>> s, series = velbench.run_street('wltc_class1', velbench.load_vehicle('nissan_leaf_40kwh'))\n"
      "    >>> s['consumption_wh_per_km']\n");
  m.def(
      "run_bench_replay",
      [](int level, const std::optional<std::string>& cycle, const std::optional<std::string>& maneuver,
         const std::optional<std::string>& narx, const Config& config, const Vehicle& vehicle, double record_rate_hz,
         const std::optional<std::string>& pedal_log, const std::optional<std::string>& dbc,
         const std::optional<std::string>& pedal_signal) {
        const PedalLogArgs pedal{pedal_log, dbc, pedal_signal};
        return WithoutGil(
            [&] { return BenchReplay(level, cycle, maneuver, narx, pedal, config, vehicle, record_rate_hz); });
      },
      nb::arg("level"), nb::arg("cycle") = nb::none(), nb::arg("maneuver") = nb::none(), nb::arg("narx") = nb::none(),
      nb::arg("config") = nb::none(), nb::arg("vehicle") = nb::none(), nb::arg("record_rate_hz") = 100.0,
      nb::arg("pedal_log") = nb::none(), nb::arg("dbc") = nb::none(), nb::arg("pedal_signal") = nb::none(),
      "The VEL bench follows references (`velbench replay --bench vel --json`): level 1 a maneuver\n"
      "file, level 2 a drive cycle through the street model, level 3 the same with a NARX motor\n"
      "model (narx=FILE). (summary with metrics, targets and 'valid', series).\n"
      "Level 1 can take its pedal from a vehicle CAN log (`--pedal-log`): pedal_log=candump log,\n"
      "dbc=FILE (default config/can/velbench.dbc), pedal_signal='MESSAGE.SIGNAL' (default\n"
      "'VCU_Pedal.AccelPedal'); the summary's 'pedal_log' then says what the log covered (its\n"
      "'coverage_warning' is the warning the CLI prints).\n\n"
      "    >>> s, series = velbench.run_bench_replay(2, cycle='wltc_class1')\n"
      "    >>> s['metrics']['wheel_speed_fl']['pearson']\n"
      "    >>> s, _ = velbench.run_bench_replay(1, maneuver='launch.csv', pedal_log='launch.log')\n");
  m.def(
      "run_roller",
      [](const std::string& cycle, const Vehicle& vehicle, const std::string& friction, bool compare_street,
         std::optional<double> roller_radius_m, std::optional<double> restraint_height_m, double record_rate_hz) {
        return WithoutGil([&] {
          return Roller(cycle, vehicle, friction, compare_street, roller_radius_m, restraint_height_m, record_rate_hz);
        });
      },
      nb::arg("cycle"), nb::arg("vehicle") = nb::none(), nb::arg("friction") = "lugre",
      nb::arg("compare_street") = true, nb::arg("roller_radius_m") = nb::none(),
      nb::arg("restraint_height_m") = nb::none(), nb::arg("record_rate_hz") = 10.0,
      "A drive cycle on the chassis roller dynamometer of ch. 3 (`velbench replay --bench roller\n"
      "--json`): (summary with 'valid', series).\n\n"
      "    >>> s, series = velbench.run_roller('nedc', friction='none', compare_street=False)\n"
      "    >>> s['roller']['rr_factor']\n");
  m.def(
      "narx_evaluate",
      [](const std::string& model, const std::string& data) {
        return WithoutGil([&] { return NarxEvaluate(model, data); });
      },
      nb::arg("model"), nb::arg("data"),
      "Fit (eq. 5.6), Pearson and RMSE of a NARX model's free-run and one-step predictions on a\n"
      "data CSV (`velbench narx eval --json`): (summary, {t_s, me_nm, me_free_run_nm, me_one_step_nm}).\n\n"
      "    >>> s, p = velbench.narx_evaluate('config/narx/virtual_vcu.narx', 'validation.csv')\n");
}

}  // namespace

void BindRuns(nb::module_& m) {
  BindScenario(m);
  BindReplays(m);
}

}  // namespace velbench::python
