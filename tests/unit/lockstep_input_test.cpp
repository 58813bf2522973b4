// SPDX-License-Identifier: Apache-2.0
// Lockstep input (can/lockstep_input.hpp) against a scripted bus: frames wait for their SIM_Clock
// stamp and come out in order, the end of the maneuver and the idle timeout end the input, a log's
// own times stamp its frames, and frames beyond the capacity between two clock frames are dropped
// and counted.
#include "velbench/can/lockstep_input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "velbench/io/dbc.hpp"

namespace velbench::can {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

// Returns one scripted batch per Receive call; after the last, nothing (and at_end if asked).
class ScriptedBus final : public CanBus {
 public:
  explicit ScriptedBus(bool ends) : ends_(ends) {}
  void Push(std::vector<TimedFrame> batch) { batches_.push_back(std::move(batch)); }
  void Send(const can_frame&) override {}
  int Receive(TimedFrame* out, int max, double) override {
    ++receives_;
    if (batches_.empty()) return 0;
    std::vector<TimedFrame>& b = batches_.front();
    int n = 0;
    while (n < max && !b.empty()) {
      out[n++] = b.front();
      b.erase(b.begin());
    }
    if (b.empty()) batches_.pop_front();
    return n;
  }
  long long malformed() const override { return 0; }
  long long sent_dropped() const override { return 0; }
  bool at_end() const override { return ends_ && batches_.empty(); }
  std::string url() const override { return "scripted:"; }
  int receives() const { return receives_; }

 private:
  bool ends_;
  std::deque<std::vector<TimedFrame>> batches_;
  int receives_ = 0;
};

class LockstepInputTest : public ::testing::Test {
 protected:
  LockstepInputTest() : dbc_(io::LoadDbc(SourcePath("config/can/vehicle.dbc"))), clock_(LockstepClock::Find(dbc_)) {}

  // A data frame with id 0x100 carrying `tag` in its first byte.
  static TimedFrame Data(int tag, double t = 0.0) {
    TimedFrame f{};
    f.frame.can_id = 0x100;
    f.frame.len = 8;
    f.frame.data[0] = static_cast<std::uint8_t>(tag);
    f.time_s = t;
    return f;
  }
  TimedFrame Clock(double t_s, bool last = false) const {
    TimedFrame f{};
    f.frame.can_id = clock_.message->id;
    f.frame.len = 8;
    clock_.time_us->Encode(std::round(t_s * 1e6), f.frame.data);
    clock_.end_of_maneuver->Encode(last ? 1.0 : 0.0, f.frame.data);
    return f;
  }

  io::DbcDatabase dbc_;
  LockstepClock clock_;
};

TEST_F(LockstepInputTest, FindsTheSimClockOfTheVehicleDbc) {
  ASSERT_NE(clock_.message, nullptr);
  EXPECT_NE(clock_.time_us, nullptr);
  EXPECT_NE(clock_.end_of_maneuver, nullptr);
  const LockstepClock none =
      LockstepClock::Find(io::ParseDbc("VERSION \"\"\nBO_ 1 A: 8 X\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" Y\n"));
  EXPECT_EQ(none.message, nullptr);
  EXPECT_EQ(none.time_us, nullptr);
}

TEST_F(LockstepInputTest, FramesWaitForTheirClockAndComeOutInOrder) {
  ScriptedBus bus(false);
  bus.Push({Data(1), Data(2), Clock(0.01)});
  bus.Push({Data(3), Clock(0.02, true)});
  LockstepInput input(bus, clock_, {.from_log = false, .idle_timeout_s = 5.0});
  std::vector<std::pair<int, double>> got;
  auto apply = [&](const can_frame& f, double stamp) { got.emplace_back(f.data[0], stamp); };

  EXPECT_TRUE(input.AdvanceTo(0.005, apply));  // reads the first tick; nothing due yet
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(input.waiting(), 2u);
  EXPECT_TRUE(input.AdvanceTo(0.01, apply));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], std::make_pair(1, 0.01));
  EXPECT_EQ(got[1], std::make_pair(2, 0.01));
  EXPECT_TRUE(input.AdvanceTo(0.02, apply));  // the last clock: ended, but t_s was reached
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2], std::make_pair(3, 0.02));
  EXPECT_TRUE(input.end_of_maneuver());
  EXPECT_FALSE(input.idle_timeout());
  const int receives = bus.receives();
  EXPECT_FALSE(input.AdvanceTo(0.0201, apply));  // past the end: no more reading
  EXPECT_EQ(bus.receives(), receives);
  EXPECT_EQ(input.overflowed(), 0);
}

TEST_F(LockstepInputTest, ALogStampsFramesWithTheirOwnTimes) {
  ScriptedBus bus(true);
  bus.Push({Data(1, 0.0), Data(2, 0.0104), Data(3, 0.0200)});
  LockstepInput input(bus, clock_, {.from_log = true, .idle_timeout_s = 5.0});
  std::vector<int> got;
  auto apply = [&](const can_frame& f, double) { got.push_back(f.data[0]); };
  EXPECT_TRUE(input.AdvanceTo(0.0, apply));
  EXPECT_EQ(got, (std::vector<int>{1}));
  EXPECT_TRUE(input.AdvanceTo(0.0104, apply));
  EXPECT_EQ(got, (std::vector<int>{1, 2}));
  EXPECT_TRUE(input.AdvanceTo(0.02, apply));
  EXPECT_EQ(got, (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(input.AdvanceTo(0.03, apply));  // the log has ended
  EXPECT_FALSE(input.end_of_maneuver());
  EXPECT_FALSE(input.idle_timeout());
}

TEST_F(LockstepInputTest, SilenceEndsTheInputAfterTheIdleTimeout) {
  ScriptedBus bus(false);
  LockstepInput input(bus, clock_, {.from_log = false, .idle_timeout_s = 0.0});
  EXPECT_FALSE(input.AdvanceTo(0.01, [](const can_frame&, double) {}));
  EXPECT_TRUE(input.idle_timeout());
  EXPECT_FALSE(input.end_of_maneuver());
}

TEST_F(LockstepInputTest, FramesBeyondTheCapacitiesAreDroppedAndCounted) {
  // Between two clock frames: kUnstampedCapacity kept, the rest dropped.
  ScriptedBus bus(false);
  std::vector<TimedFrame> tick;
  tick.reserve(LockstepInput::kUnstampedCapacity + 45);
  for (std::size_t i = 0; i < LockstepInput::kUnstampedCapacity + 44; ++i) tick.push_back(Data(static_cast<int>(i)));
  tick.push_back(Clock(0.01));
  bus.Push(tick);
  LockstepInput input(bus, clock_, {.from_log = false, .idle_timeout_s = 5.0});
  std::size_t applied = 0;
  EXPECT_TRUE(input.AdvanceTo(0.01, [&](const can_frame&, double) { ++applied; }));
  EXPECT_EQ(applied, LockstepInput::kUnstampedCapacity);
  EXPECT_EQ(input.overflowed(), 44);

  // A batch read past t_s: its later frames wait for their time.
  ScriptedBus log(true);
  std::vector<TimedFrame> frames;
  frames.reserve(64);
  for (int i = 0; i < 64; ++i) frames.push_back(Data(i, i < 10 ? 0.1 : 1.0));
  log.Push(frames);
  LockstepInput from_log(log, clock_, {.from_log = true, .idle_timeout_s = 5.0});
  std::vector<int> got;
  EXPECT_TRUE(from_log.AdvanceTo(0.5, [&](const can_frame& f, double) { got.push_back(f.data[0]); }));
  EXPECT_EQ(got.size(), 10u);
  EXPECT_EQ(from_log.waiting(), 54u);
  EXPECT_TRUE(from_log.AdvanceTo(1.0, [&](const can_frame& f, double) { got.push_back(f.data[0]); }));
  ASSERT_EQ(got.size(), 64u);
  for (int i = 0; i < 64; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(from_log.overflowed(), 0);
}

}  // namespace
}  // namespace velbench::can
