// SPDX-License-Identifier: Apache-2.0
#pragma once
// The periodic real-time loop of the bench daemon: one dedicated thread calls a step callback on
// an absolute deadline grid (deadline k = t0 + k * period, CLOCK_MONOTONIC, clock_nanosleep with
// TIMER_ABSTIME), so the grid never drifts, whatever the callback and the wake-ups cost.
//
// Usage:
//   RtLoopOptions o;  o.period_s = 1e-4;  o.priority = 80;  o.cpu = 1;
//   RtLoop loop(o, [&](const StepInfo& s) { core.Step(inputs); return !done; });
//   loop.Start();                                 // returns once the thread is set up
//   for (const std::string& w : loop.warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
//   LoopStatistics st = loop.Stats();             // any thread, any time (a recent snapshot)
//   loop.RequestStop();  loop.Join();             // Join rethrows what the callback threw
//
// Thread set-up (in the loop thread, before the first step), each step best effort: a failure is
// a warning in warnings(), e.g. "SCHED_FIFO 80 not permitted (EPERM): running with normal
// scheduling", and the loop runs anyway (a desk machine or CI container still gets a working,
// if jittery, daemon):
//   1. CPU affinity (pthread_setaffinity_np) when cpu >= 0;
//   2. mlockall(MCL_CURRENT | MCL_FUTURE) when lock_memory: process-wide and left in place (other
//      threads' memory is locked too; munlockall is the caller's business);
//   3. a 256 KiB stack prefault, so the first deep call does not page-fault;
//   4. SCHED_FIFO `priority` (pthread_setschedparam) when priority > 0, last, so the set-up
//      work above does not run at real-time priority;
//   5. Clock::kRealTime with zero_cpu_dma_latency: /dev/cpu_dma_latency held at 0 µs (a PM QoS
//      request, released when the loop ends), as cyclictest does by default. It keeps idle CPUs
//      out of deep C-states; measured here (KVM guest, cpuidle haltpoll, 10 kHz at SCHED_FIFO
//      80) it takes the median wake-up latency from about 35 to 20-25 µs, i.e. it is most of the
//      difference between a naive loop and cyclictest. Costs power: idle CPUs poll.
//
// Overruns: a step "overruns" when it ends after the next step's deadline. kSkip then jumps to the
// first deadline still in the future on the original grid (skipped grid points are counted, the
// step index jumps with them, so t_s stays equal to elapsed time; no drift, no burst). kCatchUp
// runs up to max_catch_up late steps back to back (no sleep) before it skips like kSkip; with
// max_catch_up = 0 it is kSkip.
//
// Measurements: wake-up latency = actual wake-up - deadline, recorded for every step entered
// through a sleep (the OS and hardware part, comparable with cyclictest; catch-up steps do not
// sleep and are not recorded, their lateness is in StepInfo and counted as overruns); compute
// time = duration of the callback. Both go into LatencyHistograms owned by the loop thread; every
// `stats_interval_s` it summarises them into a LoopStatistics and publishes it through a seqlock,
// which Stats() reads without ever making the loop thread wait. After Join() the statistics and
// histograms are final.
//
// Clock::kSimulated: no sleeping; the callback is called back to back (it may itself wait for
// inputs, e.g. lockstep with a simulated CAN bus); wake-up latency is recorded as 0, there are no
// overruns; t_s = step * period_s as in real time.
//
// The loop ends when the callback returns false, RequestStop() is called (checked before every
// step, so within one period, or when the callback returns in kSimulated), max_steps is reached,
// or the callback throws (Join rethrows). The loop thread never allocates after set-up; the
// callback must not either if the timing matters.

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <latch>
#include <string>
#include <thread>
#include <vector>

#include "velbench/rt/latency_histogram.hpp"
#include "velbench/rt/seqlock.hpp"

namespace velbench::rt {

struct RtLoopOptions {
  double period_s = 1e-4;
  int priority = 0;  ///< SCHED_FIFO 1..99; 0 = normal scheduling (no change)
  int cpu = -1;      ///< pin the loop thread to this CPU; -1 = any CPU
  bool lock_memory = true;
  bool zero_cpu_dma_latency = true;  ///< kRealTime: hold /dev/cpu_dma_latency at 0 while running
  enum class Overrun { kSkip, kCatchUp } overrun = Overrun::kSkip;
  int max_catch_up = 0;  ///< kCatchUp: late steps run back to back before skipping
  enum class Clock { kRealTime, kSimulated } clock = Clock::kRealTime;
  std::int64_t max_steps = 0;     ///< > 0: the loop ends before step index max_steps (grid index)
  double stats_interval_s = 0.1;  ///< how often (loop time) Stats() is refreshed
  LatencyHistogramOptions histogram;
};

/// What the callback gets every step.
struct StepInfo {
  std::int64_t step = 0;               ///< grid index: deadline = t0 + step * period
  double t_s = 0.0;                    ///< step * period_s (simulated time since the first step)
  std::int64_t deadline_ns = 0;        ///< CLOCK_MONOTONIC deadline of this step (0 in kSimulated)
  std::int64_t wakeup_latency_ns = 0;  ///< actual start - deadline (0 in kSimulated)
  bool overrun = false;                ///< the previous step ran past this step's deadline (catch-up or after a skip)
  std::int64_t skipped = 0;            ///< grid points skipped right before this step (kSkip)
};

struct LoopStatistics {
  std::int64_t steps = 0;       ///< callbacks run
  std::int64_t overruns = 0;    ///< steps that ended after the next deadline
  std::int64_t skipped = 0;     ///< grid points without a step
  std::int64_t last_step = -1;  ///< grid index of the last step run
  LatencySummary wakeup;        ///< ns
  LatencySummary compute;       ///< ns
};

/// Keeps the calling thread, and every thread it starts from now on, off `cpu`: its affinity
/// becomes its inherited mask without `cpu` (a systemd unit's CPUAffinity= confines the I/O
/// threads; if that leaves nothing, every online CPU but `cpu`), and new threads inherit it. Call it before starting
/// the I/O threads (CAN receiver and sender, LCM publisher) of a loop pinned to `cpu` (RtLoopOptions::cpu pins the loop
/// thread itself). False when the affinity cannot be set (the caller warns: the loop still runs, with company on its
/// CPU); a machine with `cpu` as its only CPU is left as it is (true).
bool KeepOtherThreadsOffCpu(int cpu);

enum class ExitReason { kNotFinished, kCallback, kStopRequested, kMaxSteps, kException };
const char* ToString(ExitReason reason);

class RtLoop {
 public:
  using StepFunction = std::function<bool(const StepInfo&)>;

  /// Throws std::invalid_argument for period_s <= 0 or not finite, priority outside 0..99,
  /// cpu < -1, max_catch_up < 0, max_steps < 0, stats_interval_s <= 0, or an empty callback.
  RtLoop(const RtLoopOptions& options, StepFunction step);
  /// Requests a stop and joins (an exception from the callback is dropped here: call Join()).
  ~RtLoop();
  RtLoop(const RtLoop&) = delete;
  RtLoop& operator=(const RtLoop&) = delete;

  /// Starts the loop thread and returns once its set-up is done (warnings() complete). One-shot:
  /// std::logic_error on a second call. std::system_error if the thread cannot be created.
  void Start();
  /// Any thread, also a signal handler (a lock-free atomic store).
  void RequestStop() { stop_.store(true, std::memory_order_relaxed); }
  /// Waits for the loop thread; rethrows (once) an exception the callback threw. No-op if not started.
  void Join();

  bool running() const { return running_.load(std::memory_order_acquire); }
  /// A snapshot at most stats_interval_s old (final after Join). Any thread; never blocks the loop.
  LoopStatistics Stats() const { return published_.Load(); }
  /// Set-up problems of the loop thread; complete when Start() returns.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Why the loop ended; kNotFinished before.
  ExitReason exit_reason() const { return exit_reason_.load(std::memory_order_acquire); }
  /// The full histograms: read only after Join() (the loop thread writes them while running).
  const LatencyHistogram& wakeup_histogram() const { return wakeup_; }
  const LatencyHistogram& compute_histogram() const { return compute_; }
  const RtLoopOptions& options() const { return options_; }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  void ThreadMain(std::latch* set_up);
  void SetUpThread();
  ExitReason RunRealTime();
  ExitReason RunSimulated();
  void Publish();

  RtLoopOptions options_;
  StepFunction step_;
  std::int64_t period_ns_;
  std::int64_t stats_every_;  // steps between two published snapshots

  std::thread thread_;
  bool started_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::atomic<ExitReason> exit_reason_{ExitReason::kNotFinished};
  std::exception_ptr error_;
  int dma_latency_fd_ = -1;  // open while the loop runs: the PM QoS request lasts as long as the fd
  std::vector<std::string> warnings_;

  // Owned by the loop thread while it runs.
  LatencyHistogram wakeup_, compute_;
  LoopStatistics counters_;  // steps, overruns, skipped, last_step (summaries filled on publish)
  SeqLock<LoopStatistics> published_;
};

}  // namespace velbench::rt
