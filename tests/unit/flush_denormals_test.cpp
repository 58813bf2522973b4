// SPDX-License-Identifier: Apache-2.0
// core::ScopedFlushDenormals: subnormals become zero inside the scope, the caller's mode returns
// after it (include/velbench/core/flush_denormals.hpp).
#include "velbench/core/flush_denormals.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace velbench::core {
namespace {

// Through a volatile: the arithmetic must happen at run time, under the current mode.
double Halve(double x) {
  volatile double v = x;
  return v * 0.5;
}

TEST(ScopedFlushDenormals, SubnormalsAreZeroInsideAndBackAfter) {
  if (!ScopedFlushDenormals::kSupported) GTEST_SKIP() << "no flush-to-zero control on this architecture";
  const double smallest_normal = std::numeric_limits<double>::min();  // 2.2e-308
  ASSERT_GT(Halve(smallest_normal), 0.0) << "subnormal results must exist outside the scope";
  {
    const ScopedFlushDenormals flush;
    EXPECT_EQ(Halve(smallest_normal), 0.0);  // a subnormal result is flushed
    EXPECT_EQ(Halve(1.0), 0.5);              // normal arithmetic unchanged
    EXPECT_EQ(Halve(std::numeric_limits<double>::max()), std::numeric_limits<double>::max() * 0.5);
  }
  EXPECT_EQ(Halve(smallest_normal), smallest_normal / 2.0);  // the mode is restored
  EXPECT_GT(Halve(smallest_normal), 0.0);
}

TEST(ScopedFlushDenormals, NestedScopesRestoreInOrder) {
  if (!ScopedFlushDenormals::kSupported) GTEST_SKIP() << "no flush-to-zero control on this architecture";
  const double smallest_normal = std::numeric_limits<double>::min();
  {
    const ScopedFlushDenormals outer;
    {
      const ScopedFlushDenormals inner;
      EXPECT_EQ(Halve(smallest_normal), 0.0);
    }
    EXPECT_EQ(Halve(smallest_normal), 0.0);  // still the outer scope
  }
  EXPECT_GT(Halve(smallest_normal), 0.0);
}

}  // namespace
}  // namespace velbench::core
