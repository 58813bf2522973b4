// SPDX-License-Identifier: Apache-2.0
// The simulated drives behind the process image (drive_sim_server.hpp).
#include "velbench/drive/drive_sim_server.hpp"

#include <algorithm>

#include "velbench/core/monotonic_clock.hpp"

namespace velbench::drive {
namespace {

constexpr int kMaxFramesPerServe = 64;

}  // namespace

DriveSimServer::DriveSimServer(const bench::TwoWheelParams& params, const DriveSimServerOptions& options)
    : o_(options), bench_(params), link_(std::make_unique<UdpLink>(options.listen, options.peer)) {
  bench_.Configure();
  bench_.Activate();  // the simulation always runs; enable and faults are this server's
  start_s_ = last_frame_s_ = core::MonotonicSeconds();
}

DriveSimServer::~DriveSimServer() = default;

DriveSimEvent DriveSimServer::Serve(double timeout_s) {
  DriveSimEvent e;
  double deadline = core::MonotonicSeconds() + std::max(timeout_s, 0.0);
  if (armed_ && !s_.watchdog_latched) deadline = std::min(deadline, last_frame_s_ + o_.watchdog_s);
  link_->WaitReadable(deadline);
  bool from_peer = false;
  for (int i = 0; i < kMaxFramesPerServe; ++i) {
    const long size = link_->Receive(rx_.data(), rx_.size(), from_peer);
    if (size < 0) break;
    CommandFrame f;
    const DecodeError err =
        from_peer ? DecodeCommand(rx_.data(), static_cast<std::size_t>(size), f) : DecodeError::kWrongSender;
    if (err != DecodeError::kNone) {
      ++s_.malformed;
      s_.decode.Count(err);
      continue;
    }
    Handle(f);
    ++e.frames;
  }
  CheckWatchdog(e);
  return e;
}

void DriveSimServer::CheckWatchdog(DriveSimEvent& e) {
  if (!armed_ || s_.watchdog_latched) return;
  const double now = core::MonotonicSeconds();
  const double silence = now - last_frame_s_;
  if (silence < o_.watchdog_s) return;
  s_.watchdog_latched = true;
  s_.enabled = false;
  if (s_.watchdog_trips < DriveSimStats::kTripTimes) {
    s_.trip_time_s[static_cast<std::size_t>(s_.watchdog_trips)] = now - start_s_;
    s_.trip_silence_s[static_cast<std::size_t>(s_.watchdog_trips)] = silence;
  }
  ++s_.watchdog_trips;
  e.watchdog_tripped = true;
  e.silence_s = silence;
}

void DriveSimServer::Handle(const CommandFrame& f) {
  ++s_.frames;
  last_frame_s_ = core::MonotonicSeconds();
  // A connect frame may start a new session (another seq range): no gap counted across it.
  if (have_seq_ && (f.control & kControlConnect) == 0 && SeqAfter(f.seq, last_seq_ + 1))
    s_.seq_gaps += f.seq - last_seq_ - 1;
  if (!have_seq_ || SeqAfter(f.seq, last_seq_) || (f.control & kControlConnect) != 0) last_seq_ = f.seq;
  have_seq_ = true;
  if ((f.control & kControlFaultReset) != 0) s_.watchdog_latched = false;
  const bool enable = (f.control & kControlEnable) != 0 && !s_.watchdog_latched;
  s_.enabled = enable && fault_side_ < 0;
  if ((f.control & kControlConnect) != 0) {
    ++s_.connects;
    armed_ = (f.control & kControlEnable) != 0;
    Reply(f.seq, enable);
    return;
  }
  armed_ = true;
  if ((f.control & kControlKeepAlive) != 0) {  // the controller waits for its inputs: no step
    ++s_.keepalives;
    Reply(f.seq, enable);
    return;
  }
  ++s_.cycles;
  applied_.axle.machine_moment_nm = {0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    if (enable && fault_side_ != side)
      applied_.axle.machine_moment_nm[static_cast<std::size_t>(side)] =
          f.machine_moment_ref_nm[static_cast<std::size_t>(side)];
  }
  applied_.axle.drive_moment_nm = f.drive_moment_nm;
  applied_.brake_moment_nm = f.brake_moment_nm;
  bench_.Write(applied_);
  Reply(f.seq, enable);
}

void DriveSimServer::Reply(std::uint32_t command_seq, bool enabled) {
  bench::BenchMeasurements m;
  bench_.Read(m);
  StatusFrame st;
  st.seq = seq_++;
  st.command_seq = command_seq;
  st.t_us = core::MonotonicMicros();
  for (int side = 0; side < 2; ++side) {
    const auto i = static_cast<std::size_t>(side);
    const bench::SideMeasurement& x = m.side[i];
    SideStatus& d = st.side[i];
    const bool fault = s_.watchdog_latched || fault_side_ == side;
    d.status =
        static_cast<std::uint16_t>((fault ? kStatusFault : kStatusReady) | (enabled && !fault ? kStatusEnabled : 0) |
                                   (s_.watchdog_latched ? kStatusWatchdog : 0));
    d.encoder_speed_rad_s = x.encoder_speed_rad_s;
    d.machine_speed_rad_s = x.machine_speed_rad_s;
    d.hub_speed_rad_s = x.hub_speed_rad_s;
    d.side_shaft_speed_rad_s = x.side_shaft_speed_rad_s;
    d.hub_moment_nm = x.hub_moment_nm;
    d.machine_moment_nm = x.machine_moment_nm;
  }
  std::uint8_t buffer[kStatusFrameBytes];
  const std::size_t size = EncodeStatus(st, buffer);
  if (!link_->Send(buffer, size)) ++s_.send_failures;
}

}  // namespace velbench::drive
