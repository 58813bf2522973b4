#include "velbench/replay/lcm_replay_recorder.hpp"

#include <cmath>

#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/energy_state_t.hpp"
#include "velbench/io/lcm_log_writer.hpp"

namespace velbench::replay {
namespace {

std::int64_t Microseconds(double t_s) { return std::llround(t_s * 1e6); }

void WriteStatus(io::LcmLogWriter& log, std::int64_t utime, long long& seq, std::int8_t state,
                 const std::string& message) {
  velbench::bench_status_t s{};
  s.utime = utime;
  s.seq = seq++;
  s.state = state;
  s.message = message;
  log.Write(io::kStatusChannel, utime, s);
}

}  // namespace

LcmReplayRecorder::LcmReplayRecorder(const std::string& path) : log_(std::make_unique<io::LcmLogWriter>(path)) {
  WriteStatus(*log_, 0, status_seq_, velbench::bench_status_t::RUNNING, "");
}

LcmReplayRecorder::~LcmReplayRecorder() = default;

long long LcmReplayRecorder::events() const { return log_->events(); }

void LcmReplayRecorder::Record(const ReplaySample& x) {
  const std::int64_t utime = Microseconds(x.t_s);
  velbench::bench_state_t s{};
  s.utime = utime;
  s.seq = state_seq_++;
  s.step = x.step;
  for (int i = 0; i < 2; ++i) {
    s.omega_ref_rad_s[i] = x.omega_ref_rad_s[i];
    s.omega_hub_rad_s[i] = x.omega_hub_rad_s[i];
    s.omega_machine_rad_s[i] = x.omega_machine_rad_s[i];
    s.machine_moment_nm[i] = x.machine_moment_nm[i];
    s.hub_moment_nm[i] = x.hub_moment_nm[i];
  }
  s.drive_moment_ref_nm = x.drive_moment_ref_nm;
  s.drive_moment_nm = x.drive_moment_bench_nm;
  s.brake_moment_nm = x.brake_moment_nm;
  s.vehicle_speed_m_s = x.speed_m_s;
  s.pedal = x.pedal;
  log_->Write(io::kStateChannel, utime, s);
  velbench::energy_state_t e{};
  e.utime = utime;
  e.seq = energy_seq_++;
  e.soc = x.soc_bench;
  e.battery_voltage_v = x.battery_voltage_v;
  e.battery_current_a = x.battery_current_a;
  e.battery_power_w = x.battery_power_w;
  e.energy_j = x.bench_energy_j;
  e.mech_power_w = x.power_bench_w;
  e.distance_m = x.distance_m;
  log_->Write(io::kEnergyChannel, utime, e);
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
