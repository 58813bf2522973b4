// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one mapping from the closed loop's snapshot (loop/bench_snapshot.hpp) to the telemetry
// messages of the state and energy channels: the daemon publishes them, the replay's LCM
// recorder logs them, so both carry the same fields with the same meaning. utime is t_k in µs
// (simulated or bench time since the start), step is k. No allocation.
//
// Usage:
//   publisher.Post(ToBenchState(loop.snapshot()));
//   publisher.Post(ToEnergyState(loop.snapshot()));

#include <cstdint>

#include "velbench/loop/bench_snapshot.hpp"
#include "velbench/telemetry/messages.hpp"

namespace velbench::telemetry {

/// t_s in whole microseconds (rounded), the utime of every message of a period.
std::int64_t Microseconds(double t_s);

BenchState ToBenchState(const loop::BenchSnapshot& s);
EnergyState ToEnergyState(const loop::BenchSnapshot& s);

}  // namespace velbench::telemetry
