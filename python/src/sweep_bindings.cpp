// SPDX-License-Identifier: Apache-2.0
// velbench._velbench: the sweep functions (docs/sweeps.md; python/velbench/sweep/ runs the points
// as Dask tasks). Points cross as dicts (sweep::PointToJson), so they pickle to any worker.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <mutex>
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

// At most `count` points of this process simulate at once (velbench/sweep/tasks.py sizes it from
// VELBENCH_SWEEP_SIMULATIONS). run_sweep_point takes a slot and gives it back with the GIL released:
// a thread waiting for the slot starts its C++ run the moment the last one ends, without waiting
// for the GIL while the finished thread turns its result into a row. Any thread may use it.
class SimulationSlots {
 public:
  explicit SimulationSlots(int count) : count_(count) {
    if (count < 1) throw nb::value_error("SimulationSlots: count must be at least 1");
  }
  int count() const { return count_; }
  /// The most slots held at once so far (a test's evidence that `count` bounds the runs).
  int peak() const {
    const std::lock_guard lock(mutex_);
    return peak_;
  }
  /// Blocks until a slot is free (call without the GIL); returns the seconds it waited.
  double Acquire() {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    freed_.wait(lock, [this] { return busy_ < count_; });
    peak_ = std::max(peak_, ++busy_);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  void Release() {
    {
      const std::lock_guard lock(mutex_);
      --busy_;
    }
    freed_.notify_one();
  }

 private:
  const int count_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  int busy_ = 0;
  int peak_ = 0;
};

// The calling thread's CPU time [s] (CLOCK_THREAD_CPUTIME_ID).
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A slot held for one scope (none if `slots` is null).
class SlotHold {
 public:
  explicit SlotHold(SimulationSlots* slots) : slots_(slots), waited_s_(slots != nullptr ? slots->Acquire() : 0.0) {}
  ~SlotHold() {
    if (slots_ != nullptr) slots_->Release();
  }
  SlotHold(const SlotHold&) = delete;
  SlotHold& operator=(const SlotHold&) = delete;
  double waited_s() const { return waited_s_; }

 private:
  SimulationSlots* slots_;
  double waited_s_;
};

// RunSweepPoint in a slot (if any), with the GIL released; adds "cpu_s" (this thread's CPU time in
// the run) and "slot_wait_s" (the time it waited for the slot) to the result.
nlohmann::json RunInSlot(const sweep::SweepPoint& p, SimulationSlots* slots) {
  const nb::gil_scoped_release no_gil;
  const SlotHold slot(slots);  // given back before the GIL is taken again (reverse order)
  const double cpu_start = ThreadCpuSeconds();
  nlohmann::json result = sweep::RunSweepPoint(p);
  result["cpu_s"] = ThreadCpuSeconds() - cpu_start;
  result["slot_wait_s"] = slot.waited_s();
  return result;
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
  nb::class_<SimulationSlots>(m, "SimulationSlots",
                              "At most `count` points of this process simulate at once (run_sweep_point's slots).\n\n"
                              "    >>> slots = SimulationSlots(1)\n"
                              "    >>> run_sweep_point(points[0], slots)['cpu_s'] > 0\n"
                              "    True\n"
                              "    >>> slots.peak\n"
                              "    1\n")
      .def(nb::init<int>(), nb::arg("count"))
      .def_prop_ro("count", &SimulationSlots::count, "the slots")
      .def_prop_ro("peak", &SimulationSlots::peak, "the most held at once so far");
  m.def(
      "run_sweep_point",
      [](const nb::dict& point, SimulationSlots* slots) {
        const sweep::SweepPoint p = sweep::PointFromJson(PointJson(point));
        return JsonToPython(RunInSlot(p, slots));
      },
      nb::arg("point"), nb::arg("slots").none() = nb::none(),
      "Runs one point (GIL released; in one of `slots` if given): {'metrics': {...}, 'wall_s': the\n"
      "C++ run's wall time, 'cpu_s': its thread's CPU time, 'slot_wait_s': the wait for a slot}.\n"
      "A bad value raises velbench.ConfigError at the spec's line.\n\n"
      "    >>> run_sweep_point(points[0])['metrics']['stable']\n");
}
