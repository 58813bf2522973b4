// SPDX-License-Identifier: Apache-2.0
// daemon::OperatorClient and `velbench bench` against a fake velbenchd: a thread with its own LCM
// instance that answers bench_command_t as each test scripts it (accept, reject with a reason, an
// ack for another request id first, garbage, or nothing). LCM multicast on loopback (ttl=0), on a
// port unique to this test process and a channel prefix unique to each test, so tests that run
// in parallel never hear each other. Every wait is bounded (the client's timeout, 0.3 s for the
// ones that expect no answer).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../integration/cli_support.hpp"
#include "velbench/bench_command_ack_t.hpp"
#include "velbench/bench_command_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/core/exit_codes.hpp"
#include "velbench/daemon/operator_client.hpp"

namespace {

using velbench::bench_command_ack_t;
using velbench::bench_command_t;
using velbench::bench_status_t;
using velbench::daemon::OperatorClient;
using velbench::daemon::OperatorClientOptions;
using velbench::daemon::OperatorCommand;
using velbench::daemon::OperatorOutcome;
using velbench::daemon::OperatorRequest;
using Clock = std::chrono::steady_clock;

std::string LcmUrl() {
  return "udpm://239.255.76.67:" + std::to_string(40000 + static_cast<int>(::getpid() % 10000) * 2) + "?ttl=0";
}
// A prefix per test: "OP<pid>_<hash of the test's name>_" (LCM channel names have at most 63
// characters).
std::string TestPrefix() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return "OP" + std::to_string(::getpid()) + "_" + std::to_string(std::hash<std::string>{}(test) % 1000000) + "_";
}
double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What the fake daemon sends back for one command: acks (in order) and raw datagrams (first).
struct Answer {
  std::vector<std::string> garbage;
  std::vector<bench_command_ack_t> acks;
};
using Script = std::function<Answer(const bench_command_t&)>;

bench_command_ack_t AckFor(const bench_command_t& c, bool accepted, const std::string& reason, std::int8_t lifecycle,
                           std::int32_t maneuver_index = 0) {
  bench_command_ack_t a{};
  a.request_id = c.request_id;
  a.command = c.command;
  a.accepted = accepted;
  a.reason = reason;
  a.lifecycle = lifecycle;
  a.maneuver_index = maneuver_index;
  return a;
}

// The fake velbenchd: subscribed before the constructor returns, answers from its own thread,
// optionally publishes a status heartbeat every 20 ms. Keeps every command it received.
class FakeDaemon {
 public:
  FakeDaemon(const std::string& prefix, Script script, bool heartbeat = false)
      : prefix_(prefix), script_(std::move(script)), heartbeat_(heartbeat), lcm_(LcmUrl()) {
    if (!lcm_.good()) throw std::runtime_error("fake daemon: LCM " + LcmUrl());
    lcm_.subscribe(prefix_ + "VELBENCH_COMMAND", &FakeDaemon::OnCommand, this);
    thread_ = std::thread([this] { Run(); });
  }
  ~FakeDaemon() {
    stop_ = true;
    thread_.join();
  }
  FakeDaemon(const FakeDaemon&) = delete;
  FakeDaemon& operator=(const FakeDaemon&) = delete;

  std::vector<bench_command_t> received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  bench_status_t Status() const {
    bench_status_t s{};
    s.lifecycle = bench_status_t::ACTIVE;
    s.state = bench_status_t::RUNNING;
    s.maneuver = "wltc_class1";
    s.maneuver_index = 2;
    s.maneuver_time_s = 153.0;
    s.maneuver_duration_s = 611.0;
    s.progress = 153.0 / 611.0;
    s.trip_reason = "CAN watchdog";
    s.commands_accepted = 7;
    s.commands_rejected = 3;
    s.commands_malformed = 1;
    s.heartbeat_period_s = 0.02;
    return s;
  }

 private:
  void Run() {
    Clock::time_point next = Clock::now();
    std::int64_t seq = 0;
    while (!stop_) {
      lcm_.handleTimeout(5);
      if (heartbeat_ && Clock::now() >= next) {
        bench_status_t s = Status();
        s.seq = seq++;
        lcm_.publish(prefix_ + "VELBENCH_STATUS", &s);
        next += std::chrono::milliseconds(20);
      }
    }
  }
  void OnCommand(const lcm::ReceiveBuffer* /*rbuf*/, const std::string& /*channel*/, const bench_command_t* c) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(*c);
    }
    const Answer answer = script_(*c);
    for (const std::string& g : answer.garbage) {
      lcm_.publish(prefix_ + "VELBENCH_COMMAND_ACK", g.data(), static_cast<unsigned>(g.size()));
    }
    std::int64_t seq = 0;
    for (bench_command_ack_t a : answer.acks) {
      a.seq = seq++;
      lcm_.publish(prefix_ + "VELBENCH_COMMAND_ACK", &a);
    }
  }

  std::string prefix_;
  Script script_;
  bool heartbeat_;
  lcm::LCM lcm_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<bench_command_t> received_;
};

OperatorClientOptions ClientOptions(double timeout_s = 2.0) {
  OperatorClientOptions o;
  o.lcm_url = LcmUrl();
  o.channel_prefix = TestPrefix();
  o.timeout_s = timeout_s;
  o.sender = "operator_client_test";
  return o;
}

OperatorRequest StartWltc1() {
  OperatorRequest r;
  r.command = OperatorCommand::kStart;
  r.maneuver = "wltc_class1";
  r.controller = "LQI*";
  r.log_path = "/tmp/wltc_class1.lcmlog";
  r.duration_s = 60.0;
  return r;
}

TEST(OperatorClient, AcceptedStartCarriesTheRequestAndReturnsTheAck) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{}, {AckFor(c, true, "maneuver started", bench_status_t::ACTIVE, 2)}};
  });
  OperatorClient client(ClientOptions());
  const velbench::daemon::OperatorReply r = client.Send(StartWltc1());
  ASSERT_EQ(r.outcome, OperatorOutcome::kAccepted) << r.reason;
  EXPECT_TRUE(r.accepted());
  EXPECT_EQ(r.reason, "maneuver started");
  EXPECT_EQ(r.lifecycle, bench_status_t::ACTIVE);
  EXPECT_EQ(r.maneuver_index, 2);
  EXPECT_GT(r.round_trip_s, 0.0);
  EXPECT_LT(r.round_trip_s, 2.0);

  const std::vector<bench_command_t> got = daemon.received();
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].request_id, r.request_id);
  EXPECT_EQ(got[0].request_id >> 20, ::getpid());
  EXPECT_EQ(got[0].command, bench_command_t::START);
  EXPECT_EQ(got[0].maneuver, "wltc_class1");
  EXPECT_EQ(got[0].controller, "LQI*");
  EXPECT_EQ(got[0].log_path, "/tmp/wltc_class1.lcmlog");
  EXPECT_EQ(got[0].duration_s, 60.0);
  EXPECT_EQ(got[0].sender.rfind("operator_client_test (", 0), 0U) << got[0].sender;
  EXPECT_NE(got[0].sender.find(":" + std::to_string(::getpid()) + ")"), std::string::npos) << got[0].sender;
  EXPECT_GT(got[0].utime, 1'600'000'000'000'000);  // UNIX time in microseconds (after 2020)
}

TEST(OperatorClient, RejectedCommandReturnsTheDaemonsReason) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{},
                  {AckFor(c, false, "START while ACTIVE: STOP the running maneuver first", bench_status_t::ACTIVE)}};
  });
  OperatorClient client(ClientOptions());
  const velbench::daemon::OperatorReply r = client.Send(StartWltc1());
  EXPECT_EQ(r.outcome, OperatorOutcome::kRejected);
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.reason, "START while ACTIVE: STOP the running maneuver first");
  EXPECT_EQ(r.lifecycle, bench_status_t::ACTIVE);
}

TEST(OperatorClient, AcksOfOtherRequestIdsAndGarbageAreIgnoredAndCounted) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    bench_command_ack_t other = AckFor(c, false, "someone else's", bench_status_t::FAULT);
    other.request_id = c.request_id + 1;
    return Answer{{std::string("\x01\x02not an ack", 12)},
                  {other, AckFor(c, true, "E-stop: machines ramp to zero, then FAULT", bench_status_t::ESTOP)}};
  });
  OperatorClient client(ClientOptions());
  OperatorRequest estop;
  estop.command = OperatorCommand::kEstop;
  const velbench::daemon::OperatorReply r = client.Send(estop);
  ASSERT_EQ(r.outcome, OperatorOutcome::kAccepted) << r.reason;
  EXPECT_EQ(r.lifecycle, bench_status_t::ESTOP);
  EXPECT_EQ(r.reason, "E-stop: machines ramp to zero, then FAULT");
  EXPECT_EQ(client.other_acks(), 1);
  EXPECT_EQ(client.malformed(), 1);
}

TEST(OperatorClient, NoDaemonIsADistinctOutcomeWithinTheTimeout) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t&) { return Answer{}; });  // hears, never answers
  OperatorClient client(ClientOptions(0.3));
  OperatorRequest stop;
  stop.command = OperatorCommand::kStop;
  const Clock::time_point t0 = Clock::now();
  const velbench::daemon::OperatorReply r = client.Send(stop);
  const double waited_s = SecondsSince(t0);
  EXPECT_EQ(r.outcome, OperatorOutcome::kNoAnswer);
  EXPECT_EQ(r.lifecycle, -1);
  EXPECT_GE(waited_s, 0.3);
  EXPECT_LT(waited_s, 1.0);
  EXPECT_EQ(r.reason, "no velbenchd answered on " + TestPrefix() + "VELBENCH_COMMAND within 0.3 s (LCM " + LcmUrl() +
                          "): is it running, on this LCM network and with this channel prefix?");
  EXPECT_EQ(daemon.received().size(), 1U);  // it was sent: the daemon just did not answer
}

TEST(OperatorClient, AnotherChannelPrefixIsNotAnswered) {
  FakeDaemon daemon(TestPrefix() + "OTHER_", [](const bench_command_t& c) {
    return Answer{{}, {AckFor(c, true, "status", bench_status_t::INACTIVE)}};
  });
  OperatorClient client(ClientOptions(0.3));
  const velbench::daemon::OperatorReply r = client.Send(OperatorRequest{});
  EXPECT_EQ(r.outcome, OperatorOutcome::kNoAnswer);
  EXPECT_TRUE(daemon.received().empty());
}

TEST(OperatorClient, RequestIdsAreUniqueAcrossClientsOfOneProcess) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{}, {AckFor(c, true, "status", bench_status_t::INACTIVE)}};
  });
  OperatorClient a(ClientOptions()), b(ClientOptions());
  const std::int64_t id1 = a.Send(OperatorRequest{}).request_id;
  const std::int64_t id2 = b.Send(OperatorRequest{}).request_id;
  const std::int64_t id3 = a.Send(OperatorRequest{}).request_id;
  EXPECT_NE(id1, id2);
  EXPECT_NE(id2, id3);
  EXPECT_NE(id1, id3);
  // Each client saw the ack of the other's request on the shared channel and ignored it.
  EXPECT_GE(a.other_acks() + b.other_acks(), 1);
}

TEST(OperatorClient, LatestStatusReadsTheHeartbeat) {
  FakeDaemon daemon(
      TestPrefix(), [](const bench_command_t&) { return Answer{}; }, /*heartbeat=*/true);
  OperatorClient client(ClientOptions());
  const velbench::daemon::StatusReading s = client.LatestStatus(1.0);
  ASSERT_TRUE(s.received) << s.error;
  const bench_status_t want = daemon.Status();
  EXPECT_EQ(s.status.lifecycle, want.lifecycle);
  EXPECT_EQ(s.status.maneuver, want.maneuver);
  EXPECT_EQ(s.status.maneuver_index, want.maneuver_index);
  EXPECT_EQ(s.status.progress, want.progress);
  EXPECT_EQ(s.status.trip_reason, want.trip_reason);
  EXPECT_EQ(s.status.commands_rejected, want.commands_rejected);
}

TEST(OperatorClient, NoHeartbeatIsReportedWithTheChannel) {
  OperatorClient client(ClientOptions());
  const Clock::time_point t0 = Clock::now();
  const velbench::daemon::StatusReading s = client.LatestStatus(0.2);
  EXPECT_FALSE(s.received);
  EXPECT_LT(SecondsSince(t0), 1.0);
  EXPECT_NE(s.error.find(TestPrefix() + "VELBENCH_STATUS within 0.2 s"), std::string::npos) << s.error;
}

TEST(OperatorClient, BadUrlOrTimeoutIsAClearError) {
  OperatorClientOptions o = ClientOptions();
  o.lcm_url = "bogus://nowhere";
  try {
    OperatorClient client(o);
    FAIL() << "no error for " << o.lcm_url;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LCM: cannot open 'bogus://nowhere'"), std::string::npos) << e.what();
  }
  o = ClientOptions(0.0);
  EXPECT_THROW(OperatorClient client(o), std::invalid_argument);
  o = ClientOptions();
  o.channel_prefix = std::string(44, 'P');  // 44 + "VELBENCH_COMMAND_ACK" = 64 > 63
  try {
    OperatorClient client(o);
    FAIL() << "no error for a prefix of 44 characters";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VELBENCH_COMMAND_ACK has 64 characters, LCM allows 63"), std::string::npos)
        << e.what();
  }
  o.channel_prefix = std::string(43, 'P');
  EXPECT_NO_THROW(OperatorClient client(o));
}

TEST(OperatorClient, NamesOfTheStatusCodes) {
  EXPECT_STREQ(velbench::daemon::RunStateName(bench_status_t::TRIPPED), "TRIPPED");
  EXPECT_STREQ(velbench::daemon::RunStateName(9), "?");
  EXPECT_STREQ(velbench::daemon::LifecycleName(bench_status_t::FAULT), "FAULT");
  EXPECT_STREQ(velbench::daemon::LifecycleName(-1), "?");
}

// --- `velbench bench` as a process.

std::string BenchArgs(const std::string& command, const std::string& timeout = "2") {
  return "bench " + command + " --lcm-url '" + LcmUrl() + "' --channel-prefix " + TestPrefix() + " --timeout " +
         timeout;
}

TEST(BenchCli, NoDaemonExitsWithTheNoAnswerCodeAndSaysWhatToCheck) {
  const Clock::time_point t0 = Clock::now();
  const auto r = velbench::testing::RunCli(BenchArgs("stop", "0.3"));
  EXPECT_LT(SecondsSince(t0), 5.0);
  EXPECT_EQ(r.status, velbench::core::kExitNoAnswer) << r.out;
  EXPECT_NE(
      r.out.find("velbench bench: no velbenchd answered on " + TestPrefix() + "VELBENCH_COMMAND within 0.3 s (LCM " +
                 LcmUrl() + "): is it running, on this LCM network and with this channel prefix?"),
      std::string::npos)
      << r.out;
}

TEST(BenchCli, AcceptedStartPrintsOneLineWithTheManeuver) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{}, {AckFor(c, true, "maneuver started", bench_status_t::ACTIVE, 2)}};
  });
  const auto r = velbench::testing::RunCli(BenchArgs("start") + " --maneuver wltc_class1 --controller lqistar");
  EXPECT_EQ(r.status, velbench::core::kExitOk) << r.out;
  EXPECT_EQ(r.out, "accepted: START wltc_class1 with LQI* (maneuver 2)\n");
  const std::vector<bench_command_t> got = daemon.received();
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].controller, "LQI*");  // the registry's name, not the alias typed
  EXPECT_EQ(got[0].sender.rfind("velbench bench (", 0), 0U) << got[0].sender;
}

TEST(BenchCli, FilesGoAsAbsolutePathsAndShippedNamesAsTheyAre) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{}, {AckFor(c, true, "maneuver started", bench_status_t::ACTIVE, 1)}};
  });
  const std::string file = std::string(VELBENCH_SOURCE_DIR) + "/config/../config/cycles/nedc.csv";
  auto r = velbench::testing::RunCli(BenchArgs("start") + " --maneuver " + file + " --log run.lcmlog --duration 5");
  ASSERT_EQ(r.status, velbench::core::kExitOk) << r.out;
  r = velbench::testing::RunCli(BenchArgs("start") + " --maneuver nedc");
  ASSERT_EQ(r.status, velbench::core::kExitOk) << r.out;
  const std::vector<bench_command_t> got = daemon.received();
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].maneuver, std::string(VELBENCH_SOURCE_DIR) + "/config/cycles/nedc.csv");
  EXPECT_EQ(got[0].log_path, (std::filesystem::current_path() / "run.lcmlog").string());  // the CLI's directory
  EXPECT_EQ(got[0].duration_s, 5.0);
  EXPECT_EQ(got[0].controller, "");  // none given: the daemon's configuration
  EXPECT_EQ(got[1].maneuver, "nedc");
  EXPECT_EQ(got[1].log_path, "");
}

TEST(BenchCli, RejectedStartExitsWithTheRejectedCode) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{},
                  {AckFor(c, false, "START while ACTIVE: STOP the running maneuver first", bench_status_t::ACTIVE)}};
  });
  const auto r = velbench::testing::RunCli(BenchArgs("start") + " --maneuver wltc_class1");
  EXPECT_EQ(r.status, velbench::core::kExitRejected) << r.out;
  EXPECT_EQ(r.out, "rejected: START while ACTIVE: STOP the running maneuver first\n");
}

TEST(BenchCli, UnknownControllerIsBadInputAndNothingIsSent) {
  FakeDaemon daemon(TestPrefix(), [](const bench_command_t& c) {
    return Answer{{}, {AckFor(c, true, "maneuver started", bench_status_t::ACTIVE, 1)}};
  });
  const auto r = velbench::testing::RunCli(BenchArgs("start") + " --maneuver wltc_class1 --controller XY");
  EXPECT_EQ(r.status, velbench::core::kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("--controller 'XY': not a controller (PI, LQ, LQI or LQI*)"), std::string::npos) << r.out;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(daemon.received().empty());
}

TEST(BenchCli, StatusJsonHasTheAckAndTheHeartbeat) {
  FakeDaemon daemon(
      TestPrefix(),
      [](const bench_command_t& c) {
        return Answer{{}, {AckFor(c, true, "status", bench_status_t::ACTIVE, 2)}};
      },
      /*heartbeat=*/true);
  const auto r = velbench::testing::RunCliStdout(BenchArgs("status") + " --json", "/dev/null");
  ASSERT_EQ(r.status, velbench::core::kExitOk) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "STATUS");
  EXPECT_EQ(j["outcome"], "accepted");
  EXPECT_EQ(j["lifecycle"], "ACTIVE");
  EXPECT_EQ(j["status"]["state"], "RUNNING");
  EXPECT_EQ(j["status"]["maneuver"], "wltc_class1");
  EXPECT_EQ(j["status"]["trip_reason"], "CAN watchdog");
  EXPECT_EQ(j["status"]["progress"], daemon.Status().progress);
  EXPECT_TRUE(j.contains("version"));

  const auto text = velbench::testing::RunCli(BenchArgs("status"));
  ASSERT_EQ(text.status, velbench::core::kExitOk) << text.out;
  EXPECT_NE(text.out.find("accepted: STATUS (lifecycle ACTIVE)\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("maneuver:    2 wltc_class1, 25.0 % (153.0 of 611.0 s)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("trip reason: CAN watchdog"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("commands:    7 accepted, 3 rejected, 1 malformed"), std::string::npos) << text.out;
}

}  // namespace
