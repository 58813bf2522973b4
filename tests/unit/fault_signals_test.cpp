// SPDX-License-Identifier: Apache-2.0
// Fault injection at the bench's signals (issue 17 item 5), table-driven: every CAN signal the
// daemon reads (config/can/vehicle.dbc) at the extreme raw values of its bits, NaN and +-inf (a
// database whose scale makes them: the DBC's signals are integers and SIG_VALTYPE_ is rejected,
// so no float comes over the wire), and every drive measurement (bench::SideMeasurement) at NaN,
// +-inf and beyond bench::MeasurementRange. Expected: CAN values clamped into the DBC's range and
// counted; a bad measurement trips the safe state in its period with kImplausibleMeasurement,
// goes on clamped, and no NaN reaches a published message (state, energy, controller status,
// can_inputs) or the run's figures. Lockstep: simulated time only.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/core/monotonic_clock.hpp"
#include "velbench/drive/process_image.hpp"
#include "velbench/drive/udp_drive_bench.hpp"
#include "velbench/drive/udp_link.hpp"
#include "velbench/can/can_receiver.hpp"
#include "velbench/can/frame_encoder.hpp"
#include "velbench/daemon/bench_core.hpp"
#include "velbench/daemon/car_can_link.hpp"
#include "velbench/daemon/daemon_run.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_loop.hpp"
#include "velbench/telemetry/snapshot_messages.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

namespace velbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Source(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }
const io::DbcDatabase& VehicleDbc() {
  static const io::DbcDatabase db = io::LoadDbc(Source("config/can/vehicle.dbc"));
  return db;
}
loop::BenchSetup DefaultSetup() {
  return loop::BenchSetup::FromConfig(loop::LoadBenchConfig(Source("config/bench/default.yaml")));
}
const vehicle::VehicleParams& Car() {
  static const vehicle::VehicleParams car =
      vehicle::LoadVehicleConfig(Source("config/vehicles/a_class_research_ev.yaml"));
  return car;
}

// Every double of the messages a period publishes is finite (the ages: finite or +inf, "never").
::testing::AssertionResult NoNaNPublished(const daemon::BenchCore& core, const telemetry::CanInputs* in = nullptr) {
  const telemetry::BenchState b = telemetry::ToBenchState(core.snapshot());
  const telemetry::EnergyState e = telemetry::ToEnergyState(core.snapshot());
  const telemetry::ControllerStatus c = daemon::ControllerStatusMessage(core, 0, 2500.0);
  std::vector<double> v = {b.drive_moment_ref_nm,
                           b.drive_moment_nm,
                           b.brake_moment_nm,
                           b.vehicle_speed_m_s,
                           b.pedal,
                           e.soc,
                           e.battery_voltage_v,
                           e.battery_current_a,
                           e.battery_power_w,
                           e.energy_j,
                           e.mech_power_w,
                           e.distance_m,
                           c.moment_integral_nms,
                           core.SpeedRmse(0),
                           core.SpeedRmse(1),
                           core.MomentRmse(),
                           core.state().distance_m,
                           core.state().torque_command_nm};
  for (std::size_t i = 0; i < 2; ++i) {
    v.insert(v.end(), {b.omega_ref_rad_s[i], b.omega_hub_rad_s[i], b.omega_machine_rad_s[i], b.machine_moment_nm[i],
                       b.hub_moment_nm[i], c.integrator_state[i], c.observer_speed_rad_s[i]});
  }
  if (in != nullptr) {
    v.insert(v.end(), {in->accel_pedal_pct, in->brake_pressure_bar, in->motor_torque_req_nm, in->motor_torque_act_nm,
                       in->motor_speed_rpm, in->vehicle_speed_kmh});
    for (double age : in->age_s) {
      if (std::isnan(age)) return ::testing::AssertionFailure() << "a NaN age in can_inputs";
    }
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return ::testing::AssertionFailure() << "value " << i << " is " << v[i];
  }
  return ::testing::AssertionSuccess();
}

// --- CAN signals ---------------------------------------------------------------------------

// One signal of vehicle.dbc at a value whose raw bits are the extreme of the signal's range
// (FrameEncoder clamps to the raw range: 1e9 writes raw 0xFFFF, -1e9 raw -32768).
struct CanCase {
  daemon::CarCanLink::Signal signal;
  const char* message;
  const char* name;
  double sent;      ///< the physical value given to the encoder
  double expected;  ///< what the daemon reads: the DBC's bound
};

const std::vector<CanCase>& CanCases() {
  using S = daemon::CarCanLink::Signal;
  static const std::vector<CanCase> cases = {
      {S::kPedal, "VCU_Pedal", "AccelPedalPos", 1e9, 100.0},  // raw 0xFFFF: 6553.5 %
      {S::kBrakePressure, "VCU_Pedal", "BrakePressure", 1e9, 200.0},
      {S::kTorqueReq, "VCU_Motor", "MotorTorqueReq", 1e9, 1000.0},  // raw 32767: 3276.7 N*m
      {S::kTorqueReq, "VCU_Motor", "MotorTorqueReq", -1e9, -1000.0},
      {S::kTorqueAct, "VCU_Motor", "MotorTorqueAct", 1e9, 1000.0},
      {S::kTorqueAct, "VCU_Motor", "MotorTorqueAct", -1e9, -1000.0},
      {S::kMotorSpeed, "VCU_Motor", "MotorSpeed", 1e9, 20000.0},  // raw 32767 rpm
      {S::kMotorSpeed, "VCU_Motor", "MotorSpeed", -1e9, -20000.0},
      {S::kVehicleSpeed, "VCU_Vehicle", "VehicleSpeed", 1e9, 300.0},  // raw 0xFFFF: 655.35 km/h
  };
  return cases;
}

// A candump log of the car at 100 Hz for `seconds`: pedal 20 %, motor torque 50 N*m, speeds
// small; from `bad_from_s` on, the case's signal at its extreme.
std::string WriteCarLog(const CanCase& c, double seconds, double bad_from_s, const std::string& path) {
  can::FrameEncoder pedal(VehicleDbc(), "VCU_Pedal"), motor(VehicleDbc(), "VCU_Motor"),
      car(VehicleDbc(), "VCU_Vehicle");
  std::ofstream out(path);
  for (int k = 0; k * 0.01 <= seconds + 1e-9; ++k) {
    const double t = k * 0.01;
    const bool bad = t >= bad_from_s - 1e-9;
    const auto value = [&](const char* msg, const char* sig, double good) {
      return bad && std::string(msg) == c.message && std::string(sig) == c.name ? c.sent : good;
    };
    const can_frame frames[] = {pedal.Set("AccelPedalPos", value("VCU_Pedal", "AccelPedalPos", 20.0))
                                    .Set("BrakePressure", value("VCU_Pedal", "BrakePressure", 0.0))
                                    .Take(),
                                motor.Set("MotorTorqueReq", value("VCU_Motor", "MotorTorqueReq", 50.0))
                                    .Set("MotorTorqueAct", value("VCU_Motor", "MotorTorqueAct", 50.0))
                                    .Set("MotorSpeed", value("VCU_Motor", "MotorSpeed", 300.0))
                                    .Take(),
                                car.Set("VehicleSpeed", value("VCU_Vehicle", "VehicleSpeed", 10.0)).Take()};
    for (const can_frame& f : frames) out << io::FormatCandumpLine(can::FromLinuxFrame(f, t), "can0") << '\n';
  }
  return path;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_fault_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// The daemon's path in lockstep: the car's log through CarCanLink into BenchCore on the simulated
// bench, 0.5 s clean, then 0.5 s with the signal at its extreme.
TEST(FaultSignals, CanSignalsAtTheirExtremesAreClampedAndCounted) {
  for (const CanCase& c : CanCases()) {
    SCOPED_TRACE(std::string(c.name) + " sent as " + std::to_string(c.sent));
    const std::string log = WriteCarLog(c, 1.0, 0.5, TempPath("can.log"));
    daemon::CarCanLink link(VehicleDbc(), {.url = "log:" + log + "?fast", .lockstep = true});
    link.Start();
    const loop::BenchSetup setup = DefaultSetup();
    bench::SimulatedTwoWheelBench hw(setup.bench);
    ASSERT_TRUE(hw.Configure() && hw.Activate());
    daemon::BenchCore core(setup, Car(), hw, {});
    long long bad_frames = 0;
    for (long long k = 0; k < 10000; ++k) {
      const double t = static_cast<double>(k) * setup.step_s;
      ASSERT_NE(link.Receive(t), daemon::CarCanLink::InputState::kWaiting);
      core.Step(link.Inputs());
      if (k % 100 == 0 && t >= 0.5 - 1e-9) ++bad_frames;  // one frame of the message per 10 ms
      const telemetry::CanInputs in = link.CanInputsMessage(0, core.state().watchdog_tripped);
      ASSERT_TRUE(NoNaNPublished(core, &in)) << "period " << k;
    }
    link.Stop();
    const telemetry::CanInputs in = link.CanInputsMessage(0, false);
    const double read[] = {in.accel_pedal_pct,     in.brake_pressure_bar, in.motor_torque_req_nm,
                           in.motor_torque_act_nm, in.motor_speed_rpm,    in.vehicle_speed_kmh};
    EXPECT_EQ(read[c.signal], c.expected);
    // VCU_Vehicle comes every 10 ms in this log, as the others (ecu-sim sends it at 50 Hz).
    EXPECT_EQ(in.out_of_range, bad_frames);
    EXPECT_EQ(link.malformed(), 0);
    EXPECT_FALSE(core.state().watchdog_tripped);
    std::filesystem::remove(log);
  }
}

io::DbcSignal& MutableSignal(io::DbcDatabase& db, const std::string& message, const std::string& signal) {
  for (io::DbcMessage& m : db.messages) {
    for (io::DbcSignal& s : m.signals) {
      if (m.name == message && s.name == signal) return s;
    }
  }
  throw std::logic_error("no " + message + "." + signal);
}

// NaN and +-inf can only come from the scale of a database built by hand (or a DBC with a
// non-finite factor): each read signal of vehicle.dbc with such a scale. Each becomes the in-range
// value nearest 0 (NaN counted in nan_count, +-inf in out_of_range).
TEST(FaultSignals, NonFiniteDecodedValuesAreSubstitutedAndCounted) {
  struct Case {
    double factor;  // applied to a raw value of 1
    bool nan;
  };
  const Case values[] = {{kNaN, true}, {kInf, false}, {-kInf, false}};
  const char* const read[][2] = {{"VCU_Pedal", "AccelPedalPos"},  {"VCU_Pedal", "BrakePressure"},
                                 {"VCU_Motor", "MotorTorqueReq"}, {"VCU_Motor", "MotorTorqueAct"},
                                 {"VCU_Motor", "MotorSpeed"},     {"VCU_Vehicle", "VehicleSpeed"}};
  for (const auto& [message, signal] : read) {
    for (const Case& v : values) {
      SCOPED_TRACE(std::string(signal) + " with factor " + std::to_string(v.factor));
      const io::DbcSignal& sig = *VehicleDbc().FindMessage(message)->FindSignal(signal);
      const double lo = sig.minimum, hi = sig.maximum;
      can_frame f{};
      f.can_id = VehicleDbc().FindMessage(message)->id;
      f.len = 8;
      sig.Encode(sig.factor, f.data);  // raw 1
      can::SignalMailbox good(VehicleDbc(), {{message, signal}});
      good.Update(f, 0.0);
      ASSERT_TRUE(good[0].valid);
      io::DbcDatabase db = VehicleDbc();
      MutableSignal(db, message, signal).factor = v.factor;
      can::SignalMailbox bad(db, {{message, signal}});
      bad.Update(f, 1.0);
      EXPECT_FALSE(bad[0].valid);
      EXPECT_TRUE(bad[0].clamped);
      // An infinite scale makes the clamp's slack (a millionth of the scale) infinite too: +-inf
      // then takes the neutral value like NaN (counted as out of range), not the bound.
      EXPECT_EQ(bad[0].value, std::clamp(0.0, lo, hi));
      EXPECT_EQ(bad.nan_count(), v.nan ? 1 : 0);
      EXPECT_EQ(bad.out_of_range(), v.nan ? 0 : 1);
    }
  }
}

// --- drive measurements --------------------------------------------------------------------

// The simulated bench whose measurement `field` of `side` reads `value` from period `from` on
// (a drive or sensor gone bad and staying so), as any backend might deliver it.
class FaultyBench final : public bench::BenchHardware {
 public:
  FaultyBench(const bench::TwoWheelParams& p, int side, double bench::SideMeasurement::*field, double value,
              long long from)
      : sim_(p), side_(side), field_(field), value_(value), from_(from) {}
  bool Configure() override { return sim_.Configure(); }
  bool Activate() override { return sim_.Activate(); }
  void Deactivate() override { sim_.Deactivate(); }
  bench::HardwareState state() const override { return sim_.state(); }
  const std::string& error() const override { return sim_.error(); }
  void Read(bench::BenchMeasurements& out) override {
    sim_.Read(out);
    if (reads_++ >= from_) out.side[static_cast<std::size_t>(side_)].*field_ = value_;
  }
  void Write(const bench::BenchCommands& c) override { sim_.Write(c); }

 private:
  bench::SimulatedTwoWheelBench sim_;
  int side_;
  double bench::SideMeasurement::*field_;
  double value_;
  long long from_, reads_ = 0;
};

struct Field {
  double bench::SideMeasurement::*member;
  const char* name;
  double out_of_range;  ///< finite, beyond MeasurementRange (default bench)
};

const std::vector<Field>& Fields() {
  using M = bench::SideMeasurement;
  static const std::vector<Field> fields = {
      {&M::encoder_speed_rad_s, "encoder_speed_rad_s", 1e6},
      {&M::machine_speed_rad_s, "machine_speed_rad_s", -1e6},
      {&M::hub_speed_rad_s, "hub_speed_rad_s", 1e6},
      {&M::side_shaft_speed_rad_s, "side_shaft_speed_rad_s", 1e6},
      {&M::hub_moment_nm, "hub_moment_nm", 1e7},
      {&M::machine_moment_nm, "machine_moment_nm", -1e7},
  };
  return fields;
}

// Every measurement of each side at NaN, +inf, -inf and beyond the range, from 0.3 s into a
// pedal-driven run: the safe state in that very period (kImplausibleMeasurement, the field
// named), the machines at zero within 0.1 s, the value published clamped (NaN as 0), and no NaN in
// any message or figure of the run.
TEST(FaultSignals, BadDriveMeasurementsTripTheSafeStateAndPublishNoNaN) {
  const loop::BenchSetup setup = DefaultSetup();
  const bench::MeasurementRange range = bench::MeasurementRange::For(setup.safety);
  constexpr long long kFrom = 3000, kPeriods = 4500;
  for (const Field& f : Fields()) {
    const double limit =
        std::string(f.name).find("moment") != std::string::npos ? range.max_abs_moment_nm : range.max_abs_speed_rad_s;
    for (const double value : {kNaN, kInf, -kInf, f.out_of_range}) {
      for (int side = 0; side < 2; ++side) {
        SCOPED_TRACE(std::string(f.name) + "[" + std::to_string(side) + "] = " + std::to_string(value));
        FaultyBench hw(setup.bench, side, f.member, value, kFrom);
        ASSERT_TRUE(hw.Configure() && hw.Activate());
        daemon::BenchCore core(setup, Car(), hw, {});
        daemon::CarInputs in;
        in.accel_pedal_pct = 30.0;
        in.pedal_age_s = in.brake_age_s = 0.001;
        for (long long k = 0; k < kPeriods; ++k) {
          core.Step(in);
          ASSERT_TRUE(NoNaNPublished(core)) << "period " << k;
          ASSERT_EQ(core.tripped(), k >= kFrom) << "period " << k;
        }
        EXPECT_EQ(core.snapshot().trip_reason, bench::TripReason::kImplausibleMeasurement);
        EXPECT_STREQ(daemon::TripReasonText(core), "implausible measurement");
        EXPECT_STREQ(daemon::ExitReasonText(core, "end"), "safe state: safety trip");
        EXPECT_TRUE(core.faulted());
        EXPECT_TRUE(core.ramped_down());  // 1500 periods after the trip: 0.15 s, the ramp takes 0.1 s
        const double published = core.snapshot().measured.side[static_cast<std::size_t>(side)].*f.member;
        EXPECT_EQ(published, std::isnan(value) ? 0.0 : std::clamp(value, -limit, limit));
      }
    }
  }
}

// The loop names the first bad measurement (as measured), in BenchLoop, the replay's and the
// scenarios' step too.
TEST(FaultSignals, TheLoopNamesTheFirstImplausibleMeasurement) {
  const loop::BenchSetup setup = DefaultSetup();
  FaultyBench hw(setup.bench, 1, &bench::SideMeasurement::hub_moment_nm, kNaN, 10);
  ASSERT_TRUE(hw.Configure() && hw.Activate());
  loop::BenchLoop loop(setup, hw, {.vehicle = &Car()});
  loop::LoopReferences r;
  for (int k = 0; k < 20; ++k) loop.Step(r);
  EXPECT_EQ(loop.monitor().trip_step(), 10);
  EXPECT_EQ(loop.bad_measurement().side, 1);
  EXPECT_STREQ(loop.bad_measurement().field, "hub_moment_nm");
  EXPECT_TRUE(std::isnan(loop.bad_measurement().value));
  EXPECT_STREQ(bench::ToString(bench::TripReason::kImplausibleMeasurement), "implausible measurement");
}

// Within the range nothing is clamped or tripped by the check (a measurement just inside it).
TEST(FaultSignals, MeasurementsWithinTheRangePassUnchanged) {
  const bench::MeasurementRange range = bench::MeasurementRange::For(DefaultSetup().safety);
  bench::BenchMeasurements m;
  m.side[0].hub_speed_rad_s = range.max_abs_speed_rad_s;
  m.side[1].machine_moment_nm = -range.max_abs_moment_nm;
  EXPECT_TRUE(range.Holds(m));
  const bench::BenchMeasurements before = m;
  EXPECT_EQ(range.Clamp(m).side, -1);
  EXPECT_EQ(m.side[0].hub_speed_rad_s, before.side[0].hub_speed_rad_s);
  EXPECT_EQ(m.side[1].machine_moment_nm, before.side[1].machine_moment_nm);
  m.side[1].machine_moment_nm = std::nextafter(-range.max_abs_moment_nm, -kInf);
  EXPECT_FALSE(range.Holds(m));
}

// --- drive measurements over the UDP drive backend (drive/, docs/drive-protocol.md) ----------

// Two loopback ports free a moment ago (held together so that they differ).
std::pair<int, int> FreePorts() {
  std::array<int, 2> fd{}, port{};
  for (std::size_t i = 0; i < 2; ++i) {
    fd[i] = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd[i], reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ::getsockname(fd[i], reinterpret_cast<sockaddr*>(&a), &len);
    port[i] = ntohs(a.sin_port);
  }
  ::close(fd[0]);
  ::close(fd[1]);
  return {port[0], port[1]};
}

// Drives written from docs/drive-protocol.md in a thread: every command frame answered with a
// status frame (ready; enabled while the enable bit is set; every speed 10 rad/s, no moment),
// the left drive's `field` at `value` in the answers to the cyclic frames from the `from`-th on.
class BadValueDrives {
 public:
  BadValueDrives(const std::string& listen, const std::string& peer, double drive::SideStatus::*field, double value,
                 long long from)
      : link_(listen, peer), thread_([this, field, value, from] { Serve(field, value, from); }) {}
  ~BadValueDrives() {
    stop_.store(true);
    thread_.join();
  }
  BadValueDrives(const BadValueDrives&) = delete;
  BadValueDrives& operator=(const BadValueDrives&) = delete;

 private:
  void Serve(double drive::SideStatus::*field, double value, long long from) {
    std::array<std::uint8_t, drive::kMaxFrameBytes> in{};
    std::array<std::uint8_t, drive::kStatusFrameBytes> out{};
    long long cyclic = 0;
    std::uint32_t seq = 0;
    while (!stop_.load()) {
      if (!link_.WaitReadable(core::MonotonicSeconds() + 0.005)) continue;
      bool from_peer = false;
      const long n = link_.Receive(in.data(), in.size(), from_peer);
      drive::CommandFrame c;
      if (n < 0 || drive::DecodeCommand(in.data(), static_cast<std::size_t>(n), c) != drive::DecodeError::kNone)
        continue;
      drive::StatusFrame st;
      st.seq = ++seq;
      st.command_seq = c.seq;
      st.t_us = c.t_us;
      for (drive::SideStatus& d : st.side) {
        d.status = static_cast<std::uint16_t>(drive::kStatusReady |
                                              ((c.control & drive::kControlEnable) != 0 ? drive::kStatusEnabled : 0));
        d.encoder_speed_rad_s = d.machine_speed_rad_s = d.hub_speed_rad_s = d.side_shaft_speed_rad_s = 10.0;
      }
      const bool is_cyclic = (c.control & (drive::kControlConnect | drive::kControlKeepAlive)) == 0;
      if (is_cyclic && cyclic++ >= from) st.side[0].*field = value;
      drive::EncodeStatus(st, out.data());
      link_.Send(out.data(), out.size());
    }
  }
  drive::UdpLink link_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Each status field of the left drive at NaN, +-inf (the frame is malformed: counted by reason,
// its values unused; the last good ones are held; more than max_missed such periods in a row are
// a drive fault) and beyond MeasurementRange (a well-formed frame: the loop trips on it at once).
TEST(FaultSignals, BadDriveStatusValuesOverUdpAreCountedHeldOrTrip) {
  using D = drive::SideStatus;
  const struct {
    double D::*member;
    double bench::SideMeasurement::*measured;
    const char* name;
    double out_of_range;
  } fields[] = {
      {&D::encoder_speed_rad_s, &bench::SideMeasurement::encoder_speed_rad_s, "encoder speed", 1e6},
      {&D::machine_speed_rad_s, &bench::SideMeasurement::machine_speed_rad_s, "machine speed", -1e6},
      {&D::hub_speed_rad_s, &bench::SideMeasurement::hub_speed_rad_s, "hub speed", 1e6},
      {&D::side_shaft_speed_rad_s, &bench::SideMeasurement::side_shaft_speed_rad_s, "side-shaft speed", 1e6},
      {&D::hub_moment_nm, &bench::SideMeasurement::hub_moment_nm, "hub moment", 1e7},
      {&D::machine_moment_nm, &bench::SideMeasurement::machine_moment_nm, "machine moment", -1e7},
  };
  const loop::BenchSetup setup = DefaultSetup();
  constexpr long long kFrom = 20;
  for (const auto& f : fields) {
    for (const double value : {kNaN, kInf, -kInf, f.out_of_range}) {
      SCOPED_TRACE(std::string(f.name) + " = " + std::to_string(value));
      const auto [a, b] = FreePorts();
      drive::UdpDriveOptions o{.listen = "127.0.0.1:" + std::to_string(a),
                               .peer = "127.0.0.1:" + std::to_string(b),
                               .lockstep = true,
                               .delay_cycles = 0,
                               .max_missed_cycles = 3,
                               .lockstep_timeout_s = 0.02};
      BadValueDrives drives(o.peer, o.listen, f.member, value, kFrom);
      drive::UdpDriveBench udp(o);
      ASSERT_TRUE(udp.Configure()) << udp.error();
      ASSERT_TRUE(udp.Activate()) << udp.error();
      loop::BenchLoop loop(setup, udp, {.vehicle = &Car()});
      loop::LoopReferences r;
      r.omega_ref_rad_s = {10.0, 10.0};
      for (long long k = 0; k < kFrom + 10; ++k) {
        const loop::BenchSnapshot& s = loop.Step(r);
        const telemetry::BenchState st = telemetry::ToBenchState(s);
        const telemetry::EnergyState e = telemetry::ToEnergyState(s);
        for (double v : {st.omega_hub_rad_s[0], st.omega_machine_rad_s[0], st.hub_moment_nm[0], st.machine_moment_nm[0],
                         st.drive_moment_nm, e.mech_power_w, e.energy_j, e.battery_current_a,
                         loop.controller().speed_controller(0).integrator_state()}) {
          ASSERT_TRUE(std::isfinite(v)) << "period " << k;
        }
      }
      const drive::UdpDriveStats stats = udp.stats();
      if (std::isfinite(value)) {
        // Period kFrom + 1 uses the answer to cyclic frame kFrom.
        EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kImplausibleMeasurement);
        EXPECT_EQ(loop.monitor().trip_step(), kFrom + 1);
        EXPECT_EQ(loop.bad_measurement().value, value);
        EXPECT_EQ(stats.malformed, 0);
      } else {
        EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kDriveFault);
        EXPECT_EQ(loop.monitor().trip_step(), kFrom + 1 + o.max_missed_cycles);
        EXPECT_GE(stats.decode.of(drive::DecodeError::kNonFinite), o.max_missed_cycles + 1);
        EXPECT_EQ(stats.malformed, stats.decode.of(drive::DecodeError::kNonFinite));
        EXPECT_EQ(loop.snapshot().measured.side[0].*f.measured,
                  f.member == &D::hub_moment_nm || f.member == &D::machine_moment_nm ? 0.0 : 10.0);  // held
      }
    }
  }
}

}  // namespace
}  // namespace velbench
