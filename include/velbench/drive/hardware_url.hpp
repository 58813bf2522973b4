// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench hardware chosen by URL, as the CAN transports are (can/can_bus.hpp): the same daemon
// or test runs against the in-process simulation or the drives over UDP.
//
// Usage:
//   std::unique_ptr<bench::BenchHardware> hw =
//       OpenBenchHardware("udp:listen=127.0.0.1:6001,peer=127.0.0.1:6002", setup.bench, /*lockstep=*/false);
//   if (!hw->Configure()) ... hw->error() ...
//
// URLs (docs/drive-protocol.md):
//   sim                                        the in-process SimulatedTwoWheelBench (`simulated_params`)
//   udp:listen=HOST:PORT,peer=HOST:PORT[,delay_cycles=N][,max_missed=N][,timeout_s=S][,lockstep_timeout_s=S]
//                                              drive::UdpDriveBench: receives on `listen`, sends to
//                                              `peer`; delay_cycles 0|1 (default 1), max_missed
//                                              (default 5), timeout_s the connect timeout (default 1),
//                                              lockstep_timeout_s the wait per period in lockstep (0.5)
// `lockstep`: Read waits for the expected reply (a run in simulated time); ignored for `sim`.
// Anything else throws std::invalid_argument naming the URL and the bad part. Nothing is opened
// here: Configure() connects.

#include <memory>
#include <string>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/drive/udp_drive_bench.hpp"

namespace velbench::drive {

/// The options of a `udp:` URL (lockstep as given). Throws std::invalid_argument.
UdpDriveOptions ParseUdpDriveUrl(const std::string& url, bool lockstep);

std::unique_ptr<bench::BenchHardware> OpenBenchHardware(const std::string& url,
                                                        const bench::TwoWheelParams& simulated_params, bool lockstep);

}  // namespace velbench::drive
