// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench's loading-machine drives in another process (a drive gateway, an EtherCAT master, or
// `velbench drive-sim`) as bench::BenchHardware: once per period the cyclic process image over
// UDP (drive/process_image.hpp, docs/drive-protocol.md): the moment references out, the drives'
// speeds, moments and status in. Every frame is sequence-numbered and time-stamped; a period
// whose expected reply is not there is counted, and more than `max_missed_cycles` of them in a
// row fault the bench (drive_fault in the measurements, kError until Configure again).
//
// Usage:
//   UdpDriveBench hw({.listen = "127.0.0.1:6001", .peer = "127.0.0.1:6002"});
//   if (!hw.Configure()) throw ...(hw.error());   // "no drive answered at 127.0.0.1:6002 within 1 s"
//   hw.Activate();                                // the drives enabled
//   loop::BenchLoop loop(setup, hw, {});          // Read/Write once per period
//   UdpDriveStats s = hw.stats();                 // frames, missed cycles, round trip p50/p99/max
//
// Lifecycle. Configure() opens the socket (the first time; a Configure again after a fault, the
// daemon's RESET on its loop thread, keeps the socket, drops the datagrams still queued and
// reconnects without allocating) and connects: a connect frame (control word: connect,
// fault reset, no enable) answered within `connect_timeout_s`. Activate() sends a connect frame
// with enable and waits for both drives to report enabled (a drive in fault: kError). Deactivate()
// clears the enable bit of the following frames. Read/Write run in kInactive too (the daemon keeps
// the frames flowing between maneuvers so that the drives' watchdog stays fed): the drives are
// then disabled, torque-free. In kError Write still sends, with the enable bit off.
//
// KeepAlive. A period in which the loop waits for its inputs (velbenchd in lockstep while the
// car's CAN clock is behind) calls KeepAlive() instead of Read/Write: one keepalive frame
// (control word: keepalive, the enable bit as Write would send it, the last written references)
// that feeds the drives' watchdog without stepping them. Its reply (the present status) is
// counted (keepalive_replies) and otherwise ignored: it is never the reply a Read uses, so a
// lockstep run with KeepAlives between its periods is the same run, bit for bit; it is no cycle
// (not missed, not stale, not in delay_cycles' count). The caller sends one at least every half
// of the drives' watchdog (drive-sim's default 20 ms: every 10 ms or faster) while it waits.
//
// Which reply a period uses. Write at period n sends command frame n; Read at period n uses the
// drive's reply to command n-1-delay_cycles (the reply to the last connect frame while there is
// no such command yet). delay_cycles = 0 reads the state the drive reached with the previous
// command, as the in-process bench does (a lockstep run over `velbench drive-sim` is then bit for
// bit the in-process run); delay_cycles = 1 (default) allows one fieldbus cycle for the exchange,
// so the measurement is one period older. In lockstep, Read waits for exactly that reply, up to
// `lockstep_timeout_s` of wall time; live (default), it takes the newest reply received and never
// waits. A period whose expected reply is not there is missed: it uses an older reply received
// since (counted stale as well) or reuses the last measurement.
//
// Real-time: Read/Write do not allocate or lock; their only system calls are this backend's own
// sendto (Write, KeepAlive), recvfrom (Read, KeepAlive) and, in lockstep, ppoll (Read), plus
// clock_gettime. Configure and
// Activate block up to `connect_timeout_s`; neither allocates but the first Configure (the socket). stats() is for the
// loop thread (or after the run).

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/core/latency_histogram.hpp"
#include "velbench/drive/process_image.hpp"
#include "velbench/drive/udp_link.hpp"

namespace velbench::drive {

struct UdpDriveOptions {
  std::string listen = "127.0.0.1:6001";  ///< HOST:PORT this end receives on
  std::string peer = "127.0.0.1:6002";    ///< HOST:PORT of the drives
  bool lockstep = false;                  ///< Read waits for the expected reply (simulated time)
  int delay_cycles = 1;                   ///< 0 or 1: periods the exchange may take
  int max_missed_cycles = 5;              ///< more missed periods in a row: drive fault, kError
  double lockstep_timeout_s = 0.5;        ///< wall time Read waits in lockstep before a miss
  double connect_timeout_s = 1.0;         ///< wall time Configure/Activate wait for an answer
};

struct UdpDriveStats {
  long long frames_sent = 0;        ///< command frames (cyclic, connect and keepalive)
  long long keepalives_sent = 0;    ///< of those, keepalive frames (KeepAlive)
  long long send_failures = 0;      ///< frames the kernel did not take
  long long replies_received = 0;   ///< well-formed status frames
  long long keepalive_replies = 0;  ///< of those, answers to keepalive frames (never used by Read)
  long long missed_cycles = 0;      ///< periods without their expected reply
  long long stale_cycles = 0;       ///< of those, periods that used an older reply received since
  long long late_replies = 0;       ///< replies older than one already used: dropped
  long long malformed = 0;          ///< datagrams rejected (by reason in `decode`)
  int consecutive_missed = 0;       ///< now
  int max_consecutive_missed = 0;
  DecodeCounters decode;
  long long round_trips = 0;  ///< replies timed (their command's send time still known)
  /// Command sent -> its reply received by this process, microseconds (core::LatencyHistogram,
  /// 1 us bins up to 10 ms; live, the reply is seen at the next Read). p50/p99 are bin upper
  /// edges capped at the exact max (a rank among the values above 10 ms: the max).
  std::int64_t rtt_p50_us = 0, rtt_p99_us = 0, rtt_max_us = 0;
};

class UdpDriveBench final : public bench::BenchHardware {
 public:
  /// Checks the options (throws std::invalid_argument naming the bad one); opens nothing yet.
  explicit UdpDriveBench(const UdpDriveOptions& options);
  ~UdpDriveBench() override;

  bool Configure() override;
  bool Activate() override;
  void Deactivate() override;
  bench::HardwareState state() const override { return state_; }
  const std::string& error() const override { return error_; }
  void Read(bench::BenchMeasurements& out) override;
  void Write(const bench::BenchCommands& commands) override;
  /// A period without Read/Write: one keepalive frame (see above). No allocation.
  void KeepAlive() override;

  UdpDriveStats stats() const;
  const UdpDriveOptions& options() const { return o_; }
  /// The status frame whose measurements the last Read reported.
  const StatusFrame& last_status() const { return held_; }

 private:
  static constexpr std::size_t kRing = 16;  // replies kept by command seq (delay <= 1: two in flight)

  struct Reply {
    bool valid = false;
    StatusFrame frame;
  };

  /// kError with the formatted reason (message_, then error_ within its reserved capacity: no
  /// allocation, so that a reconnect or an enable on the loop thread that fails does not allocate).
  bool Fail(const char* format, ...) __attribute__((format(printf, 2, 3)));
  bool Fail(const StatusFrame& f, const char* what);  // "the drive at PEER <what>: left .., right .."
  void DrainStale();                                  // a reconnect: the old session's datagrams still queued, dropped
  std::uint32_t Send(std::uint16_t control, const bench::BenchCommands& c);
  /// Sends a connect frame and waits for its answer; false (error set) on timeout.
  bool Exchange(std::uint16_t control);
  void ReceiveAll();
  void Accept(const std::uint8_t* data, long size, bool from_peer);
  std::uint32_t TargetSeq() const;
  /// The newest reply after the one in use (none: nullptr).
  const Reply* Newest() const;
  const Reply* Find(std::uint32_t command_seq) const;
  void Use(const Reply& r);
  void CountCycle(bool on_time, bool stale);
  /// The enable bit of a cyclic or keepalive frame in the present state.
  std::uint16_t EnableBit() const;

  UdpDriveOptions o_;
  std::unique_ptr<UdpLink> link_;
  bench::HardwareState state_ = bench::HardwareState::kUnconfigured;
  std::string error_;                // capacity reserved in the constructor
  std::string fault_text_;           // the missed-cycles error, built in the constructor
  std::string timeout_text_;         // connect_timeout_s, formatted in the constructor
  std::array<char, 512> message_{};  // Fail's formatted reason

  std::uint32_t next_seq_ = 1;
  std::uint32_t connect_seq_ = 0;  // the last connect frame answered
  std::uint32_t used_seq_ = 0;     // the command whose reply is in use (held_)
  long long cycles_ = 0;           // cyclic frames since Configure
  std::array<std::uint32_t, 8> cycle_seq_{};
  std::array<std::int64_t, 64> sent_us_{};  // by seq % 64
  std::array<std::uint32_t, 64> sent_seq_{};
  std::array<bool, 64> sent_keepalive_{};  // the frame of that slot was a keepalive
  bench::BenchCommands last_commands_;     // the last Write's, repeated by KeepAlive
  std::array<Reply, kRing> ring_{};        // by command_seq % kRing
  StatusFrame held_;                       // the reply in use
  std::array<std::uint8_t, kMaxFrameBytes> rx_{};

  UdpDriveStats s_;
  core::LatencyHistogram rtt_;  // ns, recorded in whole microseconds
};

}  // namespace velbench::drive
