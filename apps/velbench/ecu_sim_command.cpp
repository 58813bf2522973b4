// SPDX-License-Identifier: Apache-2.0
// `velbench ecu-sim`: plays the car's side of the CAN bus for velbenchd (issue 6): a drive cycle
// through the street model's driver and powertrain, or a candump log, sent as the car's frames
// (config/can/vehicle.dbc) at the car's rates — VCU_Pedal and VCU_Motor at 100 Hz, VCU_Vehicle
// at 50 Hz. With --clock sim each 10 ms tick ends with a SIM_Clock frame carrying the tick's time,
// which is how the daemon in lockstep knows how far it may run (the last one has EndOfManeuver).
#include "velbench/ecu_sim_command.hpp"
#include "velbench/io/config_path.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "velbench/can/can_bus.hpp"
#include "velbench/can/frame_encoder.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/scenario_command.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::app {
namespace {

// The car's frames and where they go: one encoder per message, the bus, the pacing on the wall
// clock (`speed` > 1 plays faster than real time), the SIM_Clock frames with --clock sim.
class CarFrames {
 public:
  CarFrames(const io::DbcDatabase& dbc, const EcuSimOptions& o, bool sim, double speed)
      : pedal(dbc, "VCU_Pedal"),
        motor(dbc, "VCU_Motor"),
        car(dbc, "VCU_Vehicle"),
        bus_(can::OpenCanBus(o.bus)),
        speed_(speed),
        start_s_(can::MonotonicSeconds()) {
    if (sim) clock_.emplace(dbc, "SIM_Clock");
  }
  void Send(const can_frame& f) {
    bus_->Send(f);
    ++sent_;
  }
  void SendClock(double t, bool last) {
    if (clock_) Send(clock_->Set("SimTimeUs", std::round(t * 1e6)).Set("EndOfManeuver", last ? 1.0 : 0.0).Take());
  }
  bool has_clock() const { return clock_.has_value(); }
  /// Waits until the wall clock reaches the play time t_s.
  void WaitUntil(double t_s) const { can::SleepUntil(start_s_ + t_s / speed_); }
  long long sent() const { return sent_; }

  can::FrameEncoder pedal, motor, car;

 private:
  std::optional<can::FrameEncoder> clock_;
  std::unique_ptr<can::CanBus> bus_;
  double speed_, start_s_;
  long long sent_ = 0;
};

struct Played {
  double played_s = 0.0;
  bool interrupted = false;
};

bool Stopped(const EcuSimOptions& o) { return o.stop != nullptr && o.stop->requested(); }

// A drive cycle: the street model's driver and powertrain make the car's signals, at 100 Hz.
Played PlayCycle(const EcuSimOptions& o, CarFrames& out) {
  const vehicle::VehicleParams v = vehicle::LoadVehicle(o.vehicle.empty() ? vehicle::DefaultVehiclePath() : o.vehicle);
  io::DriveCycle cycle = io::LoadDriveCycle(o.cycle);
  if (o.duration_s > 0.0 && o.duration_s < cycle.duration_s()) cycle = cycle.Truncated(o.duration_s, cycle.name);
  vehicle::ReferenceTrace trace;
  vehicle::StreetOptions so;
  so.mode = vehicle::StreetOptions::Mode::kForward;
  so.record_interval_s = 0.0;
  so.references = &trace;
  vehicle::StreetModel(v, so).Run(cycle);
  const double ratio = v.driveline.total_ratio(), eta = v.powertrain.gear_efficiency;
  const double per_pa =
      2.0 * (v.driveline.front_wheel_drive ? v.brake.front_torque_per_pa_nm : v.brake.rear_torque_per_pa_nm);
  const std::size_t every = static_cast<std::size_t>(std::llround(0.01 / trace.step_s));  // 100 Hz
  const std::size_t n = trace.pedal.size();
  Played p;
  for (std::size_t k = 0; k < n; k += every) {
    if (Stopped(o)) {
      p.interrupted = true;
      break;
    }
    const double t = static_cast<double>(k) * trace.step_s;
    out.WaitUntil(t);
    const bool silent = o.silence_after_s > 0.0 && t >= o.silence_after_s;
    const double m = trace.powertrain_moment_nm[k];
    const double torque = m >= 0.0 ? m / (ratio * eta) : m * eta / ratio;
    const double motor_rpm = trace.omega_driven_rad_s[k] * ratio * 60.0 / (2.0 * std::numbers::pi);
    if (!silent) {
      out.Send(out.pedal.Set("AccelPedalPos", 100.0 * trace.pedal[k])
                   .Set("BrakePressure", trace.brake_moment_nm[k] / per_pa / 1e5)
                   .Take());
      out.Send(
          out.motor.Set("MotorTorqueReq", torque).Set("MotorTorqueAct", torque).Set("MotorSpeed", motor_rpm).Take());
    }
    if ((k / every) % 2 == 0) out.Send(out.car.Set("VehicleSpeed", trace.speed_m_s[k] * 3.6).Take());
    out.SendClock(t, k + every >= n);
    p.played_s = t;
  }
  return p;
}

// A candump log: its frames at their times (relative to the first), the clock every 10 ms.
Played PlayLog(const EcuSimOptions& o, CarFrames& out) {
  const io::CandumpReadResult log = io::ReadCandumpLog(o.log);
  if (log.frames.empty()) throw std::runtime_error(o.log + ": no frames");
  const double t0 = log.frames.front().time_s;
  double next_clock = 0.0;
  Played p;
  for (const io::CanFrame& frame : log.frames) {
    if (Stopped(o)) {
      p.interrupted = true;
      break;
    }
    const double t = frame.time_s - t0;
    if (o.duration_s > 0.0 && t > o.duration_s) break;
    while (out.has_clock() && next_clock < t) {
      out.SendClock(next_clock, false);
      next_clock += 0.01;
    }
    out.WaitUntil(t);
    if (!(o.silence_after_s > 0.0 && t >= o.silence_after_s)) out.Send(can::ToLinuxFrame(frame));
    p.played_s = t;
  }
  out.SendClock(std::max(next_clock, p.played_s), true);
  if (log.malformed_lines > 0)
    std::fprintf(stderr, "ecu-sim: %s: %d malformed lines skipped\n", o.log.c_str(), log.malformed_lines);
  return p;
}

}  // namespace

int RunEcuSim(const EcuSimOptions& o) {
  if (o.cycle.empty() == o.log.empty())
    throw std::invalid_argument("ecu-sim: give --cycle NAME|FILE or --log CANDUMP (one)");
  if (o.bus.empty())
    throw std::invalid_argument("ecu-sim: --bus URL is required (e.g. udp:listen=127.0.0.1:5002,peer=127.0.0.1:5001)");
  const bool sim = o.clock == "sim";
  const double speed = o.speed > 0.0 ? o.speed : (sim ? 10.0 : 1.0);
  const io::DbcDatabase dbc = io::LoadDbc(o.dbc.empty() ? io::ConfigPath("can/vehicle.dbc") : o.dbc);
  CarFrames out(dbc, o, sim, speed);
  const Played p = o.cycle.empty() ? PlayLog(o, out) : PlayCycle(o, out);
  if (!o.quiet) {
    std::printf("ecu-sim: %lld frames to %s, %.2f s of %s (%s clock, %gx)%s\n", out.sent(), o.bus.c_str(), p.played_s,
                o.cycle.empty() ? o.log.c_str() : o.cycle.c_str(), sim ? "simulated" : "real", speed,
                p.interrupted ? ", INTERRUPTED" : "");
  }
  return p.interrupted ? kExitInterrupted : 0;
}

CLI::App* AddEcuSimCommand(CLI::App& app, EcuSimOptions& o) {
  CLI::App* cmd =
      app.add_subcommand("ecu-sim", "Play the car's CAN frames for velbenchd (a drive cycle or a candump log)");
  cmd->add_option("--cycle", o.cycle, "drive cycle through the street model's driver (shipped name or CSV)");
  cmd->add_option("--log", o.log, "candump log to play instead")->check(CLI::ExistingFile);
  cmd->add_option("--bus", o.bus, "CAN transport URL (udp:listen=HOST:PORT,peer=HOST:PORT, socketcan:IFACE)");
  cmd->add_option("--dbc", o.dbc, "DBC (default config/can/vehicle.dbc)")->check(CLI::ExistingFile);
  cmd->add_option("--vehicle", o.vehicle, "vehicle for --cycle (default a_class_research_ev)");
  cmd->add_option("--clock", o.clock, "real (default) or sim (SIM_Clock frames for a lockstep velbenchd)")
      ->check(CLI::IsMember({"real", "sim"}));
  cmd->add_option("--speed", o.speed, "playback speed factor (default 1 real, 10 sim)");
  cmd->add_option("--duration", o.duration_s, "play only the first seconds");
  cmd->add_option("--silence-after", o.silence_after_s,
                  "stop the pedal/torque frames after this time (watchdog tests)");
  cmd->add_flag("--quiet", o.quiet, "no summary line");
  return cmd;
}

}  // namespace velbench::app
