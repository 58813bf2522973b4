// SPDX-License-Identifier: Apache-2.0
// The bench daemon's real-time machinery (issue 6): latency histogram, RtLoop (simulated and
// real clock, overrun policies, set-up warnings, statistics from another thread) and the LCM
// publisher (10,000 messages through the queue to a real udpm subscriber, bad URLs, no allocation
// in Post). Real-clock tests assert the deadline grid exactly (integer arithmetic) and counts
// with margins, never tight wall-clock timings: CI machines are loaded.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>
#include <velbench/bench_state_t.hpp>
#include <velbench/bench_status_t.hpp>
#include <velbench/loop_stats_t.hpp>
#include <velbench/run_summary_t.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "velbench/rt/latency_histogram.hpp"
#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/rt/rt_loop.hpp"

// Counting operator new, per thread (tests/unit/counting_new.hpp): Post() and the loop thread
// must not allocate, while other threads (the publisher's) may.
#include "counting_new.hpp"

using velbench::telemetry::BenchState;
using velbench::telemetry::BenchStatus;
using velbench::telemetry::CanInputs;
using velbench::telemetry::ControllerStatus;
using velbench::telemetry::EnergyState;
using velbench::telemetry::FixedText;
using velbench::telemetry::RunSummary;

namespace velbench::rt {
namespace {

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

void SpinFor(std::int64_t ns) {
  const std::int64_t end = MonotonicNs() + ns;
  while (MonotonicNs() < end) {
  }
}

// ---- LatencyHistogram -------------------------------------------------------------------------

// The reference: the ceil(q*n)-th smallest value (1-based), the order statistic the histogram
// bounds from above by at most one bin.
std::int64_t ReferencePercentile(std::vector<std::int64_t> sorted, int per_mille) {
  const auto n = static_cast<std::int64_t>(sorted.size());
  const std::int64_t rank = std::max<std::int64_t>(1, (per_mille * n + 999) / 1000);
  return sorted[static_cast<std::size_t>(rank - 1)];
}

TEST(LatencyHistogram, PercentilesMatchSortedReferenceWithinOneBin) {
  std::mt19937_64 rng(42);
  std::lognormal_distribution<double> dist(std::log(20'000.0), 0.6);  // ~20 µs typical, long tail
  for (int n : {1, 7, 100, 1000, 12345}) {
    LatencyHistogram h;
    std::vector<std::int64_t> values;
    for (int i = 0; i < n; ++i) {
      const auto v = static_cast<std::int64_t>(dist(rng));
      values.push_back(v);
      h.Record(v);
    }
    std::sort(values.begin(), values.end());
    const LatencySummary s = h.Summarize();
    for (int pm : {500, 990, 999}) {
      const std::int64_t ref = ReferencePercentile(values, pm);
      const std::int64_t got = h.Percentile(pm / 1000.0);
      EXPECT_GE(got, ref) << "n=" << n << " q=" << pm;
      EXPECT_LT(got - ref, h.bin_ns()) << "n=" << n << " q=" << pm;
      const std::int64_t from_summary = pm == 500 ? s.p50_ns : (pm == 990 ? s.p99_ns : s.p999_ns);
      EXPECT_EQ(from_summary, got) << "n=" << n << " q=" << pm;
    }
    EXPECT_EQ(h.count(), n);
    EXPECT_EQ(h.max(), values.back());
    EXPECT_EQ(h.min(), values.front());
    EXPECT_EQ(s.max_ns, values.back());
    double sum = 0.0;
    for (auto v : values) sum += static_cast<double>(v);
    EXPECT_NEAR(h.mean(), sum / n, 1e-6 * sum / n);
    EXPECT_EQ(h.Percentile(1.0), values.back());
  }
}

TEST(LatencyHistogram, OverflowKeepsExactMaxAndCount) {
  LatencyHistogram h({.bin_ns = 1000, .bins = 100});  // 100 µs range
  for (int i = 0; i < 98; ++i) h.Record(5'000);
  h.Record(250'000);
  h.Record(3'000'000);
  EXPECT_EQ(h.count(), 100);
  EXPECT_EQ(h.overflow(), 2);
  EXPECT_EQ(h.max(), 3'000'000);
  EXPECT_EQ(h.Percentile(0.5), 6'000);       // upper edge of the 5 µs bin
  EXPECT_EQ(h.Percentile(0.99), 3'000'000);  // rank 99 is an overflow: all we know is the max
  EXPECT_EQ(h.Summarize().overflow, 2);
  h.Record(-5);  // counts as 0
  EXPECT_EQ(h.min(), 0);
}

TEST(LatencyHistogram, EmptyIsZero) {
  const LatencyHistogram h;
  EXPECT_EQ(h.Percentile(0.99), 0);
  const LatencySummary s = h.Summarize();
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.p99_ns, 0);
  EXPECT_EQ(s.max_ns, 0);
  EXPECT_EQ(h.mean(), 0.0);
}

TEST(LatencyHistogram, MergeEqualsRecordingEverythingInOne) {
  LatencyHistogram a, b, all;
  for (int i = 0; i < 500; ++i) {
    a.Record(i * 37);
    all.Record(i * 37);
    b.Record(100'000 + i * 11);
    all.Record(100'000 + i * 11);
  }
  b.Record(20'000'000);
  all.Record(20'000'000);
  a.Merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_EQ(a.max(), all.max());
  EXPECT_EQ(a.min(), all.min());
  EXPECT_EQ(a.overflow(), all.overflow());
  EXPECT_DOUBLE_EQ(a.mean(), all.mean());
  for (double q : {0.1, 0.5, 0.9, 0.99, 0.999}) EXPECT_EQ(a.Percentile(q), all.Percentile(q)) << q;
  LatencyHistogram other_geometry({.bin_ns = 500, .bins = 10});
  EXPECT_THROW(a.Merge(other_geometry), std::invalid_argument);
  a.Reset();
  EXPECT_EQ(a.count(), 0);
  EXPECT_EQ(a.max(), 0);
  EXPECT_EQ(a.Percentile(0.5), 0);
  EXPECT_THROW(LatencyHistogram({.bin_ns = 0, .bins = 10}), std::invalid_argument);
}

TEST(LatencyHistogram, RecordAndResetDoNotAllocate) {
  LatencyHistogram h;
  const long long before = velbench::testing::ThreadAllocations();
  for (int i = 0; i < 100000; ++i) h.Record(i * 131);
  (void)h.Summarize();
  h.Reset();
  EXPECT_EQ(velbench::testing::ThreadAllocations(), before);
}

// ---- RtLoop: simulated clock ------------------------------------------------------------------

RtLoopOptions Simulated(std::int64_t steps) {
  RtLoopOptions o;
  o.clock = RtLoopOptions::Clock::kSimulated;
  o.lock_memory = false;
  o.period_s = 1e-4;
  o.max_steps = steps;
  return o;
}

TEST(RtLoop, SimulatedClockRunsExactlyNStepsInOrder) {
  constexpr std::int64_t kSteps = 5000;
  std::vector<StepInfo> seen;
  seen.reserve(kSteps + 1);
  RtLoop loop(Simulated(kSteps), [&](const StepInfo& s) {
    seen.push_back(s);
    return true;
  });
  loop.Start();
  loop.Join();
  EXPECT_EQ(loop.exit_reason(), ExitReason::kMaxSteps);
  ASSERT_EQ(static_cast<std::int64_t>(seen.size()), kSteps);
  for (std::int64_t k = 0; k < kSteps; ++k) {
    const StepInfo& s = seen[static_cast<std::size_t>(k)];
    ASSERT_EQ(s.step, k);
    EXPECT_DOUBLE_EQ(s.t_s, static_cast<double>(k) * 1e-4);
    EXPECT_EQ(s.wakeup_latency_ns, 0);
    EXPECT_FALSE(s.overrun);
  }
  const LoopStatistics st = loop.Stats();
  EXPECT_EQ(st.steps, kSteps);
  EXPECT_EQ(st.last_step, kSteps - 1);
  EXPECT_EQ(st.overruns, 0);
  EXPECT_EQ(st.wakeup.max_ns, 0);
  EXPECT_EQ(st.compute.count, kSteps);
  EXPECT_EQ(loop.compute_histogram().count(), kSteps);
}

TEST(RtLoop, CallbackReturningFalseEndsTheLoopAfterThatStep) {
  std::int64_t calls = 0;
  RtLoop loop(Simulated(0), [&](const StepInfo& s) {
    ++calls;
    return s.step < 41;
  });
  loop.Start();
  loop.Join();
  EXPECT_EQ(calls, 42);
  EXPECT_EQ(loop.exit_reason(), ExitReason::kCallback);
  EXPECT_EQ(loop.Stats().steps, 42);
}

TEST(RtLoop, RequestStopFromAnotherThreadAndStatsWhileRunning) {
  std::atomic<std::int64_t> calls{0};
  RtLoopOptions o = Simulated(0);
  o.stats_interval_s = 1e-2;  // every 100 steps
  RtLoop loop(o, [&](const StepInfo&) {
    calls.fetch_add(1, std::memory_order_relaxed);
    return true;
  });
  loop.Start();
  EXPECT_TRUE(loop.running());
  std::int64_t last = 0;
  while (calls.load() < 200000) {
    const LoopStatistics s = loop.Stats();  // seqlock read while the loop writes
    EXPECT_GE(s.steps, last);
    EXPECT_EQ(s.compute.count, s.steps);
    last = s.steps;
    std::this_thread::yield();
  }
  loop.RequestStop();
  loop.Join();
  EXPECT_FALSE(loop.running());
  EXPECT_EQ(loop.exit_reason(), ExitReason::kStopRequested);
  EXPECT_EQ(loop.Stats().steps, calls.load());
}

TEST(RtLoop, ExceptionInCallbackIsRethrownByJoin) {
  RtLoop loop(Simulated(0), [](const StepInfo& s) -> bool {
    if (s.step == 3) throw std::runtime_error("plant diverged");
    return true;
  });
  loop.Start();
  try {
    loop.Join();
    FAIL() << "Join did not rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "plant diverged");
  }
  EXPECT_EQ(loop.exit_reason(), ExitReason::kException);
  EXPECT_EQ(loop.Stats().steps, 3);
}

TEST(RtLoop, InvalidOptionsAndDoubleStart) {
  auto ok = [](const StepInfo&) { return false; };
  RtLoopOptions o;
  o.period_s = 0.0;
  EXPECT_THROW(RtLoop(o, ok), std::invalid_argument);
  o = {};
  o.priority = 100;
  EXPECT_THROW(RtLoop(o, ok), std::invalid_argument);
  o = {};
  o.cpu = -2;
  EXPECT_THROW(RtLoop(o, ok), std::invalid_argument);
  EXPECT_THROW(RtLoop(RtLoopOptions{}, nullptr), std::invalid_argument);
  RtLoop loop(Simulated(1), ok);
  loop.Start();
  EXPECT_THROW(loop.Start(), std::logic_error);
  loop.Join();
}

TEST(RtLoop, LoopThreadDoesNotAllocateAfterSetUp) {
  // ThreadAllocations() is per thread: read inside the callback, it counts the loop thread only
  // (step bookkeeping, histogram recording and the periodic statistics publication).
  long long at_first = -1, at_last = -1;
  RtLoopOptions o = Simulated(20000);
  o.stats_interval_s = 1e-3;  // publish every 10 steps
  RtLoop loop(o, [&](const StepInfo& s) {
    if (s.step == 0) at_first = velbench::testing::ThreadAllocations();
    at_last = velbench::testing::ThreadAllocations();
    return true;
  });
  loop.Start();
  loop.Join();
  EXPECT_GE(at_first, 0);
  EXPECT_EQ(at_last, at_first);
}

// ---- RtLoop: real clock -----------------------------------------------------------------------

struct Seen {
  std::int64_t step, deadline_ns, start_ns, latency_ns, skipped;  // start_ns: read in the callback
  bool overrun;
};

// Real-clock options for tests: a low SCHED_FIFO priority when permitted makes the counts
// reliable on a loaded machine; without the privilege the loop runs anyway (and warns).
RtLoopOptions RealTime(double period_s, std::int64_t steps) {
  RtLoopOptions o;
  o.period_s = period_s;
  o.max_steps = steps;
  o.priority = 10;
  o.lock_memory = false;
  return o;
}

TEST(RtLoop, RealClockOneKilohertzKeepsTheGrid) {
  constexpr std::int64_t kSteps = 200;
  std::vector<Seen> seen;
  seen.reserve(kSteps + 10);
  RtLoop loop(RealTime(1e-3, kSteps), [&](const StepInfo& s) {
    seen.push_back({s.step, s.deadline_ns, MonotonicNs(), s.wakeup_latency_ns, s.skipped, s.overrun});
    return true;
  });
  const std::int64_t t_start = MonotonicNs();
  loop.Start();
  loop.Join();
  const double elapsed_s = static_cast<double>(MonotonicNs() - t_start) * 1e-9;
  for (const auto& w : loop.warnings()) std::printf("warning: %s\n", w.c_str());
  const LoopStatistics st = loop.Stats();
  std::printf("1 kHz, 0.2 s: %lld steps, %lld skipped, elapsed %.4f s, wake-up p99 %.1f us max %.1f us\n",
              static_cast<long long>(st.steps), static_cast<long long>(st.skipped), elapsed_s,
              static_cast<double>(st.wakeup.p99_ns) * 1e-3, static_cast<double>(st.wakeup.max_ns) * 1e-3);
  EXPECT_EQ(loop.exit_reason(), ExitReason::kMaxSteps);
  // Every grid point either ran or was skipped (how many are skipped is jitter: the benchmark's
  // business, not a test's).
  EXPECT_GE(st.steps + st.skipped, kSteps);
  EXPECT_LE(st.steps, kSteps);
  ASSERT_FALSE(seen.empty());
  // No drift: each deadline is exactly t0 + k * period (integer ns), however late a wake-up was.
  const std::int64_t t0 = seen.front().deadline_ns - seen.front().step * loop.period_ns();
  for (const Seen& s : seen) {
    ASSERT_EQ(s.deadline_ns, t0 + s.step * loop.period_ns()) << "step " << s.step;
    EXPECT_GE(s.latency_ns, 0);
    EXPECT_GE(s.start_ns, s.deadline_ns) << "step " << s.step << " started before its deadline";
  }
  // Step count versus elapsed time: 200 periods (plus the first period and thread start-up).
  EXPECT_GE(elapsed_s, 0.2);
  EXPECT_LE(seen.back().step, kSteps - 1);
}

TEST(RtLoop, SkipAfterStallCountsOverrunAndStaysOnGridWithoutBurst) {
  constexpr std::int64_t kSteps = 150, kStall = 50;
  std::vector<Seen> seen;
  seen.reserve(kSteps + 10);
  std::int64_t stall_end_ns = 0;
  RtLoopOptions o = RealTime(1e-3, kSteps);
  o.overrun = RtLoopOptions::Overrun::kSkip;
  RtLoop loop(o, [&](const StepInfo& s) {
    seen.push_back({s.step, s.deadline_ns, MonotonicNs(), s.wakeup_latency_ns, s.skipped, s.overrun});
    if (s.step == kStall) {
      SpinFor(5'000'000);  // 5 ms: the deadlines of steps 51..55 pass
      stall_end_ns = MonotonicNs();
    }
    return true;
  });
  loop.Start();
  loop.Join();
  const LoopStatistics st = loop.Stats();
  EXPECT_GE(st.overruns, 1);
  EXPECT_GE(st.skipped, 5);
  const std::int64_t period = loop.period_ns();
  const std::int64_t t0 = seen.front().deadline_ns - seen.front().step * period;
  auto after = std::find_if(seen.begin(), seen.end(), [](const Seen& s) { return s.step > kStall; });
  ASSERT_NE(after, seen.end());
  // The first step after the stall is the first grid point after its end, flagged as overrun,
  // and knows how many grid points it skipped.
  EXPECT_TRUE(after->overrun);
  EXPECT_GE(after->step, kStall + 6);
  EXPECT_EQ(after->skipped, after->step - (kStall + 1));
  EXPECT_GT(after->deadline_ns, stall_end_ns);
  EXPECT_LE(after->deadline_ns - stall_end_ns, period);
  // On the grid, no catch-up: every later step starts at or after its own deadline, one step per
  // grid point, so n steps after the stall take at least n - 1 periods (no burst).
  std::int64_t previous = after->step - 1;
  for (auto it = after; it != seen.end(); ++it) {
    ASSERT_EQ(it->deadline_ns, t0 + it->step * period);
    ASSERT_GT(it->step, previous);
    ASSERT_GE(it->start_ns, it->deadline_ns);
    previous = it->step;
  }
  const auto n_after = static_cast<std::int64_t>(seen.end() - after);
  EXPECT_GE(seen.back().start_ns - after->start_ns, (n_after - 1) * period - period / 2);
}

TEST(RtLoop, CatchUpRunsLateStepsBackToBackThenSkips) {
  constexpr std::int64_t kSteps = 120, kStall = 40;
  std::vector<Seen> seen;
  seen.reserve(kSteps + 10);
  RtLoopOptions o = RealTime(1e-3, kSteps);
  o.overrun = RtLoopOptions::Overrun::kCatchUp;
  o.max_catch_up = 3;
  RtLoop loop(o, [&](const StepInfo& s) {
    seen.push_back({s.step, s.deadline_ns, MonotonicNs(), s.wakeup_latency_ns, s.skipped, s.overrun});
    if (s.step == kStall) SpinFor(5'000'000);
    return true;
  });
  loop.Start();
  loop.Join();
  auto stall = std::find_if(seen.begin(), seen.end(), [](const Seen& s) { return s.step == kStall; });
  ASSERT_NE(stall, seen.end());
  ASSERT_GE(seen.end() - stall, 5);
  for (int i = 1; i <= 3; ++i) {  // steps 41, 42, 43 right away, each still late
    EXPECT_EQ(stall[i].step, kStall + i);
    EXPECT_TRUE(stall[i].overrun);
    EXPECT_EQ(stall[i].skipped, 0);
    EXPECT_GE(stall[i].latency_ns, 5'000'000 - i * 1'000'000);
  }
  // Then the catch-up budget is spent: skip to the next future grid point (44 and 45 skipped).
  EXPECT_GE(stall[4].step, kStall + 5);
  EXPECT_EQ(stall[4].skipped, stall[4].step - (kStall + 4));
  const LoopStatistics st = loop.Stats();
  EXPECT_GE(st.overruns, 4);
  EXPECT_GE(st.skipped, 2);
  // Catch-up steps do not sleep, so they are not in the wake-up histogram.
  EXPECT_LE(loop.wakeup_histogram().count(), st.steps - 3);
}

TEST(RtLoop, RealTimeSetUpRunsWithOrWithoutPrivileges) {
  RtLoopOptions o = RealTime(1e-3, 20);
  o.priority = 80;
  o.cpu = 0;
  o.lock_memory = true;
  RtLoop loop(o, [](const StepInfo&) { return true; });
  loop.Start();
  loop.Join();
  // Root / CAP_SYS_NICE + CAP_IPC_LOCK: no warnings; otherwise e.g. "SCHED_FIFO 80 not
  // permitted (EPERM): running with normal scheduling". Either way the loop ran.
  for (const auto& w : loop.warnings()) {
    std::printf("warning: %s\n", w.c_str());
    EXPECT_FALSE(w.empty());
  }
  EXPECT_EQ(loop.exit_reason(), ExitReason::kMaxSteps);
  EXPECT_GE(loop.Stats().steps, 15);
}

TEST(RtLoop, UnavailableCpuIsAWarningNotAnError) {
  RtLoopOptions o = RealTime(1e-3, 5);
  o.priority = 0;
  o.zero_cpu_dma_latency = false;  // needs root: would be a second warning otherwise
  o.cpu = CPU_SETSIZE - 1;         // no machine here has 1024 CPUs
  RtLoop loop(o, [](const StepInfo&) { return true; });
  loop.Start();
  loop.Join();
  ASSERT_EQ(loop.warnings().size(), 1u);
  EXPECT_NE(loop.warnings()[0].find("CPU 1023 affinity failed (EINVAL"), std::string::npos) << loop.warnings()[0];
  // Real clock on a loaded machine: a late wake-up may skip a grid point; every point is either
  // stepped or counted as skipped.
  EXPECT_EQ(loop.Stats().steps + loop.Stats().skipped, 5);
}

// ---- LcmPublisher -----------------------------------------------------------------------------

// Per process: concurrent test runs (release and asan presets, ctest -j) must not hear each other.
int UniquePort(int offset) { return 20000 + static_cast<int>(::getpid() % 20000) * 2 + offset % 2; }
std::string UniqueUrl(int offset) { return "udpm://239.255.76.67:" + std::to_string(UniquePort(offset)) + "?ttl=0"; }

std::string TempLog(const std::string& tag) {
  return (std::filesystem::temp_directory_path() /
          ("velbench_rt_" + tag + "_" + std::to_string(::getpid()) + ".lcmlog"))
      .string();
}

// Counts bench_state_t messages and checks seq and step. A C-API subscription: UBSan (GCC 12)
// reports a bogus misaligned/null `this` inside LCM 1.3.1's C++ member-function subscription
// trampoline (lcm-cpp-impl.hpp cb_func), which would abort the asan preset.
class StateCounter {
 public:
  static void OnMessage(const lcm_recv_buf_t* rbuf, const char*, void* self) {
    static_cast<StateCounter*>(self)->On(rbuf);
  }
  long long received() const {
    std::lock_guard lock(mutex_);
    return received_;
  }
  long long out_of_order() const {
    std::lock_guard lock(mutex_);
    return out_of_order_;
  }

 private:
  void On(const lcm_recv_buf_t* rbuf) {
    velbench::bench_state_t m;
    const int size = static_cast<int>(rbuf->data_size);
    std::lock_guard lock(mutex_);
    if (m.decode(rbuf->data, 0, size) != size) {
      ++out_of_order_;
      return;
    }
    if (m.seq != next_seq_ || m.step != next_seq_) ++out_of_order_;
    next_seq_ = m.seq + 1;
    ++received_;
  }

  mutable std::mutex mutex_;
  long long received_ = 0, out_of_order_ = 0;
  std::int64_t next_seq_ = 0;
};

TEST(LcmPublisher, TenThousandMessagesArriveWithConsecutiveSeq) {
  constexpr int kMessages = 10000;
  const std::string url = UniqueUrl(0);
  const std::string prefix = "RTTEST" + std::to_string(::getpid()) + "_";
  const std::string log_path = TempLog("publisher");
  // The subscriber asks for a large kernel receive buffer, but the kernel caps it at
  // net.core.rmem_max (212992 bytes by default: some 100 datagrams on loopback). UDP multicast
  // drops what overflows that buffer while the receiver thread is descheduled (a CI run lost
  // 1737 of an unpaced 10,000 burst), so the test keeps at most kInFlight messages ahead of the
  // receiver: it checks the publisher's seq and completeness, not the kernel's buffer size.
  constexpr long long kInFlight = 50;
  lcm_t* sub = lcm_create((url + "&recv_buf_size=4194304").c_str());
  ASSERT_NE(sub, nullptr);
  StateCounter counter;
  // LCM queues at most 30 received messages per subscription by default and silently drops the
  // rest when the handling thread lags: a 10,000-message burst needs no limit.
  lcm_subscription_t* subscription =
      lcm_subscribe(sub, (prefix + "VELBENCH_STATE").c_str(), &StateCounter::OnMessage, &counter);
  ASSERT_NE(subscription, nullptr);
  lcm_subscription_set_queue_capacity(subscription, 0);
  std::atomic<bool> done{false};
  std::thread receiver([&] {
    while (!done.load()) lcm_handle_timeout(sub, 50);
  });

  LcmPublisherOptions o;
  o.url = url;
  o.channel_prefix = prefix;
  o.log_path = log_path;
  LcmPublisher pub(o);
  EXPECT_EQ(pub.channel(Channel::kState), prefix + "VELBENCH_STATE");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (int i = 0; i < kMessages; ++i) {
    while (i - counter.received() >= kInFlight && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    BenchState s;
    s.utime = 100 * i;
    s.step = i;
    s.omega_hub_rad_s = {0.5 * i, -0.5 * i};
    ASSERT_TRUE(pub.Post(s)) << "queue full at " << i;
  }
  BenchStatus status;
  status.state = velbench::bench_status_t::FINISHED;
  status.message.Set("finished");
  ASSERT_TRUE(pub.Post(status));

  while (counter.received() < kMessages && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pub.Stop();
  done = true;
  receiver.join();
  lcm_destroy(sub);

  const LcmPublisherStats st = pub.Stats();
  EXPECT_EQ(st.channels[static_cast<std::size_t>(Channel::kState)].published, kMessages);
  EXPECT_EQ(st.channels[static_cast<std::size_t>(Channel::kStatus)].published, 1);
  EXPECT_EQ(st.dropped, 0);
  EXPECT_EQ(st.errors, 0) << st.last_error;
  EXPECT_EQ(counter.received(), kMessages);
  EXPECT_EQ(counter.out_of_order(), 0);

  // The log has every message, with the same seq per channel.
  EXPECT_EQ(st.log_events, kMessages + 1);
  EXPECT_TRUE(st.log_error.empty()) << st.log_error;
  lcm::LogFile log(log_path, "r");
  ASSERT_TRUE(log.good());
  std::int64_t next = 0;
  int events = 0;
  bool saw_status = false;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    ++events;
    if (ev->channel == prefix + "VELBENCH_STATE") {
      velbench::bench_state_t m;
      ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
      EXPECT_EQ(m.seq, next);
      EXPECT_EQ(ev->timestamp, 100 * next);
      ++next;
    } else {
      velbench::bench_status_t m;
      ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
      EXPECT_EQ(m.seq, 0);
      EXPECT_EQ(m.message, "finished");
      saw_status = true;
    }
  }
  EXPECT_EQ(events, kMessages + 1);
  EXPECT_TRUE(saw_status);
  std::filesystem::remove(log_path);
}

TEST(LcmPublisher, EveryMessageTypeConvertsAndSeqIsPerChannel) {
  const std::string url = UniqueUrl(1);
  const std::string log_path = TempLog("types");
  {
    LcmPublisherOptions o;
    o.url = url;
    o.log_path = log_path;
    LcmPublisher pub(o);
    LoopStatistics ls;
    ls.steps = 1000;
    ls.overruns = 2;
    ls.wakeup.p99_ns = 12'000;
    ls.compute.max_ns = 31'500;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(pub.Post(MakeLoopStats(1000 * i, ls, 7)));
      ASSERT_TRUE(pub.Post(EnergyState{.utime = 1000 * i, .soc = 0.5}));
    }
    RunSummary r;
    r.exit_reason.Set("safety trip: overspeed");
    r.latency = ToLatencies(ls);
    r.speed_rmse_rad_s = {0.25, 0.5};
    ASSERT_TRUE(pub.Post(r));
    ControllerStatus c;
    c.trip_reason.Set(std::string(100, 'x'));  // truncated to 63
    c.saturated = {true, false};
    ASSERT_TRUE(pub.Post(c));
    ASSERT_TRUE(pub.Post(CanInputs{.utime = 5, .accel_pedal_pct = 12.5}));
    pub.Stop();
    EXPECT_FALSE(pub.Post(BenchState{}));  // after Stop: dropped and counted
    EXPECT_EQ(pub.Stats().dropped, 1);
    EXPECT_EQ(pub.Stats().published, 9);
  }
  lcm::LogFile log(log_path, "r");
  ASSERT_TRUE(log.good());
  std::int64_t loop_seq = 0;
  int events = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    ++events;
    if (ev->channel == "VELBENCH_LOOP_STATS") {
      velbench::loop_stats_t m;
      ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
      EXPECT_EQ(m.seq, loop_seq++);
      EXPECT_EQ(m.steps, 1000);
      EXPECT_DOUBLE_EQ(m.wakeup_p99_us, 12.0);
      EXPECT_DOUBLE_EQ(m.compute_max_us, 31.5);
      EXPECT_EQ(m.lcm_dropped, 7);
    } else if (ev->channel == "VELBENCH_SUMMARY") {
      velbench::run_summary_t m;
      ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
      EXPECT_EQ(m.seq, 0);
      EXPECT_EQ(m.exit_reason, "safety trip: overspeed");
      EXPECT_DOUBLE_EQ(m.speed_rmse_rad_s[1], 0.5);
      EXPECT_DOUBLE_EQ(m.wakeup_p99_us, 12.0);
    }
  }
  EXPECT_EQ(events, 9);
  EXPECT_EQ(loop_seq, 3);
  std::filesystem::remove(log_path);
  FixedText t;
  t.Set(std::string(100, 'y'));
  EXPECT_EQ(t.view().size(), 63u);
}

void ExpectOpenError(const std::string& url, const std::string& fragment) {
  try {
    LcmPublisherOptions o;
    o.url = url;
    LcmPublisher pub(o);
    FAIL() << url << ": no error";
  } catch (const std::invalid_argument& e) {  // the user's URL: bad input (exit 2)
    const std::string what = e.what();
    EXPECT_NE(what.find("LCM: cannot open '" + url + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(LcmPublisher, BadUrlsGiveAClearError) {
  ExpectOpenError("bogus://x", "unknown provider 'bogus'");
  ExpectOpenError("udpm://239.255.76.67:99999?ttl=0", "bad port '99999'");
  ExpectOpenError("udpm://239.255.76.67:0", "bad port '0'");
  ExpectOpenError("udpm://239.255.76.67:http", "bad port 'http'");
  ExpectOpenError("udpm://1.2.3.4:7667", "not a multicast address");
  ExpectOpenError("udpm://nonsense:7667", "not an IPv4 address");
  ExpectOpenError("udpm://239.255.76.67:7667?ttl=abc", "bad ttl 'abc'");
  ExpectOpenError("udpm://239.255.76.67:7667?tll=1", "unknown udpm option 'tll'");
  ExpectOpenError("239.255.76.67:7667", "provider://");
  ExpectOpenError("file:///nonexistent/dir/x.lcmlog?mode=w", "lcm_create failed");
}

TEST(LcmPublisher, PostDoesNotAllocate) {
  LcmPublisherOptions o;
  o.url = UniqueUrl(0);
  o.channel_prefix = "RTALLOC" + std::to_string(::getpid()) + "_";
  LcmPublisher pub(o);
  BenchState s;
  BenchStatus status;
  status.message.Set("a message longer than the small-string buffer of std::string");
  RunSummary summary;
  summary.exit_reason.Set("finished");
  const long long before = velbench::testing::ThreadAllocations();
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    s.step = i;
    accepted += pub.Post(s);
    accepted += pub.Post(status);
    accepted += pub.Post(summary);
    accepted += pub.Post(MakeLoopStats(i, LoopStatistics{}, pub.dropped()));
    status.message.Set("step");
  }
  const long long allocations = velbench::testing::ThreadAllocations() - before;
  EXPECT_EQ(allocations, 0);
  pub.Stop();
  const LcmPublisherStats st = pub.Stats();
  EXPECT_EQ(st.published + st.dropped, 12000);
  EXPECT_EQ(st.published, accepted);
}

}  // namespace
}  // namespace velbench::rt
