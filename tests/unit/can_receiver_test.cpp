// SPDX-License-Identifier: Apache-2.0
// From bus to loop: the CanReceiver thread keeps frames in order and counts what the queue could
// not hold; the SignalMailbox decodes config/can/vehicle.dbc's signals, clamps and counts bad
// values and short frames, and names what it cannot find.
#include "velbench/can/can_receiver.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace velbench::can {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// --- CanReceiver ----------------------------------------------------------------------------

class CanReceiverTest : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove(path_); }

  // A candump log of `n` frames `step_s` apart, each carrying its index in its first two bytes.
  std::string CountingLog(int n, double step_s) {
    path_ = (std::filesystem::temp_directory_path() /
             ("velbench_receiver_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log"))
                .string();
    std::ofstream out(path_);
    for (int i = 0; i < n; ++i) {
      char line[96];
      const double t = 1000.0 + i * step_s;
      std::snprintf(line, sizeof line, "(%.6f) can0 123#%02X%02X\n", t, i & 0xFF, (i >> 8) & 0xFF);
      out << line;
    }
    return path_;
  }

  static int Index(const TimedFrame& f) { return f.frame.data[0] | (f.frame.data[1] << 8); }

  std::string path_;
};

TEST_F(CanReceiverTest, DeliversEveryFrameInOrder) {
  constexpr int kFrames = 2000;
  const auto bus = OpenCanBus("log:" + CountingLog(kFrames, 1e-4));  // 0.2 s, paced
  CanReceiver receiver(*bus);
  std::vector<TimedFrame> got;
  TimedFrame rx[64];
  const double give_up = MonotonicSeconds() + 5.0;
  while (got.size() < kFrames && MonotonicSeconds() < give_up) {
    const int n = receiver.Drain(rx, 64);
    got.insert(got.end(), rx, rx + n);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the loop's period, roughly
  }
  receiver.Stop();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(Index(got[i]), i);
    ASSERT_NEAR(got[i].time_s, i * 1e-4, 1e-6);
  }
  EXPECT_EQ(receiver.dropped(), 0);
  EXPECT_EQ(receiver.received(), kFrames);
  EXPECT_FALSE(receiver.failed());
  EXPECT_EQ(receiver.Drain(rx, 64), 0);
}

TEST_F(CanReceiverTest, CountsFramesTheFullQueueCouldNotTake) {
  constexpr int kFrames = 3000;
  const auto bus = OpenCanBus("log:" + CountingLog(kFrames, 1e-4) + "?fast");
  CanReceiver receiver(*bus);
  const double give_up = MonotonicSeconds() + 5.0;
  while (receiver.received() < kFrames && MonotonicSeconds() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const double stopping = MonotonicSeconds();
  receiver.Stop();
  EXPECT_LT(MonotonicSeconds() - stopping, 0.5);  // one receive timeout, plus scheduling
  EXPECT_EQ(receiver.received(), kFrames);
  EXPECT_EQ(receiver.dropped(), kFrames - static_cast<long long>(CanReceiver::kQueueCapacity));
  // The queue kept the oldest frames, in order.
  std::vector<TimedFrame> got(CanReceiver::kQueueCapacity + 10);
  ASSERT_EQ(receiver.Drain(got.data(), static_cast<int>(got.size())), static_cast<int>(CanReceiver::kQueueCapacity));
  for (std::size_t i = 0; i < CanReceiver::kQueueCapacity; ++i) {
    ASSERT_EQ(Index(got[i]), static_cast<int>(i));
  }
}

// A bus whose interface goes away on the second receive.
class FailingBus final : public CanBus {
 public:
  void Send(const can_frame&) override {}
  int Receive(TimedFrame* out, int max, double) override {
    if (calls_++ > 0) {
      throw CanBusError("fake:can0", "read: Network is down");
    }
    if (max < 1) {
      return 0;
    }
    out[0] = TimedFrame{can_frame{}, 0.0};
    return 1;
  }
  long long malformed() const override { return 0; }
  long long sent_dropped() const override { return 0; }
  std::string url() const override { return "fake:can0"; }

 private:
  int calls_ = 0;
};

TEST(CanReceiver, ReportsTheBusFailingAndKeepsWhatCameBefore) {
  FailingBus bus;
  CanReceiver receiver(bus);
  const double give_up = MonotonicSeconds() + 5.0;
  while (!receiver.failed() && MonotonicSeconds() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(receiver.failed());
  EXPECT_EQ(receiver.error(), "CAN bus 'fake:can0': read: Network is down");
  TimedFrame rx[4];
  EXPECT_EQ(receiver.Drain(rx, 4), 1);
}  // the destructor joins the (ended) thread

// --- SignalMailbox --------------------------------------------------------------------------

class SignalMailboxTest : public ::testing::Test {
 protected:
  SignalMailboxTest() : db_(io::LoadDbc(SourcePath("config/can/vehicle.dbc"))) {}

  // A frame of `message` (its id and DLC) with physical values encoded by the DBC's own Encode.
  can_frame Encoded(const std::string& message, const std::vector<std::pair<std::string, double>>& values) const {
    const io::DbcMessage* msg = db_.FindMessage(message);
    EXPECT_NE(msg, nullptr) << message;
    can_frame f{};
    f.can_id = msg->id | (msg->extended ? CAN_EFF_FLAG : 0u);
    f.len = msg->dlc;
    for (const auto& [name, value] : values) msg->FindSignal(name)->Encode(value, f.data);
    return f;
  }

  io::DbcDatabase db_;
};

TEST_F(SignalMailboxTest, DecodesTheNamedSignalsIntoTheirSlots) {
  SignalMailbox box(db_, {{"VCU_Pedal", "AccelPedalPos"},
                          {"VCU_Pedal", "BrakePressure"},
                          {"VCU_Motor", "MotorTorqueReq"},
                          {"VCU_Motor", "MotorSpeed"},
                          {"VCU_Vehicle", "VehicleSpeed"},
                          {"BENCH_TorqueCmd", "DriveTorqueCmd"},
                          {"BENCH_TorqueCmd", "Counter"}});
  ASSERT_EQ(box.size(), 7u);
  EXPECT_EQ(box.name(2).signal, "MotorTorqueReq");
  for (std::size_t i = 0; i < box.size(); ++i) {
    EXPECT_FALSE(box[i].valid);
    EXPECT_TRUE(std::isnan(box[i].time_s));
  }
  box.Update(Encoded("VCU_Pedal", {{"AccelPedalPos", 42.3}, {"BrakePressure", 12.34}}), 1.0);
  box.Update(Encoded("VCU_Motor", {{"MotorTorqueReq", -123.4}, {"MotorSpeed", -4567}}), 1.5);
  box.Update(Encoded("VCU_Vehicle", {{"VehicleSpeed", 87.65}}), 2.0);
  box.Update(Encoded("BENCH_TorqueCmd", {{"DriveTorqueCmd", -250.5}, {"Counter", 13}}), 2.5);
  const double want[] = {42.3, 12.34, -123.4, -4567, 87.65, -250.5, 13};
  const double times[] = {1.0, 1.0, 1.5, 1.5, 2.0, 2.5, 2.5};
  for (std::size_t i = 0; i < box.size(); ++i) {
    EXPECT_NEAR(box[i].value, want[i], 1e-9 * std::abs(want[i]) + 1e-9) << box.name(i).signal;
    EXPECT_EQ(box[i].time_s, times[i]);
    EXPECT_TRUE(box[i].valid);
    EXPECT_FALSE(box[i].clamped);
  }
  EXPECT_EQ(box.out_of_range() + box.nan_count() + box.malformed(), 0);

  // Frames that carry nothing for the mailbox change nothing.
  can_frame other = Encoded("VCU_Pedal", {{"AccelPedalPos", 99.0}});
  other.can_id |= CAN_EFF_FLAG;  // 0x100 as a 29-bit id: another message
  box.Update(other, 3.0);
  other.can_id = 0x100 | CAN_RTR_FLAG;
  box.Update(other, 3.0);
  other.can_id = 0x100 | CAN_ERR_FLAG;
  box.Update(other, 3.0);
  EXPECT_NEAR(box[0].value, 42.3, 1e-9);
  EXPECT_EQ(box[0].time_s, 1.0);
}

TEST_F(SignalMailboxTest, ClampsOutOfRangeValuesToTheDbcRangeAndCountsThem) {
  SignalMailbox box(db_, {{"VCU_Pedal", "AccelPedalPos"}, {"VCU_Motor", "MotorTorqueReq"}});
  // 150 % pedal and -3276.8 N*m: inside the raw range of the bits, outside the DBC's [min|max].
  box.Update(Encoded("VCU_Pedal", {{"AccelPedalPos", 150.0}}), 1.0);
  box.Update(Encoded("VCU_Motor", {{"MotorTorqueReq", -3276.8}}), 1.0);
  EXPECT_EQ(box[0].value, 100.0);
  EXPECT_EQ(box[1].value, -1000.0);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_FALSE(box[i].valid);
    EXPECT_TRUE(box[i].clamped);
    EXPECT_EQ(box[i].time_s, 1.0);
  }
  EXPECT_EQ(box.out_of_range(), 2);
  // The limits themselves are in range.
  box.Update(Encoded("VCU_Pedal", {{"AccelPedalPos", 100.0}}), 2.0);
  EXPECT_TRUE(box[0].valid);
  EXPECT_FALSE(box[0].clamped);
  EXPECT_EQ(box.out_of_range(), 2);
}

TEST_F(SignalMailboxTest, CountsFramesTooShortForASignalOncePerFrame) {
  SignalMailbox box(db_, {{"VCU_Pedal", "AccelPedalPos"}, {"VCU_Pedal", "BrakePressure"}, {"VCU_Motor", "MotorSpeed"}});
  can_frame f = Encoded("VCU_Pedal", {{"AccelPedalPos", 10.0}, {"BrakePressure", 50.0}});
  box.Update(f, 1.0);
  f = Encoded("VCU_Pedal", {{"AccelPedalPos", 20.0}, {"BrakePressure", 60.0}});
  f.len = 3;  // AccelPedalPos (bytes 0-1) is there, BrakePressure (bytes 2-3) is not
  box.Update(f, 2.0);
  EXPECT_NEAR(box[0].value, 20.0, 1e-9);
  EXPECT_NEAR(box[1].value, 50.0, 1e-9);  // kept from the last complete frame
  EXPECT_EQ(box[1].time_s, 1.0);
  EXPECT_EQ(box.malformed(), 1);
  f.len = 0;  // short for both: still one malformed frame
  box.Update(f, 3.0);
  EXPECT_EQ(box.malformed(), 2);
  EXPECT_EQ(box[0].time_s, 2.0);
}

// NaN cannot come out of a parsed DBC (it rejects non-finite scales): a database built by hand.
io::DbcDatabase HandBuilt(double factor, double minimum, double maximum) {
  io::DbcDatabase db;
  db.source = "<hand-built>";
  io::DbcMessage m;
  m.id = 0x300;
  m.name = "Odd";
  m.dlc = 8;
  io::DbcSignal s;
  s.name = "Sig";
  s.length = 16;
  s.factor = factor;
  s.minimum = minimum;
  s.maximum = maximum;
  m.signals.push_back(s);
  db.messages.push_back(m);
  return db;
}

TEST(SignalMailbox, NanBecomesTheInRangeValueNearestZero) {
  can_frame f{};
  f.can_id = 0x300;
  f.len = 8;
  f.data[0] = 5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SignalMailbox around_zero(HandBuilt(nan, -5.0, 10.0), {{"Odd", "Sig"}});
  around_zero.Update(f, 1.0);
  EXPECT_EQ(around_zero[0].value, 0.0);
  EXPECT_FALSE(around_zero[0].valid);
  EXPECT_TRUE(around_zero[0].clamped);
  EXPECT_EQ(around_zero.nan_count(), 1);
  EXPECT_EQ(around_zero.out_of_range(), 0);

  SignalMailbox positive(HandBuilt(nan, 2.0, 10.0), {{"Odd", "Sig"}});
  positive.Update(f, 1.0);
  EXPECT_EQ(positive[0].value, 2.0);

  // [0|0]: no range given, so nothing to clamp to.
  SignalMailbox unranged(HandBuilt(1000.0, 0.0, 0.0), {{"Odd", "Sig"}});
  unranged.Update(f, 1.0);
  EXPECT_EQ(unranged[0].value, 5000.0);
  EXPECT_TRUE(unranged[0].valid);
}

TEST(SignalMailbox, DecodesMultiplexedSignalsOnlyUnderTheirMultiplexorValue) {
  const io::DbcDatabase db = io::ParseDbc(
      "BO_ 1 Mux: 2 X\n"
      " SG_ Page M : 0|8@1+ (1,0) [0|255] \"\" X\n"
      " SG_ A m0 : 8|8@1+ (1,0) [0|255] \"\" X\n"
      " SG_ B m1 : 8|8@1+ (1,0) [0|255] \"\" X\n");
  SignalMailbox box(db, {{"Mux", "A"}, {"Mux", "B"}});
  can_frame f{};
  f.can_id = 1;
  f.len = 2;
  f.data[0] = 1;
  f.data[1] = 7;
  box.Update(f, 1.0);
  EXPECT_FALSE(box[0].valid);
  EXPECT_EQ(box[1].value, 7.0);
  f.data[0] = 0;
  f.data[1] = 9;
  box.Update(f, 2.0);
  EXPECT_EQ(box[0].value, 9.0);
  EXPECT_EQ(box[1].value, 7.0);
}

TEST_F(SignalMailboxTest, MissingNamesAreClearErrors) {
  try {
    SignalMailbox box(db_, {{"VCU_Pedal", "AccelPedalPos"}, {"VCU_Nope", "AccelPedalPos"}});
    ADD_FAILURE() << "no error";
  } catch (const SignalLookupError& e) {
    EXPECT_TRUE(Contains(e.what(),
                         "vehicle.dbc: no message 'VCU_Nope' for signal 'AccelPedalPos' "
                         "(messages: VCU_Pedal, VCU_Motor, VCU_Vehicle, SIM_Clock, BENCH_TorqueCmd)"));
    EXPECT_EQ(e.name().message, "VCU_Nope");
    EXPECT_EQ(e.source(), db_.source);
  }
  try {
    SignalMailbox box(db_, {{"VCU_Pedal", "AccelPedal"}});
    ADD_FAILURE() << "no error";
  } catch (const SignalLookupError& e) {
    EXPECT_TRUE(
        Contains(e.what(), "message 'VCU_Pedal' has no signal 'AccelPedal' (signals: AccelPedalPos, BrakePressure)"));
  }
}

}  // namespace
}  // namespace velbench::can
