// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench daemon's end of the car's CAN bus (config/can/vehicle.dbc, docs/daemon.md): the car's
// frames in, decoded into BenchCore's CarInputs, and the BENCH_TorqueCmd frame out. Two ways in:
// live, where a CanReceiver thread queues what arrives and each period takes what is there; or
// in lockstep with the sender's simulated time (can/lockstep_input.hpp: the SIM_Clock frames of
// `velbench ecu-sim --clock sim`, or a candump log's frame times), where each period waits until
// the sender has reached it. The torque command goes through a CanSender thread, so the loop never
// makes the send system call. velbenchd runs it; another front end on the car's bus can too.
//
// Usage:
//   CarCanLink link(dbc, {.url = "udp:listen=..,peer=..", .lockstep = true});  // checks the DBC, opens the bus
//   link.Start();                                 // the receiver/sender threads (after the affinity is set)
//   // every period (no allocation, no lock; live: no system call):
//   if (link.Receive(t_s) == CarCanLink::InputState::kEnded) ... link.input_end_reason()
//   core.Step(link.Inputs());
//   link.SendTorque(core.state().torque_command_nm / ratio);   // at the motor shaft, as the DBC has it
//   publisher.Post(link.CanInputsMessage(utime, core.state().watchdog_tripped));
//   link.Stop();                                  // after the loop: sends what is queued, joins
//
// Ages: a signal's age is now_s() minus the time of its last frame, +inf before the first; now_s()
// is t_s in lockstep and the monotonic seconds since Start() live (frames are stamped alike).

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "velbench/can/can_bus.hpp"
#include "velbench/can/can_receiver.hpp"
#include "velbench/can/can_sender.hpp"
#include "velbench/can/frame_encoder.hpp"
#include "velbench/can/lockstep_input.hpp"
#include "velbench/daemon/bench_core.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/telemetry/messages.hpp"

namespace velbench::daemon {

struct CarCanLinkOptions {
  std::string url;              ///< can::OpenCanBus URL
  bool lockstep = false;        ///< simulated clock: frames are applied at the sender's time
  double idle_timeout_s = 5.0;  ///< lockstep: wall seconds without any frame end the input
};

class CarCanLink {
 public:
  /// The signals read, in the order of CanInputs::age_s (config/can/vehicle.dbc).
  enum Signal { kPedal, kBrakePressure, kTorqueReq, kTorqueAct, kMotorSpeed, kVehicleSpeed, kSignalCount };

  /// Looks the signals and BENCH_TorqueCmd up in `dbc` (throws can::SignalLookupError or
  /// std::runtime_error naming what is missing; lockstep on a live bus also needs SIM_Clock with
  /// SimTimeUs), then opens the bus (can::CanBusError). No thread runs yet.
  CarCanLink(const io::DbcDatabase& dbc, const CarCanLinkOptions& options);
  CarCanLink(const CarCanLink&) = delete;
  CarCanLink& operator=(const CarCanLink&) = delete;
  ~CarCanLink();

  /// Starts the sender thread, and live the receiver thread; the live clock starts here.
  void Start();
  /// Ends both threads (the sender sends what is queued first); idempotent.
  void Stop();

  enum class InputState { kReady, kWaiting, kEnded };
  /// The frames of the period at t_s into the signals: kReady; kEnded once the lockstep input
  /// has ended before t_s (the live input never ends); kWaiting when in lockstep the sender has
  /// not reached t_s within `max_wait_s` wall seconds (nothing applied: call again for t_s).
  InputState Receive(double t_s, double max_wait_s = std::numeric_limits<double>::infinity());
  /// The next maneuver begins: in lockstep the sender's time restarts at 0 (the next `ecu-sim
  /// --clock sim` run) and the signals are forgotten (their ages +inf: the watchdog waits for the
  /// car's first pedal frame again); live, only the signals are forgotten. Loop thread.
  void RestartManeuver();
  /// A period without a maneuver: live, the frames update the signals as in Receive; in
  /// lockstep, what the bus has is dropped (nothing waits for a sender). Never blocks.
  void Idle(double t_s);
  /// The signals with their ages at now_s(), as BenchCore reads them.
  CarInputs Inputs() const;
  /// Queues DriveTorqueCmd = `motor_moment_nm` (with the rolling Counter, if the DBC has it).
  void SendTorque(double motor_moment_nm);

  /// The can_inputs message of this period.
  telemetry::CanInputs CanInputsMessage(std::int64_t utime, bool watchdog_tripped) const;
  /// Why Receive returned false: "end of maneuver (SIM_Clock)", "CAN input ended (no frames)" or
  /// "end of the CAN log".
  const char* input_end_reason() const;

  double now_s() const { return now_s_; }
  long long frames() const { return frames_; }  ///< frames applied to the signals
  long long malformed() const;                  ///< the bus's and the decoder's
  long long out_of_range() const;               ///< clamped or NaN values
  long long torque_commands_sent() const { return torque_sent_; }

 private:
  void Apply(const can_frame& f, double stamp);
  double Age(int signal) const;

  io::DbcDatabase dbc_;  // a copy: clock_ points into it
  can::SignalMailbox mailbox_;
  can::FrameEncoder torque_;
  const io::DbcSignal* torque_signal_;
  can::LockstepClock clock_;
  CarCanLinkOptions o_;
  bool from_log_;
  std::unique_ptr<can::CanBus> bus_;
  std::optional<can::LockstepInput> lockstep_input_;
  std::optional<can::CanReceiver> receiver_;
  std::optional<can::CanSender> sender_;
  double t0_mono_s_ = 0.0, now_s_ = 0.0;
  long long frames_ = 0, torque_sent_ = 0;
};

}  // namespace velbench::daemon
