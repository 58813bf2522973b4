// SPDX-License-Identifier: Apache-2.0
// The drives over UDP as BenchHardware (udp_drive_bench.hpp; the protocol: docs/drive-protocol.md).
#include "velbench/drive/udp_drive_bench.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "velbench/core/monotonic_clock.hpp"
#include "velbench/io/text_fields.hpp"

namespace velbench::drive {
namespace {

constexpr double kConnectResendS = 0.1;   // a lost connect frame is sent again
constexpr int kMaxDatagramsPerRead = 64;  // a flooded socket must not hold up the period
constexpr std::int64_t kNanosPerMicro = 1000;
constexpr int kMaxStaleDatagrams = 4096;  // a reconnect drains at most this many of the old session

// "ready+enabled", "fault+watchdog", "none": a status word's bits, into `out` (no allocation).
void StatusText(std::uint16_t w, std::array<char, 48>& out) {
  std::size_t n = 0;
  out[0] = '\0';
  const auto add = [&](const char* t) {
    const int k = std::snprintf(out.data() + n, out.size() - n, "%s%s", n == 0 ? "" : "+", t);
    if (k > 0) n = std::min(out.size() - 1, n + static_cast<std::size_t>(k));
  };
  if ((w & kStatusReady) != 0) add("ready");
  if ((w & kStatusEnabled) != 0) add("enabled");
  if ((w & kStatusFault) != 0) add("fault");
  if ((w & kStatusWatchdog) != 0) add("watchdog");
  if (n == 0) add("none");
}

}  // namespace

UdpDriveBench::UdpDriveBench(const UdpDriveOptions& options)
    : o_(options), next_seq_(static_cast<std::uint32_t>(core::MonotonicMicros())) {
  if (o_.delay_cycles != 0 && o_.delay_cycles != 1)
    throw std::invalid_argument("drive link: delay_cycles must be 0 or 1, not " + std::to_string(o_.delay_cycles));
  if (o_.max_missed_cycles < 0)
    throw std::invalid_argument("drive link: max_missed_cycles must be >= 0, not " +
                                std::to_string(o_.max_missed_cycles));
  if (!(o_.lockstep_timeout_s > 0.0) || !(o_.connect_timeout_s > 0.0))
    throw std::invalid_argument("drive link: the timeouts must be > 0 s");
  ParseEndpoint(o_.listen, "listen");  // a bad address fails here, not at Configure
  ParseEndpoint(o_.peer, "peer");
  // Sessions start at different sequence numbers (the clock): a reply to an earlier process's
  // frame is not taken for one of ours.
  connect_seq_ = used_seq_ = next_seq_ - 1;
  // Built now: a fault or a failed reconnect on the loop thread (Read, RESET's Configure, START's
  // Activate) fills error_ within its capacity, without allocating.
  timeout_text_ = io::FormatShortest(o_.connect_timeout_s);
  fault_text_ = "drive link: more than " + std::to_string(o_.max_missed_cycles) +
                " periods in a row without the expected reply from " + o_.peer;
  error_.reserve(std::max(fault_text_.size(), message_.size()));
}

UdpDriveBench::~UdpDriveBench() = default;

bool UdpDriveBench::Fail(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(message_.data(), message_.size(), format, args);
  va_end(args);
  state_ = bench::HardwareState::kError;
  error_.assign(message_.data());  // within the capacity reserved in the constructor
  return false;
}

bool UdpDriveBench::Fail(const StatusFrame& f, const char* what) {
  std::array<char, 48> left{}, right{};
  StatusText(f.side[0].status, left);
  StatusText(f.side[1].status, right);
  return Fail("the drive at %s %s: left %s, right %s", o_.peer.c_str(), what, left.data(), right.data());
}

bool UdpDriveBench::Configure() {
  if (link_ == nullptr) {  // the first time (start-up): the socket; a reconnect keeps it
    try {
      link_ = std::make_unique<UdpLink>(o_.listen, o_.peer);
    } catch (const DriveLinkError& e) {
      return Fail("drive link: %s", e.what());
    }
  } else {
    DrainStale();
  }
  cycles_ = 0;
  ring_ = {};
  last_commands_ = {};
  s_.consecutive_missed = 0;
  if (!Exchange(kControlConnect | kControlFaultReset)) {
    return Fail("no drive answered at %s within %s s", o_.peer.c_str(), timeout_text_.c_str());
  }
  if (((held_.side[0].status | held_.side[1].status) & kStatusFault) != 0) {
    return Fail(held_, "reports a fault after a fault reset");
  }
  state_ = bench::HardwareState::kInactive;
  error_.clear();
  return true;
}

void UdpDriveBench::DrainStale() {
  bool from_peer = false;
  for (int i = 0; i < kMaxStaleDatagrams && link_->Receive(rx_.data(), rx_.size(), from_peer) >= 0; ++i) {
  }
}

bool UdpDriveBench::Activate() {
  if (state_ != bench::HardwareState::kInactive) return false;
  if (!Exchange(kControlConnect | kControlEnable)) {
    return Fail("the drive at %s did not answer the enable within %s s", o_.peer.c_str(), timeout_text_.c_str());
  }
  const std::uint16_t both = held_.side[0].status & held_.side[1].status;
  if ((both & kStatusEnabled) == 0 || ((held_.side[0].status | held_.side[1].status) & kStatusFault) != 0) {
    return Fail(held_, "did not enable");
  }
  state_ = bench::HardwareState::kActive;
  return true;
}

void UdpDriveBench::Deactivate() {
  if (state_ == bench::HardwareState::kActive) state_ = bench::HardwareState::kInactive;
}

std::uint32_t UdpDriveBench::Send(std::uint16_t control, const bench::BenchCommands& c) {
  CommandFrame f;
  f.seq = next_seq_++;
  f.t_us = core::MonotonicMicros();
  f.control = control;
  if ((control & kControlEnable) != 0) f.machine_moment_ref_nm = c.axle.machine_moment_nm;
  f.drive_moment_nm = c.axle.drive_moment_nm;
  f.brake_moment_nm = c.brake_moment_nm;
  std::uint8_t buffer[kCommandFrameBytes];
  const std::size_t size = EncodeCommand(f, buffer);
  const std::size_t slot = f.seq % sent_us_.size();
  sent_us_[slot] = f.t_us;
  sent_seq_[slot] = f.seq;
  sent_keepalive_[slot] = (control & kControlKeepAlive) != 0;
  if (link_->Send(buffer, size)) {
    ++s_.frames_sent;
  } else {
    ++s_.send_failures;
  }
  return f.seq;
}

bool UdpDriveBench::Exchange(std::uint16_t control) {
  const double deadline = core::MonotonicSeconds() + o_.connect_timeout_s;
  const std::uint32_t first = next_seq_;
  double resend = 0.0;
  for (;;) {
    const double now = core::MonotonicSeconds();
    if (now >= deadline) return false;
    if (now >= resend) {
      Send(control, {});
      resend = now + kConnectResendS;
    }
    link_->WaitReadable(std::min(deadline, resend));
    ReceiveAll();
    const Reply* r = Newest();
    if (r != nullptr && !SeqAfter(first, r->frame.command_seq)) {  // answers one of these frames
      Use(*r);
      connect_seq_ = r->frame.command_seq;
      return true;
    }
  }
}

void UdpDriveBench::ReceiveAll() {
  bool from_peer = false;
  for (int i = 0; i < kMaxDatagramsPerRead; ++i) {
    const long size = link_->Receive(rx_.data(), rx_.size(), from_peer);
    if (size < 0) return;
    Accept(rx_.data(), size, from_peer);
  }
}

void UdpDriveBench::Accept(const std::uint8_t* data, long size, bool from_peer) {
  StatusFrame f;
  const DecodeError e = from_peer ? DecodeStatus(data, static_cast<std::size_t>(size), f) : DecodeError::kWrongSender;
  if (e != DecodeError::kNone) {
    ++s_.malformed;
    s_.decode.Count(e);
    return;
  }
  ++s_.replies_received;
  const std::uint32_t cs = f.command_seq;
  const std::size_t slot = cs % sent_us_.size();
  if (sent_seq_[slot] == cs && sent_us_[slot] >= 0) {
    rtt_.Record((core::MonotonicMicros() - sent_us_[slot]) * kNanosPerMicro);
    sent_us_[slot] = -1;  // a duplicate is not timed twice
  }
  if (sent_seq_[slot] == cs && sent_keepalive_[slot]) {  // the watchdog's answer: no period's reply
    ++s_.keepalive_replies;
    return;
  }
  // Older than the reply in use, or answering no frame of ours (sent later than our last).
  if (!SeqAfter(cs, used_seq_) || SeqAfter(cs, next_seq_ - 1)) {
    ++s_.late_replies;
    return;
  }
  Reply& r = ring_[cs % kRing];
  if (!r.valid || SeqAfter(cs, r.frame.command_seq)) r = Reply{true, f};
}

std::uint32_t UdpDriveBench::TargetSeq() const {
  const long long j = cycles_ - 1 - o_.delay_cycles;
  if (j >= 0) {
    const std::uint32_t c = cycle_seq_[static_cast<std::size_t>(j) % cycle_seq_.size()];
    if (SeqAfter(c, connect_seq_)) return c;
  }
  return connect_seq_;
}

const UdpDriveBench::Reply* UdpDriveBench::Newest() const {
  const Reply* best = nullptr;
  for (const Reply& r : ring_) {
    if (!r.valid || !SeqAfter(r.frame.command_seq, used_seq_)) continue;
    if (best == nullptr || SeqAfter(r.frame.command_seq, best->frame.command_seq)) best = &r;
  }
  return best;
}

const UdpDriveBench::Reply* UdpDriveBench::Find(std::uint32_t command_seq) const {
  const Reply& r = ring_[command_seq % kRing];
  return r.valid && r.frame.command_seq == command_seq ? &r : nullptr;
}

void UdpDriveBench::Use(const Reply& r) {
  held_ = r.frame;
  used_seq_ = r.frame.command_seq;
}

void UdpDriveBench::CountCycle(bool on_time, bool stale) {
  if (on_time) {
    s_.consecutive_missed = 0;
    return;
  }
  ++s_.missed_cycles;
  if (stale) ++s_.stale_cycles;
  ++s_.consecutive_missed;
  s_.max_consecutive_missed = std::max(s_.max_consecutive_missed, s_.consecutive_missed);
  if (s_.consecutive_missed > o_.max_missed_cycles && state_ != bench::HardwareState::kError) {
    state_ = bench::HardwareState::kError;
    error_.assign(fault_text_);  // within the capacity reserved in the constructor: no allocation
  }
}

void UdpDriveBench::Read(bench::BenchMeasurements& out) {
  if (link_ != nullptr && state_ != bench::HardwareState::kUnconfigured) {
    ReceiveAll();
    const std::uint32_t target = TargetSeq();
    bool on_time = !SeqAfter(target, used_seq_);  // the reply in use is the expected one (or newer)
    if (!on_time && o_.lockstep && state_ != bench::HardwareState::kError) {  // a dead link: no waiting
      const double deadline = core::MonotonicSeconds() + o_.lockstep_timeout_s;
      const Reply* r = nullptr;
      while ((r = Find(target)) == nullptr && link_->WaitReadable(deadline)) ReceiveAll();
      if (r != nullptr) {
        Use(*r);
        on_time = true;
      }
    }
    bool stale = false;
    if (!on_time) {  // live: the newest reply; lockstep after the timeout: whatever came since
      if (const Reply* r = Newest(); r != nullptr) {
        Use(*r);
        on_time = !SeqAfter(target, r->frame.command_seq);
        stale = !on_time;
      }
    }
    CountCycle(on_time, stale);
  }
  const bool link_fault = state_ == bench::HardwareState::kError;
  for (std::size_t s = 0; s < 2; ++s) {
    const SideStatus& d = held_.side[s];
    bench::SideMeasurement& m = out.side[s];
    m.encoder_speed_rad_s = d.encoder_speed_rad_s;
    m.machine_speed_rad_s = d.machine_speed_rad_s;
    m.hub_speed_rad_s = d.hub_speed_rad_s;
    m.side_shaft_speed_rad_s = d.side_shaft_speed_rad_s;
    m.hub_moment_nm = d.hub_moment_nm;
    m.machine_moment_nm = d.machine_moment_nm;
    m.drive_ready = (d.status & kStatusEnabled) != 0;
    m.drive_fault = link_fault || (d.status & kStatusFault) != 0;
  }
}

std::uint16_t UdpDriveBench::EnableBit() const { return state_ == bench::HardwareState::kActive ? kControlEnable : 0; }

void UdpDriveBench::Write(const bench::BenchCommands& commands) {
  if (link_ == nullptr || state_ == bench::HardwareState::kUnconfigured) return;
  last_commands_ = commands;
  cycle_seq_[static_cast<std::size_t>(cycles_) % cycle_seq_.size()] = Send(EnableBit(), commands);
  ++cycles_;
}

void UdpDriveBench::KeepAlive() {
  if (link_ == nullptr || state_ == bench::HardwareState::kUnconfigured) return;
  ReceiveAll();  // a long wait must not fill the socket's queue
  Send(kControlKeepAlive | EnableBit(), last_commands_);
  ++s_.keepalives_sent;
}

UdpDriveStats UdpDriveBench::stats() const {
  UdpDriveStats s = s_;
  s.round_trips = rtt_.count();
  s.rtt_p50_us = rtt_.Percentile(0.5) / kNanosPerMicro;  // whole microseconds: exact
  s.rtt_p99_us = rtt_.Percentile(0.99) / kNanosPerMicro;
  s.rtt_max_us = rtt_.max() / kNanosPerMicro;
  return s;
}

}  // namespace velbench::drive
