// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/car_can_link.hpp"

#include <stdexcept>
#include <vector>

namespace velbench::daemon {
namespace {

// In the order of CarCanLink::Signal.
std::vector<can::SignalName> SignalNames() {
  return {{"VCU_Pedal", "AccelPedalPos"},  {"VCU_Pedal", "BrakePressure"}, {"VCU_Motor", "MotorTorqueReq"},
          {"VCU_Motor", "MotorTorqueAct"}, {"VCU_Motor", "MotorSpeed"},    {"VCU_Vehicle", "VehicleSpeed"}};
}

bool IsLogUrl(const std::string& url) { return url.rfind("log:", 0) == 0; }

}  // namespace

CarCanLink::CarCanLink(const io::DbcDatabase& dbc, const CarCanLinkOptions& options)
    : dbc_(dbc),
      mailbox_(dbc_, SignalNames()),
      torque_(dbc_, "BENCH_TorqueCmd"),
      torque_signal_(&torque_.RequireSignal("DriveTorqueCmd")),
      clock_(can::LockstepClock::Find(dbc_)),
      o_(options),
      from_log_(IsLogUrl(options.url)) {
  torque_.UseRollingCounter("Counter");
  if (o_.lockstep && !from_log_ && clock_.time_us == nullptr) {
    throw std::runtime_error(dbc_.source + ": --clock sim on a live bus needs the SIM_Clock message with SimTimeUs");
  }
  bus_ = can::OpenCanBus(o_.url);
}

CarCanLink::~CarCanLink() { Stop(); }

void CarCanLink::Start() {
  sender_.emplace(*bus_);
  if (o_.lockstep) {
    lockstep_input_.emplace(*bus_, clock_,
                            can::LockstepInputOptions{.from_log = from_log_, .idle_timeout_s = o_.idle_timeout_s});
  } else {
    receiver_.emplace(*bus_);
  }
  t0_mono_s_ = can::MonotonicSeconds();
}

void CarCanLink::Stop() {
  if (receiver_) receiver_->Stop();
  if (sender_) sender_->Stop();
}

void CarCanLink::Apply(const can_frame& f, double stamp) {
  mailbox_.Update(f, stamp);
  ++frames_;
}

CarCanLink::InputState CarCanLink::Receive(double t_s, double max_wait_s) {
  if (lockstep_input_) {
    using P = can::LockstepInput::Progress;
    const P p = lockstep_input_->Poll(t_s, max_wait_s, [this](const can_frame& f, double stamp) { Apply(f, stamp); });
    if (p == P::kWaiting) return InputState::kWaiting;
    now_s_ = t_s;
    return p == P::kEnded ? InputState::kEnded : InputState::kReady;
  }
  now_s_ = can::MonotonicSeconds() - t0_mono_s_;
  std::array<can::TimedFrame, 64> rx;
  for (int n = receiver_->Drain(rx.data(), 64); n > 0; n = receiver_->Drain(rx.data(), 64)) {
    for (int i = 0; i < n; ++i) {
      Apply(rx[static_cast<std::size_t>(i)].frame, rx[static_cast<std::size_t>(i)].time_s - t0_mono_s_);
    }
  }
  return InputState::kReady;
}

void CarCanLink::Idle(double t_s) {
  if (lockstep_input_) {
    lockstep_input_->Discard();
    return;
  }
  Receive(t_s);
}

void CarCanLink::RestartManeuver() {
  if (lockstep_input_) lockstep_input_->Restart();
  mailbox_.Clear();
}

double CarCanLink::Age(int signal) const {
  const can::SignalSample& s = mailbox_[static_cast<std::size_t>(signal)];
  return s.valid || s.clamped ? now_s_ - s.time_s : CarInputs::kNever;
}

CarInputs CarCanLink::Inputs() const {
  CarInputs in;
  in.accel_pedal_pct = mailbox_[kPedal].value;
  in.brake_pressure_bar = mailbox_[kBrakePressure].value;
  in.motor_torque_req_nm = mailbox_[kTorqueReq].value;
  in.pedal_age_s = Age(kPedal);
  in.brake_age_s = Age(kBrakePressure);
  in.torque_req_age_s = Age(kTorqueReq);
  return in;
}

void CarCanLink::SendTorque(double motor_moment_nm) {
  sender_->Post(torque_.Set(*torque_signal_, motor_moment_nm).Take());  // the send system call: the sender thread
  ++torque_sent_;
}

telemetry::CanInputs CarCanLink::CanInputsMessage(std::int64_t utime, bool watchdog_tripped) const {
  telemetry::CanInputs ci;
  ci.utime = utime;
  ci.accel_pedal_pct = mailbox_[kPedal].value;
  ci.brake_pressure_bar = mailbox_[kBrakePressure].value;
  ci.motor_torque_req_nm = mailbox_[kTorqueReq].value;
  ci.motor_torque_act_nm = mailbox_[kTorqueAct].value;
  ci.motor_speed_rpm = mailbox_[kMotorSpeed].value;
  ci.vehicle_speed_kmh = mailbox_[kVehicleSpeed].value;
  for (int i = 0; i < kSignalCount; ++i) ci.age_s[static_cast<std::size_t>(i)] = Age(i);
  ci.frames = frames_;
  ci.malformed = malformed();
  ci.out_of_range = out_of_range();
  ci.watchdog_tripped = watchdog_tripped;
  return ci;
}

const char* CarCanLink::input_end_reason() const {
  if (!lockstep_input_) return "";
  return lockstep_input_->end_of_maneuver() ? "end of maneuver (SIM_Clock)"
         : lockstep_input_->idle_timeout()  ? "CAN input ended (no frames)"
                                            : "end of the CAN log";
}

long long CarCanLink::malformed() const { return mailbox_.malformed() + bus_->malformed(); }
long long CarCanLink::out_of_range() const { return mailbox_.out_of_range() + mailbox_.nan_count(); }

}  // namespace velbench::daemon
