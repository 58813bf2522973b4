// SPDX-License-Identifier: Apache-2.0
#pragma once
// The rt loop's duration histogram is core::LatencyHistogram (core/latency_histogram.hpp, shared
// with the drives' round trip); its names stay available in rt:: for the loop's users.
//
// Usage:
//   rt::LatencyHistogram h;  h.Record(ns);  rt::LatencySummary s = h.Summarize();

#include "velbench/core/latency_histogram.hpp"

namespace velbench::rt {

using core::LatencyHistogram;
using core::LatencyHistogramOptions;
using core::LatencySummary;

}  // namespace velbench::rt
