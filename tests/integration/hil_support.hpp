// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the HIL-style tests share (tests/integration/hil_test.cpp, daemon_lifecycle_test.cpp):
// velbenchd and `velbench ecu-sim` as child processes on test-unique loopback ports, and an LCM
// subscriber that records the daemon's channels on its own thread.
//
// Usage:
//   const HilPorts ports{10000 + static_cast<int>(::getpid() % 2000) * 5};  // base .. base+4
//   Telemetry tm(ports.LcmUrl());
//   const std::string cfg = WriteDaemonConfig("name", ports.LcmUrl(), 1000.0, ports.DaemonBus());
//   Child daemon({VELBENCHD, "--config", cfg, "--clock", "sim"}, Temp("name_daemon.out"));
//   tm.WaitFor([&] { return !tm.statuses.empty(); }, 10.0);   // under tm.m_
//   daemon.Wait(30.0) == 0;  daemon.output();                  // killed (SIGKILL) when it goes out of scope
//
// Needs VELBENCH_SOURCE_DIR defined (the source tree, for the shipped configuration).
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "velbench/bench_command_ack_t.hpp"
#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/can_inputs_t.hpp"
#include "velbench/run_summary_t.hpp"

namespace velbench::testing {

using Clock = std::chrono::steady_clock;

/// A file name in the temporary folder unique to this test process.
inline std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("velbench_hil_" + std::to_string(::getpid()) + "_" + name))
      .string();
}
inline std::string Source(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Five loopback ports from `base`: the CAN pair (base, base+1), two spare, LCM (base+4). Each
/// test file takes its own range (ctest runs test processes in parallel).
struct HilPorts {
  int base = 0;
  std::string LcmUrl() const { return "udpm://239.255.76.67:" + std::to_string(base + 4) + "?ttl=0"; }
  /// For a subscriber that records every state: a socket buffer of 4 MB if the kernel allows
  /// it (net.core.rmem_max caps it; docs/daemon.md "LCM channels").
  std::string RecorderUrl() const { return LcmUrl() + "&recv_buf_size=4194304"; }
  std::string DaemonBus() const {
    return "udp:listen=127.0.0.1:" + std::to_string(base) + ",peer=127.0.0.1:" + std::to_string(base + 1);
  }
  std::string EcuBus() const {
    return "udp:listen=127.0.0.1:" + std::to_string(base + 1) + ",peer=127.0.0.1:" + std::to_string(base);
  }
};

/// A daemon configuration for the tests: the shipped bench with these URLs and rates, normal
/// scheduling, any CPU.
inline std::string WriteDaemonConfig(const std::string& name, const std::string& lcm_url, double state_rate_hz,
                                     const std::string& can_url,
                                     const std::string& dbc = Source("config/can/vehicle.dbc")) {
  std::string path = Temp(name + ".yaml");
  // Paths in a daemon configuration resolve against its own folder (here /tmp): absolute ones.
  std::ofstream(path) << "bench: " << Source("config/bench/default.yaml") << "\nvehicle: a_class_research_ev\n"
                      << "realtime: {priority: 0, cpu: -1, lock_memory: false}\n"
                      << "can: {url: '" << can_url << "', dbc: '" << dbc << "', input_timeout_s: 0.05}\n"
                      << "lcm: {url: '" << lcm_url << "', state_rate_hz: " << state_rate_hz << ", stats_rate_hz: 10}\n";
  return path;
}

// A child process with its output in a file (stderr too, or in a file of its own); killed
// (SIGKILL) and reaped if still running when the test ends, however it ends.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& out, const std::string& err = "")
      : out_(out), err_(err) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(err.empty() ? fd : ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
      std::vector<char*> args;
      args.reserve(argv.size() + 1);
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    std::filesystem::remove(out_);
    if (!err_.empty()) std::filesystem::remove(err_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// Exit status, or -1 if it did not end within `timeout_s` (it runs on; the destructor kills it).
  int Wait(double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  void Signal(int sig) const { kill(pid_, sig); }
  /// stdout (and stderr unless it has a file of its own) so far.
  std::string output() const { return Slurp(out_); }
  std::string error_output() const { return err_.empty() ? std::string() : Slurp(err_); }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  std::string out_, err_;
};

// Subscribes to the daemon's channels on its own thread; every message is kept, in arrival order.
class Telemetry {
 public:
  explicit Telemetry(const std::string& url) : lcm_(url) {
    // LCM queues 30 messages per subscription by default and drops the rest silently.
    for (lcm::Subscription* sub : {lcm_.subscribe("VELBENCH_STATE", &Telemetry::OnState, this),
                                   lcm_.subscribe("VELBENCH_CAN_INPUTS", &Telemetry::OnInputs, this),
                                   lcm_.subscribe("VELBENCH_STATUS", &Telemetry::OnStatus, this),
                                   lcm_.subscribe("VELBENCH_SUMMARY", &Telemetry::OnSummary, this),
                                   lcm_.subscribe("VELBENCH_COMMAND_ACK", &Telemetry::OnAck, this)}) {
      if (sub != nullptr) sub->setQueueCapacity(1 << 20);
    }
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(20);
    });
  }
  ~Telemetry() {
    stop_ = true;
    thread_.join();
  }
  Telemetry(const Telemetry&) = delete;
  Telemetry& operator=(const Telemetry&) = delete;
  bool good() const { return lcm_.good(); }
  /// Whether `cond` (called under m_) held within `timeout_s`.
  bool WaitFor(const std::function<bool()>& cond, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(m_);
        if (cond()) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  /// Publishes raw bytes (e.g. a datagram that is no message of the channel's type).
  void PublishRaw(const std::string& channel, const std::vector<unsigned char>& bytes) {
    lcm_.publish(channel, bytes.data(), static_cast<unsigned int>(bytes.size()));
  }
  template <typename Message>
  void Publish(const std::string& channel, const Message& m) {
    lcm_.publish(channel, &m);
  }
  std::mutex m_;
  std::vector<velbench::bench_state_t> states;
  std::vector<velbench::can_inputs_t> inputs;
  std::vector<velbench::bench_status_t> statuses;
  std::vector<velbench::run_summary_t> summaries;
  std::vector<velbench::bench_command_ack_t> acks;

 private:
  template <typename Message>
  void Keep(std::vector<Message>& into, const Message* m) {
    std::lock_guard<std::mutex> lock(m_);
    into.push_back(*m);
  }
  void OnState(const lcm::ReceiveBuffer*, const std::string&, const velbench::bench_state_t* m) { Keep(states, m); }
  void OnInputs(const lcm::ReceiveBuffer*, const std::string&, const velbench::can_inputs_t* m) { Keep(inputs, m); }
  void OnStatus(const lcm::ReceiveBuffer*, const std::string&, const velbench::bench_status_t* m) { Keep(statuses, m); }
  void OnSummary(const lcm::ReceiveBuffer*, const std::string&, const velbench::run_summary_t* m) {
    Keep(summaries, m);
  }
  void OnAck(const lcm::ReceiveBuffer*, const std::string&, const velbench::bench_command_ack_t* m) { Keep(acks, m); }
  lcm::LCM lcm_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace velbench::testing
