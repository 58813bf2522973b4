// SPDX-License-Identifier: Apache-2.0
#include "velbench/core/dead_time.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "velbench/core/spsc_queue.hpp"

namespace velbench::core {
namespace {

TEST(DeadTime, WholeSampleDelayShiftsBySamples) {
  DeadTime d(0.7e-3, 1e-4);  // T_m = 0.7 ms at 10 kHz = 7 samples (ch4a §3.6)
  EXPECT_EQ(d.whole_samples(), 7u);
  EXPECT_EQ(d.fraction(), 0.0);
  for (int k = 0; k < 30; ++k) {
    const double out = d.Step(k);
    EXPECT_EQ(out, k >= 7 ? k - 7 : 0.0) << "k=" << k;
  }
}

TEST(DeadTime, FractionalDelayInterpolatesLinearly) {
  DeadTime d(0.25e-3, 1e-4);  // 2.5 samples
  EXPECT_EQ(d.whole_samples(), 2u);
  EXPECT_NEAR(d.fraction(), 0.5, 1e-12);
  for (int k = 0; k < 20; ++k) {
    const double out = d.Step(2.0 * k);  // a ramp is delayed exactly by linear interpolation
    if (k >= 3) {
      EXPECT_NEAR(out, 2.0 * (k - 2.5), 1e-12);
    }
  }
}

TEST(DeadTime, ZeroDelayPassesThrough) {
  DeadTime d(0.0, 1e-4);
  EXPECT_EQ(d.Step(3.5), 3.5);
  EXPECT_EQ(d.Step(-1.0), -1.0);
}

TEST(DeadTime, StartsFilledWithInitialValueAndResets) {
  DeadTime d(0.2e-3, 1e-4, 5.0);
  EXPECT_EQ(d.Step(1.0), 5.0);
  d.Reset(2.0);
  EXPECT_EQ(d.Step(9.0), 2.0);
}

TEST(DeadTime, RejectsNegativeDelayAndStep) {
  EXPECT_THROW(DeadTime(-1e-3, 1e-4), std::invalid_argument);
  EXPECT_THROW(DeadTime(1e-3, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace velbench::core

// The lock-free queue between the real-time loop and its I/O threads: one producer, one consumer,
// every item arrives once and in order, full and empty are reported, not blocked on.
TEST(SpscQueue, TwoThreadsPassEveryItemInOrder) {
  static velbench::core::SpscQueue<long long, 1024> q;
  constexpr long long kItems = 1000000;
  long long full_seen = 0;
  std::thread producer([&] {
    for (long long i = 0; i < kItems;) {
      if (q.TryPush(i)) {
        ++i;
      } else {
        ++full_seen;
      }
    }
  });
  long long expected = 0, bad = 0;
  while (expected < kItems) {
    long long v = 0;
    if (q.TryPop(v)) {
      if (v != expected) ++bad;
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0);
  long long v = 0;
  EXPECT_FALSE(q.TryPop(v));
  for (int i = 0; i < 1024; ++i) EXPECT_TRUE(q.TryPush(i));
  EXPECT_FALSE(q.TryPush(1024));  // full
  (void)full_seen;
}
