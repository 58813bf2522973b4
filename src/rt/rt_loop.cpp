// SPDX-License-Identifier: Apache-2.0
#include "velbench/rt/rt_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "velbench/core/flush_denormals.hpp"
#include "velbench/core/errno_text.hpp"
#include "velbench/core/monotonic_clock.hpp"

namespace velbench::rt {
namespace {

constexpr std::size_t kPrefaultStackBytes = 256 * 1024;

// "EPERM: Operation not permitted" (strerrorname_np is glibc >= 2.32).
// Touches a stack region once, so the loop's deepest calls do not take page faults later (with
// mlockall(MCL_FUTURE) the touched pages then stay resident).
[[gnu::noinline]] void PrefaultStack() {
  unsigned char stack[kPrefaultStackBytes];
  volatile unsigned char* touch = stack;  // volatile writes: the compiler must keep them
  for (std::size_t i = 0; i < kPrefaultStackBytes; i += 4096) touch[i] = 0;
  touch[kPrefaultStackBytes - 1] = 0;
}

}  // namespace

bool KeepOtherThreadsOffCpu(int cpu) {
  // The inherited mask (e.g. a systemd unit's CPUAffinity=) without `cpu`: the I/O threads stay
  // where the host put them. Only if that leaves nothing: every online CPU but `cpu`.
  cpu_set_t others;
  CPU_ZERO(&others);
  if (sched_getaffinity(0, sizeof others, &others) == 0 && cpu < CPU_SETSIZE) CPU_CLR(cpu, &others);
  if (CPU_COUNT(&others) == 0) {
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    for (int i = 0; i < n; ++i) {
      if (i != cpu) CPU_SET(i, &others);
    }
  }
  return CPU_COUNT(&others) == 0 || sched_setaffinity(0, sizeof others, &others) == 0;
}

const char* ToString(ExitReason reason) {
  switch (reason) {
    case ExitReason::kNotFinished:
      return "not finished";
    case ExitReason::kCallback:
      return "callback";
    case ExitReason::kStopRequested:
      return "stop requested";
    case ExitReason::kMaxSteps:
      return "max steps";
    case ExitReason::kException:
      return "exception";
  }
  return "?";
}

RtLoop::RtLoop(const RtLoopOptions& options, StepFunction step)
    : options_(options), step_(std::move(step)), wakeup_(options.histogram), compute_(options.histogram) {
  if (!(options.period_s > 0.0) || !std::isfinite(options.period_s)) {
    throw std::invalid_argument("RtLoop: period_s must be > 0 and finite");
  }
  period_ns_ = std::llround(options.period_s * 1e9);
  if (period_ns_ < 1) throw std::invalid_argument("RtLoop: period_s below 1 ns");
  if (options.priority < 0 || options.priority > 99) {
    throw std::invalid_argument("RtLoop: priority must be 0 (normal scheduling) or SCHED_FIFO 1..99, got " +
                                std::to_string(options.priority));
  }
  if (options.cpu < -1 || options.cpu >= CPU_SETSIZE) {
    throw std::invalid_argument("RtLoop: cpu must be -1 (any) or 0.." + std::to_string(CPU_SETSIZE - 1));
  }
  if (options.max_catch_up < 0) throw std::invalid_argument("RtLoop: max_catch_up must be >= 0");
  if (options.max_steps < 0) throw std::invalid_argument("RtLoop: max_steps must be >= 0");
  if (!(options.stats_interval_s > 0.0)) throw std::invalid_argument("RtLoop: stats_interval_s must be > 0");
  if (!step_) throw std::invalid_argument("RtLoop: empty step callback");
  stats_every_ = std::max<std::int64_t>(1, std::llround(options.stats_interval_s / options.period_s));
}

RtLoop::~RtLoop() {
  RequestStop();
  if (thread_.joinable()) thread_.join();
}

void RtLoop::Start() {
  if (started_) throw std::logic_error("RtLoop::Start: already started (the loop is one-shot)");
  started_ = true;
  running_.store(true, std::memory_order_release);
  std::latch set_up(1);
  try {
    thread_ = std::thread([this, &set_up] { ThreadMain(&set_up); });
  } catch (...) {
    running_.store(false, std::memory_order_release);
    throw;
  }
  set_up.wait();
}

void RtLoop::Join() {
  if (thread_.joinable()) thread_.join();
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

void RtLoop::SetUpThread() {
  const pthread_t self = pthread_self();
  if (options_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options_.cpu, &set);
    if (const int err = pthread_setaffinity_np(self, sizeof(set), &set); err != 0) {
      warnings_.push_back("CPU " + std::to_string(options_.cpu) + " affinity failed (" + core::ErrnoText(err) +
                          "): running on any CPU");
    }
  }
  if (options_.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int err = errno;
    std::string text = "mlockall failed (" + core::ErrnoText(err) + ")";
    rlimit limit{};
    if ((err == ENOMEM || err == EPERM) && getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
      text += ", RLIMIT_MEMLOCK " + std::to_string(limit.rlim_cur / 1024) + " KiB (ulimit -l)";
    }
    warnings_.push_back(text + ": memory not locked, page faults possible");
  }
  PrefaultStack();
  if (options_.zero_cpu_dma_latency && options_.clock == RtLoopOptions::Clock::kRealTime) {
    const std::int32_t zero_us = 0;
    dma_latency_fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (dma_latency_fd_ < 0 || write(dma_latency_fd_, &zero_us, sizeof(zero_us)) != sizeof(zero_us)) {
      const int err = errno;
      if (dma_latency_fd_ >= 0) close(dma_latency_fd_);
      dma_latency_fd_ = -1;
      warnings_.push_back("cannot hold /dev/cpu_dma_latency at 0 (" + core::ErrnoText(err) +
                          "): CPU idle states may add wake-up latency");
    }
  }
  if (options_.priority > 0) {
    sched_param param{};
    param.sched_priority = options_.priority;
    if (const int err = pthread_setschedparam(self, SCHED_FIFO, &param); err != 0) {
      const std::string prio = "SCHED_FIFO " + std::to_string(options_.priority);
      warnings_.push_back(err == EPERM
                              ? prio + " not permitted (EPERM): running with normal scheduling"
                              : prio + " failed (" + core::ErrnoText(err) + "): running with normal scheduling");
    }
  }
}

void RtLoop::ThreadMain(std::latch* set_up) {
  const core::ScopedFlushDenormals flush_denormals;  // subnormal assists are latency (~100 cycles each)
  try {
    SetUpThread();
  } catch (...) {  // only std::bad_alloc from the warning strings; the loop still runs
  }
  set_up->count_down();  // `set_up` lives on Start()'s stack: do not touch it after this
  ExitReason reason = ExitReason::kException;
  try {
    reason = options_.clock == RtLoopOptions::Clock::kSimulated ? RunSimulated() : RunRealTime();
  } catch (...) {
    error_ = std::current_exception();
  }
  if (dma_latency_fd_ >= 0) {
    close(dma_latency_fd_);  // releases the PM QoS request
    dma_latency_fd_ = -1;
  }
  Publish();
  exit_reason_.store(reason, std::memory_order_release);
  running_.store(false, std::memory_order_release);
}

void RtLoop::Publish() {
  LoopStatistics s = counters_;
  s.wakeup = wakeup_.Summarize();
  s.compute = compute_.Summarize();
  published_.Store(s);
}

ExitReason RtLoop::RunSimulated() {
  std::int64_t until_publish = stats_every_;
  for (std::int64_t k = 0;; ++k) {
    if (stop_.load(std::memory_order_relaxed)) return ExitReason::kStopRequested;
    if (options_.max_steps > 0 && k >= options_.max_steps) return ExitReason::kMaxSteps;
    StepInfo info;
    info.step = k;
    info.t_s = static_cast<double>(k) * options_.period_s;
    const std::int64_t start = core::MonotonicNanos();
    const bool go_on = step_(info);
    compute_.Record(core::MonotonicNanos() - start);
    wakeup_.Record(0);
    ++counters_.steps;
    counters_.last_step = k;
    if (--until_publish == 0) {
      Publish();
      until_publish = stats_every_;
    }
    if (!go_on) return ExitReason::kCallback;
  }
}

ExitReason RtLoop::RunRealTime() {
  const std::int64_t period = period_ns_;
  // First deadline one period after set-up: step 0 is an ordinary timed step.
  const std::int64_t t0 = core::MonotonicNanos() + period;
  std::int64_t k = 0;
  bool late = false;  // entering step k without sleeping (catch-up)
  bool overrun = false;
  std::int64_t skipped = 0, catch_ups = 0;
  std::int64_t until_publish = stats_every_;
  for (;;) {
    if (stop_.load(std::memory_order_relaxed)) return ExitReason::kStopRequested;
    if (options_.max_steps > 0 && k >= options_.max_steps) return ExitReason::kMaxSteps;
    const std::int64_t deadline = t0 + k * period;
    if (!late) core::SleepUntilNanos(deadline);
    const std::int64_t start = core::MonotonicNanos();
    if (!late) wakeup_.Record(start - deadline);

    StepInfo info;
    info.step = k;
    info.t_s = static_cast<double>(k) * options_.period_s;
    info.deadline_ns = deadline;
    info.wakeup_latency_ns = start - deadline;
    info.overrun = overrun;
    info.skipped = skipped;
    const bool go_on = step_(info);
    const std::int64_t end = core::MonotonicNanos();
    compute_.Record(end - start);
    ++counters_.steps;
    counters_.last_step = k;

    // Where the next step goes: the next grid point, or (overrun) a catch-up step right away, or
    // the first grid point still in the future.
    skipped = 0;
    overrun = end > deadline + period;
    if (!overrun) {
      ++k;
      late = false;
      catch_ups = 0;
    } else {
      ++counters_.overruns;
      if (options_.overrun == RtLoopOptions::Overrun::kCatchUp && catch_ups < options_.max_catch_up) {
        ++k;
        late = true;
        ++catch_ups;
      } else {
        std::int64_t next = (end - t0) / period + 1;  // first index with deadline > end
        // Grid points past the run's last step are not skipped steps (a late last step counted
        // them: 5 steps + 2 "skipped" in a 5-step run under load).
        if (options_.max_steps > 0) next = std::min(next, options_.max_steps);
        skipped = next - (k + 1);
        counters_.skipped += skipped;
        k = next;
        late = false;
        catch_ups = 0;
      }
    }
    // Publishing costs a histogram scan up to the max latency's bin (microseconds): it eats into
    // the slack before the next deadline, not into the measured compute time.
    if (--until_publish == 0) {
      Publish();
      until_publish = stats_every_;
    }
    if (!go_on) return ExitReason::kCallback;
  }
}

}  // namespace velbench::rt
