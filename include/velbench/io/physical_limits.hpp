// SPDX-License-Identifier: Apache-2.0
#pragma once
// The physical limits every trace reader applies (drive cycles, maneuver files): values beyond
// them are typos, not driving, and are rejected naming the line (docs/drive-cycles.md,
// docs/replay.md).

namespace velbench::io {

/// |t| <= 1e9 s (31.7 years): a longer trace is a typo, and its step count would overflow.
inline constexpr double kMaxAbsTraceTime_s = 1e9;
/// 150 m/s (540 km/h): faster than any road vehicle drives.
inline constexpr double kMaxVehicleSpeed_m_s = 150.0;
/// 45 % (24.2 degrees): the steepest public roads are about 35-37 %; beyond is more than a road car climbs.
inline constexpr double kMaxGradePct = 45.0;

}  // namespace velbench::io
