// SPDX-License-Identifier: Apache-2.0
#pragma once
// The drive side of the process image (docs/drive-protocol.md) with simulated machines behind it:
// the in-process two-wheel bench (bench::SimulatedTwoWheelBench: drive lag, three-mass plants,
// differential, dead times, encoder) stepped once per command frame. `velbench drive-sim` runs
// it; tests run it in a thread.
//
// Usage:
//   DriveSimServer drives(setup.bench, {.listen = "127.0.0.1:6002", .peer = "127.0.0.1:6001"});
//   while (!stop) {
//     const DriveSimEvent e = drives.Serve(0.05);   // frames of up to 50 ms, and the watchdog
//     if (e.watchdog_tripped) ... e.silence_s ...
//   }
//
// Per command frame, in this order: it latches its status word (the fault reset bit clears a
// latched watchdog; enabled = enable bit and no fault), applies the command (machine moments 0,
// torque-free, when not enabled or faulted; M*_drive and the brake moment always as sent: they
// are the car's), steps the simulation by one period, and replies with the status word and the
// sensors after the step. So the reply to command n carries the sensors at t_{n+1}: what the
// in-process bench's Read shows in period n+1, and a controller with delay_cycles = 0 in
// lockstep sees exactly the in-process bench. A connect frame (kControlConnect, sent by the
// controller's Configure and Activate) is answered with the present sensors without a step, and
// so is a keepalive frame (kControlKeepAlive, the controller's KeepAlive in a period in which it
// waits for its inputs): it latches the status word like a cyclic frame and feeds the watchdog,
// the simulation's time stands still and the applied commands stay the last cyclic frame's.
//
// Watchdog: armed by the first cyclic or keepalive frame (or a connect frame with enable); when no command
// frame comes for `watchdog_s` of wall time, the machines go torque-free and the status words
// say fault + watchdog, latched until a frame with fault reset. A connect frame without enable
// disarms it (a controller connecting, not yet cycling). The simulation only steps on frames:
// without them its time stands still, torque-free.
//
// Malformed datagrams (and any from a host other than the peer's) are counted, never fatal.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/simulated_bench.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/drive/process_image.hpp"
#include "velbench/drive/udp_link.hpp"

namespace velbench::drive {

struct DriveSimServerOptions {
  std::string listen = "127.0.0.1:6002";  ///< HOST:PORT the drives receive on
  std::string peer = "127.0.0.1:6001";    ///< HOST:PORT of the controller (replies go there)
  double watchdog_s = 0.02;               ///< wall time without a command frame before torque-free
};

struct DriveSimStats {
  long long frames = 0;      ///< command frames accepted
  long long cycles = 0;      ///< of those, cyclic (a simulation step each)
  long long connects = 0;    ///< connect frames
  long long keepalives = 0;  ///< keepalive frames (no step; the watchdog fed)
  long long seq_gaps = 0;    ///< command frames missing between two received (by seq)
  long long malformed = 0;   ///< datagrams rejected (by reason in `decode`)
  long long send_failures = 0;
  DecodeCounters decode;
  int watchdog_trips = 0;
  static constexpr int kTripTimes = 16;
  /// The first kTripTimes trips: seconds since the server started, and the silence before each.
  std::array<double, kTripTimes> trip_time_s{}, trip_silence_s{};
  bool watchdog_latched = false;  ///< now
  bool enabled = false;           ///< the last frame enabled the drives (and no fault)
};

/// What one Serve call saw.
struct DriveSimEvent {
  int frames = 0;                 ///< command frames handled
  bool watchdog_tripped = false;  ///< the watchdog tripped in this call
  double silence_s = 0.0;         ///< then: the time since the last command frame
};

class DriveSimServer {
 public:
  /// Binds `listen`; throws DriveLinkError (bad address, port in use).
  DriveSimServer(const bench::TwoWheelParams& params, const DriveSimServerOptions& options);
  ~DriveSimServer();
  DriveSimServer(const DriveSimServer&) = delete;
  DriveSimServer& operator=(const DriveSimServer&) = delete;

  /// Handles the frames that arrive within `timeout_s` (returns after the first burst, at the
  /// watchdog's deadline, or at the timeout) and checks the watchdog.
  DriveSimEvent Serve(double timeout_s);

  /// From the next frame on, side `side` (0/1) reports a drive fault and is torque-free (-1 clears).
  void InjectDriveFault(int side) { fault_side_ = side; }
  const DriveSimStats& stats() const { return s_; }
  /// The commands the last cyclic frame applied (after enable, fault and watchdog).
  const bench::BenchCommands& applied() const { return applied_; }
  const bench::SimulatedTwoWheelBench& bench() const { return bench_; }
  const DriveSimServerOptions& options() const { return o_; }

 private:
  void Handle(const CommandFrame& f);
  void Reply(std::uint32_t command_seq, bool enabled);
  void CheckWatchdog(DriveSimEvent& e);

  DriveSimServerOptions o_;
  bench::SimulatedTwoWheelBench bench_;
  std::unique_ptr<UdpLink> link_;
  double start_s_ = 0.0, last_frame_s_ = 0.0;
  bool armed_ = false, have_seq_ = false;
  std::uint32_t last_seq_ = 0, seq_ = 0;
  int fault_side_ = -1;
  bench::BenchCommands applied_;
  DriveSimStats s_;
  std::array<std::uint8_t, kMaxFrameBytes> rx_{};
};

}  // namespace velbench::drive
