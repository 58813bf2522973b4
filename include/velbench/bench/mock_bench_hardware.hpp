// SPDX-License-Identifier: Apache-2.0
#pragma once
// A BenchHardware for unit tests (ros2_control's mock components): Read returns `measurements`
// as set by the test, Write keeps the last commands and counts the calls; Configure can be made
// to fail with a reason. No physics: a test sets what the sensors see and checks what the loop
// commands.
//
// Usage:
//   MockBenchHardware hw;
//   hw.measurements.side[0].encoder_speed_rad_s = 10.0;
//   hw.Configure();  hw.Activate();
//   loop.Step(refs);                       // loop/bench_loop.hpp
//   EXPECT_GT(hw.last_commands.axle.machine_moment_nm[0], 0.0);

#include <string>

#include "velbench/bench/bench_hardware.hpp"

namespace velbench::bench {

class MockBenchHardware final : public BenchHardware {
 public:
  BenchMeasurements measurements;  ///< what the next Read returns
  BenchCommands last_commands;     ///< what the last Write got
  long long reads = 0, writes = 0;
  std::string configure_error;  ///< non-empty: Configure fails with it

  bool Configure() override {
    if (!configure_error.empty()) {
      state_ = HardwareState::kError;
      error_ = configure_error;
      return false;
    }
    state_ = HardwareState::kInactive;
    error_.clear();
    return true;
  }
  bool Activate() override {
    if (state_ != HardwareState::kInactive) return false;
    state_ = HardwareState::kActive;
    return true;
  }
  void Deactivate() override {
    if (state_ == HardwareState::kActive) state_ = HardwareState::kInactive;
  }
  HardwareState state() const override { return state_; }
  const std::string& error() const override { return error_; }
  void Read(BenchMeasurements& out) override {
    out = measurements;
    ++reads;
  }
  void Write(const BenchCommands& c) override {
    last_commands = c;
    ++writes;
  }

 private:
  HardwareState state_ = HardwareState::kUnconfigured;
  std::string error_;
};

}  // namespace velbench::bench
