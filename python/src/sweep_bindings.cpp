// SPDX-License-Identifier: Apache-2.0
// velbench._velbench: the sweep functions (docs/sweeps.md; python/velbench/sweep/ runs the points
// as Dask tasks). Points cross as dicts (sweep::PointToJson), so they pickle to any worker.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>
#include <nlohmann/json.hpp>
#include <stdexcept>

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

// The calling thread's CPU time [s] (CLOCK_THREAD_CPUTIME_ID).
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The threads that simulate this process's points: at most `count` at once
// (velbench/sweep/tasks.py sizes it from VELBENCH_SWEEP_SIMULATIONS). run_sweep_point hands its C++
// run to one of them and waits with the GIL released; a run queued behind another starts the
// moment it ends, without waiting for the GIL while the finished caller turns its result into a
// row. Each simulation thread runs point after point, so it keeps its core's caches and is not
// moved between cores with the callers (Dask's task threads). Any thread may call Run.
class SimulationSlots {
 public:
  explicit SimulationSlots(int count) : count_(count), owner_pid_(getpid()) {
    if (count < 1) throw nb::value_error("SimulationSlots: count must be at least 1");
    try {
      for (int i = 0; i < count; ++i) threads_.emplace_back([this] { Serve(); });
    } catch (...) {  // no thread left running on a half-made object
      Stop();
      throw;
    }
  }
  ~SimulationSlots() { Stop(); }
  SimulationSlots(const SimulationSlots&) = delete;
  SimulationSlots& operator=(const SimulationSlots&) = delete;
  int count() const { return count_; }
  /// The most runs at once so far (a test's evidence that `count` bounds the runs).
  int peak() const {
    const std::lock_guard lock(mutex_);
    return peak_;
  }
  /// Runs `job` on a simulation thread and blocks until it has run (call without the GIL); an
  /// exception of `job` is rethrown here. Returns the seconds it waited for a thread.
  double Run(const std::function<void()>& job) {
    // a forked child has the object but not its threads: a run would wait for ever
    if (getpid() != owner_pid_)
      throw std::runtime_error("SimulationSlots: made in another process (fork); make one here");
    Job j;
    j.run = &job;
    j.queued_at = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    queue_.push_back(&j);
    queued_.notify_one();
    done_.wait(lock, [&j] { return j.done; });
    if (j.error) std::rethrow_exception(j.error);
    return j.waited_s;
  }

 private:
  struct Job {
    const std::function<void()>* run = nullptr;
    std::chrono::steady_clock::time_point queued_at{};
    double waited_s = 0.0;
    bool done = false;
    std::exception_ptr error;
  };
  // Lets the threads finish what is queued, then joins them.
  void Stop() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    queued_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  void Serve() {
    std::unique_lock lock(mutex_);
    while (true) {
      queued_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, nothing left
      Job* j = queue_.front();
      queue_.pop_front();
      j->waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - j->queued_at).count();
      peak_ = std::max(peak_, ++busy_);
      lock.unlock();
      try {
        (*j->run)();
      } catch (...) {
        j->error = std::current_exception();
      }
      lock.lock();
      --busy_;
      j->done = true;
      done_.notify_all();
    }
  }

  const int count_;
  const pid_t owner_pid_;
  mutable std::mutex mutex_;
  std::condition_variable queued_, done_;
  std::deque<Job*> queue_;
  int busy_ = 0;
  int peak_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;  // last: started once the rest is made
};

// RunSweepPoint on a simulation thread of `slots` (if any; else on this thread), with the GIL
// released; adds "cpu_s" (the running thread's CPU time in the run) and "slot_wait_s" (the time it
// waited for a simulation thread) to the result.
nlohmann::json RunInSlot(const sweep::SweepPoint& p, SimulationSlots* slots) {
  const nb::gil_scoped_release no_gil;
  nlohmann::json result;
  const std::function<void()> run = [&] {
    const double cpu_start = ThreadCpuSeconds();
    result = sweep::RunSweepPoint(p);
    result["cpu_s"] = ThreadCpuSeconds() - cpu_start;
  };
  double waited_s = 0.0;
  if (slots != nullptr) {
    waited_s = slots->Run(run);
  } else {
    run();
  }
  result["slot_wait_s"] = waited_s;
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
                              "`count` threads that simulate this process's points, one at a time each\n"
                              "(run_sweep_point(point, slots) hands its run to one and waits).\n\n"
                              "    >>> slots = SimulationSlots(1)\n"
                              "    >>> run_sweep_point(points[0], slots)['cpu_s'] > 0\n"
                              "    True\n"
                              "    >>> slots.peak\n"
                              "    1\n")
      .def(nb::init<int>(), nb::arg("count"))
      .def_prop_ro("count", &SimulationSlots::count, "the simulation threads")
      .def_prop_ro("peak", &SimulationSlots::peak, "the most runs at once so far");
  m.def(
      "run_sweep_point",
      [](const nb::dict& point, SimulationSlots* slots) {
        const sweep::SweepPoint p = sweep::PointFromJson(PointJson(point));
        return JsonToPython(RunInSlot(p, slots));
      },
      nb::arg("point"), nb::arg("slots").none() = nb::none(),
      "Runs one point (GIL released; on a thread of `slots` if given): {'metrics': {...}, 'wall_s':\n"
      "the C++ run's wall time, 'cpu_s': its thread's CPU time, 'slot_wait_s': the wait for a thread}.\n"
      "A bad value raises velbench.ConfigError at the spec's line.\n\n"
      "    >>> run_sweep_point(points[0])['metrics']['stable']\n");
}
