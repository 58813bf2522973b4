// SPDX-License-Identifier: Apache-2.0
// The frame encoder (can/frame_encoder.hpp): what it encodes decodes back through the DBC, the
// rolling counter counts 0..15 and wraps, each frame starts empty, 29-bit ids get CAN_EFF_FLAG,
// and a message or signal the DBC lacks is named in the error.
#include "velbench/can/frame_encoder.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "velbench/io/dbc.hpp"

namespace velbench::can {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

const io::DbcDatabase& VehicleDbc() {
  static const io::DbcDatabase db = io::LoadDbc(SourcePath("config/can/vehicle.dbc"));
  return db;
}

double Decode(const can_frame& f, const char* message, const char* signal) {
  return VehicleDbc().FindMessage(message)->FindSignal(signal)->Decode(f.data, f.len);
}

TEST(FrameEncoder, EncodesSignalsThatTheDbcDecodesBack) {
  FrameEncoder motor(VehicleDbc(), "VCU_Motor");
  const can_frame f = motor.Set("MotorTorqueReq", -123.4).Set("MotorTorqueAct", 56.7).Set("MotorSpeed", -4321).Take();
  EXPECT_EQ(f.can_id, 0x110u);  // 272, an 11-bit id
  EXPECT_EQ(f.len, 8);
  EXPECT_NEAR(Decode(f, "VCU_Motor", "MotorTorqueReq"), -123.4, 1e-9);
  EXPECT_NEAR(Decode(f, "VCU_Motor", "MotorTorqueAct"), 56.7, 1e-9);
  EXPECT_DOUBLE_EQ(Decode(f, "VCU_Motor", "MotorSpeed"), -4321.0);
}

TEST(FrameEncoder, TheRollingCounterCountsAndWrapsAndEachFrameStartsEmpty) {
  FrameEncoder torque(VehicleDbc(), "BENCH_TorqueCmd");
  const io::DbcSignal& cmd = torque.RequireSignal("DriveTorqueCmd");
  ASSERT_TRUE(torque.UseRollingCounter("Counter"));
  for (int k = 0; k < 20; ++k) {
    const can_frame f = torque.Set(cmd, -250.5 + k).Take();
    EXPECT_EQ(f.can_id, 0x200u);
    EXPECT_NEAR(Decode(f, "BENCH_TorqueCmd", "DriveTorqueCmd"), -250.5 + k, 1e-9) << k;
    EXPECT_DOUBLE_EQ(Decode(f, "BENCH_TorqueCmd", "Counter"), static_cast<double>(k % 16)) << k;
  }
  // Nothing set: the signal is raw 0, only the counter is written.
  const can_frame empty = torque.Take();
  EXPECT_DOUBLE_EQ(Decode(empty, "BENCH_TorqueCmd", "DriveTorqueCmd"), 0.0);
  EXPECT_DOUBLE_EQ(Decode(empty, "BENCH_TorqueCmd", "Counter"), 4.0);
  // Without a counter (or without the signal) nothing but the signals is written.
  FrameEncoder pedal(VehicleDbc(), "VCU_Pedal");
  EXPECT_FALSE(pedal.UseRollingCounter("Counter"));
  const can_frame p = pedal.Take();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p.data[i], 0) << i;
}

TEST(FrameEncoder, ExtendedIdsCarryTheEffFlag) {
  const io::DbcDatabase db = io::ParseDbc(
      "VERSION \"\"\n"
      "BO_ 2566848766 EXT: 8 ECU\n"  // 0x18FF00FE with the DBC's bit 31
      " SG_ Speed : 0|16@1+ (0.01,0) [0|600] \"km/h\" BENCH\n");
  FrameEncoder ext(db, "EXT");
  const can_frame f = ext.Set("Speed", 123.45).Take();
  EXPECT_EQ(f.can_id, 0x18FF00FEu | CAN_EFF_FLAG);
  EXPECT_NEAR(db.messages[0].signals[0].Decode(f.data, f.len), 123.45, 1e-9);
}

TEST(FrameEncoder, NamesWhatTheDbcLacks) {
  try {
    FrameEncoder missing(VehicleDbc(), "NO_SUCH_MESSAGE");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.dbc: no message NO_SUCH_MESSAGE"), std::string::npos) << e.what();
  }
  FrameEncoder pedal(VehicleDbc(), "VCU_Pedal");
  try {
    pedal.Set("AccelPedal", 1.0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("message VCU_Pedal has no signal AccelPedal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace velbench::can
