// SPDX-License-Identifier: Apache-2.0
// `velbench ecu-sim`: plays the car's side of the CAN bus for velbenchd (issue 6): a drive cycle
// through the street model's driver and powertrain, or a candump log, sent as the car's frames
// (config/can/vehicle.dbc) at the car's rates — VCU_Pedal and VCU_Motor at 100 Hz, VCU_Vehicle
// at 50 Hz. With --clock sim each 10 ms tick ends with a SIM_Clock frame carrying the tick's time,
// which is how the daemon in lockstep knows how far it may run (the last one has EndOfManeuver).
#include "velbench/ecu_sim_command.hpp"
#include "velbench/io/config_path.hpp"

#include <CLI/CLI.hpp>
#include <ctime>

#include <cerrno>
#include <cmath>
#include <memory>
#include <optional>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "velbench/can/can_bus.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/scenario_command.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::app {
namespace {

// Builds frames of one DBC message by signal name (checked once, up front).
class FrameBuilder {
 public:
  FrameBuilder(const io::DbcDatabase& db, const std::string& message) {
    msg_ = db.FindMessage(message);
    if (msg_ == nullptr) throw std::runtime_error(db.source + ": ecu-sim needs message " + message);
  }
  FrameBuilder& Set(const std::string& signal, double value) {
    const io::DbcSignal* s = msg_->FindSignal(signal);
    if (s == nullptr) throw std::runtime_error("message " + msg_->name + " has no signal " + signal);
    s->Encode(value, frame_.data);
    return *this;
  }
  can_frame Take() {
    frame_.can_id = msg_->id | (msg_->extended ? CAN_EFF_FLAG : 0u);
    frame_.len = static_cast<std::uint8_t>(msg_->dlc);
    const can_frame f = frame_;
    frame_ = can_frame{};
    return f;
  }

 private:
  const io::DbcMessage* msg_;
  can_frame frame_{};
};

// Absolute-deadline pacing on CLOCK_MONOTONIC; `speed` > 1 plays faster than real time.
class Pacer {
 public:
  explicit Pacer(double speed) : speed_(speed) { clock_gettime(CLOCK_MONOTONIC, &start_); }
  void WaitUntil(double t_s) const {
    const double wall = t_s / speed_;
    timespec ts = start_;
    const double ns = static_cast<double>(ts.tv_nsec) + std::fmod(wall, 1.0) * 1e9;
    ts.tv_sec += static_cast<time_t>(std::floor(wall)) + static_cast<time_t>(ns / 1e9);
    ts.tv_nsec = static_cast<long>(std::fmod(ns, 1e9));
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }

 private:
  double speed_;
  timespec start_{};
};

}  // namespace

int RunEcuSim(const EcuSimOptions& o) {
  if (o.cycle.empty() == o.log.empty())
    throw std::invalid_argument("ecu-sim: give --cycle NAME|FILE or --log CANDUMP (one)");
  if (o.bus.empty())
    throw std::invalid_argument("ecu-sim: --bus URL is required (e.g. udp:listen=127.0.0.1:5002,peer=127.0.0.1:5001)");
  const bool sim = o.clock == "sim";
  const double speed = o.speed > 0.0 ? o.speed : (sim ? 10.0 : 1.0);
  const io::DbcDatabase dbc = io::LoadDbc(o.dbc.empty() ? io::ConfigPath("can/vehicle.dbc") : o.dbc);
  FrameBuilder pedal(dbc, "VCU_Pedal"), motor(dbc, "VCU_Motor"), car(dbc, "VCU_Vehicle");
  std::optional<FrameBuilder> clock;
  if (sim) clock.emplace(dbc, "SIM_Clock");
  std::unique_ptr<can::CanBus> bus = can::OpenCanBus(o.bus);
  const Pacer pacer(speed);
  long long sent = 0;
  auto send = [&](const can_frame& f) {
    bus->Send(f);
    ++sent;
  };
  auto send_clock = [&](double t, bool last) {
    if (clock) send(clock->Set("SimTimeUs", std::round(t * 1e6)).Set("EndOfManeuver", last ? 1.0 : 0.0).Take());
  };
  double played_s = 0.0;
  bool interrupted = false;

  if (!o.cycle.empty()) {
    // The street model's driver and powertrain make the car's signals.
    const vehicle::VehicleParams v =
        vehicle::LoadVehicle(o.vehicle.empty() ? vehicle::DefaultVehiclePath() : o.vehicle);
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
    for (std::size_t k = 0; k < n; k += every) {
      if (o.stop != nullptr && o.stop->requested()) {
        interrupted = true;
        break;
      }
      const double t = static_cast<double>(k) * trace.step_s;
      pacer.WaitUntil(t);
      const bool silent = o.silence_after_s > 0.0 && t >= o.silence_after_s;
      const double m = trace.powertrain_moment_nm[k];
      const double torque = m >= 0.0 ? m / (ratio * eta) : m * eta / ratio;
      const double motor_rpm = trace.omega_driven_rad_s[k] * ratio * 60.0 / (2.0 * std::numbers::pi);
      if (!silent) {
        send(pedal.Set("AccelPedalPos", 100.0 * trace.pedal[k])
                 .Set("BrakePressure", trace.brake_moment_nm[k] / per_pa / 1e5)
                 .Take());
        send(motor.Set("MotorTorqueReq", torque).Set("MotorTorqueAct", torque).Set("MotorSpeed", motor_rpm).Take());
      }
      if ((k / every) % 2 == 0) send(car.Set("VehicleSpeed", trace.speed_m_s[k] * 3.6).Take());
      send_clock(t, k + every >= n);
      played_s = t;
    }
  } else {
    // A candump log: its frames at their times (relative to the first), the clock every 10 ms.
    const io::CandumpReadResult log = io::ReadCandumpLog(o.log);
    if (log.frames.empty()) throw std::runtime_error(o.log + ": no frames");
    const double t0 = log.frames.front().time_s;
    double next_clock = 0.0;
    for (std::size_t i = 0; i < log.frames.size(); ++i) {
      if (o.stop != nullptr && o.stop->requested()) {
        interrupted = true;
        break;
      }
      const double t = log.frames[i].time_s - t0;
      if (o.duration_s > 0.0 && t > o.duration_s) break;
      while (clock && next_clock < t) {
        send_clock(next_clock, false);
        next_clock += 0.01;
      }
      pacer.WaitUntil(t);
      if (!(o.silence_after_s > 0.0 && t >= o.silence_after_s)) send(can::ToLinuxFrame(log.frames[i]));
      played_s = t;
    }
    send_clock(std::max(next_clock, played_s), true);
    if (log.malformed_lines > 0)
      std::fprintf(stderr, "ecu-sim: %s: %d malformed lines skipped\n", o.log.c_str(), log.malformed_lines);
  }
  if (!o.quiet) {
    std::printf("ecu-sim: %lld frames to %s, %.2f s of %s (%s clock, %gx)%s\n", sent, o.bus.c_str(), played_s,
                o.cycle.empty() ? o.log.c_str() : o.cycle.c_str(), sim ? "simulated" : "real", speed,
                interrupted ? ", INTERRUPTED" : "");
  }
  return interrupted ? kExitInterrupted : 0;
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
