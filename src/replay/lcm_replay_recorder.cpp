// SPDX-License-Identifier: Apache-2.0
#include "velbench/replay/lcm_replay_recorder.hpp"

#include <cmath>

#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/energy_state_t.hpp"
#include "velbench/io/lcm_log_writer.hpp"
#include "velbench/telemetry/messages.hpp"

namespace velbench::replay {
namespace {

std::int64_t Microseconds(double t_s) { return std::llround(t_s * 1e6); }

void WriteStatus(io::LcmLogWriter& log, std::int64_t utime, long long& seq, std::int8_t state,
                 const std::string& message) {
  telemetry::BenchStatus st;
  st.utime = utime;
  st.state = state;
  st.message.Set(message);
  velbench::bench_status_t s = telemetry::ToLcm(st);
  s.seq = seq++;
  log.Write(io::kStatusChannel, utime, s);
}

}  // namespace

LcmReplayRecorder::LcmReplayRecorder(const std::string& path) : log_(std::make_unique<io::LcmLogWriter>(path)) {
  WriteStatus(*log_, 0, status_seq_, velbench::bench_status_t::RUNNING, "");
}

LcmReplayRecorder::~LcmReplayRecorder() = default;

long long LcmReplayRecorder::events() const { return log_->events(); }

void LcmReplayRecorder::Record(const ReplaySample& sample) {
  const ReplaySample& x = sample;
  // The daemon's message structs and their one conversion to the lcm types (telemetry::ToLcm), so a
  // replay's log and the daemon's carry the same fields.
  const std::int64_t utime = Microseconds(x.t_s);
  telemetry::BenchState b;
  b.utime = utime;
  b.step = x.step;
  b.omega_ref_rad_s = x.omega_ref_rad_s;
  b.omega_hub_rad_s = x.omega_hub_rad_s;
  b.omega_machine_rad_s = x.omega_machine_rad_s;
  b.machine_moment_nm = x.machine_moment_nm;
  b.hub_moment_nm = x.hub_moment_nm;
  b.drive_moment_ref_nm = x.drive_moment_ref_nm;
  b.drive_moment_nm = x.drive_moment_bench_nm;
  b.brake_moment_nm = x.brake_moment_nm;
  b.vehicle_speed_m_s = x.speed_m_s;
  b.pedal = x.pedal;
  velbench::bench_state_t s = telemetry::ToLcm(b);
  s.seq = state_seq_++;
  log_->Write(io::kStateChannel, utime, s);
  telemetry::EnergyState e;
  e.utime = utime;
  e.soc = x.soc_bench;
  e.battery_voltage_v = x.battery_voltage_v;
  e.battery_current_a = x.battery_current_a;
  e.battery_power_w = x.battery_power_w;
  e.energy_j = x.bench_energy_j;
  e.mech_power_w = x.power_bench_w;
  e.distance_m = x.distance_m;
  velbench::energy_state_t m = telemetry::ToLcm(e);
  m.seq = energy_seq_++;
  log_->Write(io::kEnergyChannel, utime, m);
  last_utime_us_ = utime;
  if (utime - last_flush_us_ >= 1000000) {
    log_->Flush();
    last_flush_us_ = utime;
  }
}

void LcmReplayRecorder::Finish(const VelReplayResult& r) {
  const std::int8_t state = r.tripped       ? velbench::bench_status_t::TRIPPED
                            : r.interrupted ? velbench::bench_status_t::STOPPED
                                            : velbench::bench_status_t::FINISHED;
  const std::string message = r.tripped ? "safety trip: " + r.trip_reason : (r.interrupted ? "interrupted" : "");
  WriteStatus(*log_, Microseconds(r.duration_s), status_seq_, state, message);
  log_->Close();
}

}  // namespace velbench::replay
