// SPDX-License-Identifier: Apache-2.0
#pragma once
// The operator's commands into the bench daemon (docs/daemon.md "Operator commands"): a thread
// of its own subscribes to <prefix>VELBENCH_COMMAND (bench_command_t), decodes each command,
// prepares what a START needs (daemon/maneuver.hpp: allocates, reads files; never on the loop
// thread) and queues it for the loop, which decides by its lifecycle state and answers on
// VELBENCH_COMMAND_ACK (daemon/bench_server.hpp). A datagram that does not decode as a
// bench_command_t, or an unknown command code, is queued as malformed: the loop counts it and
// rejects it (request_id -1 when it could not be read). Never fatal.
//
// LCM has no authentication: anyone on the bench network can command the bench. Keep that
// network isolated (docs/deployment.md); ESTOP is always accepted.
//
// Usage:
//   CommandListener listener({.url = c.lcm_url, .channel_prefix = c.channel_prefix}, &factory, &publisher);
//   listener.Start();
//   loop thread:  CommandItem item;  while (listener.TryTake(item)) ...;
//   listener.Stop();   // joins; a START still queued is destroyed here

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "velbench/core/spsc_queue.hpp"
#include "velbench/daemon/bench_lifecycle.hpp"
#include "velbench/daemon/maneuver.hpp"
#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/telemetry/messages.hpp"

namespace lcm {
class LCM;
class ReceiveBuffer;
}  // namespace lcm

namespace velbench::daemon {

/// One command for the loop; trivially copyable (it goes through an SPSC queue).
struct CommandItem {
  std::int64_t request_id = -1;
  std::int8_t code = -1;  ///< bench_command_t.command as received
  OperatorCommand command = OperatorCommand::kStatus;
  bool malformed = false;  ///< not a bench_command_t, or an unknown code
  bool invalid = false;    ///< a START that cannot run (reason says why)
  telemetry::FixedText reason;
  Maneuver* maneuver = nullptr;  ///< START: prepared; the taker owns it
};

/// One bench_command_t payload decoded and classified (OnMessage's first half, without LCM; the
/// fuzz target tests/fuzz/lcm_command_fuzz.cpp): `item` is malformed (not a bench_command_t, an
/// unknown code) or carries the request id, code and command; a START's fields are in `start`.
struct ParsedCommand {
  CommandItem item;
  StartRequest start;  ///< START: what to prepare (PrepareStart)
  std::string sender;  ///< bench_command_t.sender, for the echo
};
ParsedCommand ParseCommandMessage(const void* data, int size);

/// A START's second half: `factory` prepares `start` into item.maneuver (request id set), or the
/// item becomes invalid with the reason, which is also returned whole (empty: prepared). Reads
/// the maneuver's file; a non-empty log_path is created if missing (ManeuverFactory::Prepare).
std::string PrepareStart(const ManeuverFactory& factory, const StartRequest& start, CommandItem& item);

struct CommandListenerOptions {
  std::string url;             ///< the LCM URL (the daemon's lcm.url)
  std::string channel_prefix;  ///< as the publisher's
  bool echo = true;            ///< print each command received on stderr
};

class CommandListener {
 public:
  static constexpr std::size_t kQueueCapacity = 64;

  /// Opens LCM and subscribes (throws std::runtime_error naming the URL); `factory` prepares
  /// STARTs, `publisher` (may be null: no maneuver logs) gets the log path of a START that asks
  /// for one (rt::LcmPublisher::PrepareManeuverLog); both must outlive the listener. No thread yet.
  CommandListener(const CommandListenerOptions& options, const ManeuverFactory* factory, rt::LcmPublisher* publisher);
  ~CommandListener();
  CommandListener(const CommandListener&) = delete;
  CommandListener& operator=(const CommandListener&) = delete;

  void Start();
  /// Joins the thread; destroys the maneuvers of STARTs still queued. Idempotent.
  void Stop();

  /// Loop thread: the next command, oldest first. No allocation, no lock.
  bool TryTake(CommandItem& out) { return queue_.TryPop(out); }
  /// Commands dropped because the queue was full (the loop did not take them).
  long long dropped() const { return dropped_.load(std::memory_order_relaxed); }
  const std::string& channel() const { return channel_; }

 private:
  void ThreadMain();
  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void Push(CommandItem item);

  CommandListenerOptions o_;
  const ManeuverFactory* factory_;
  rt::LcmPublisher* publisher_;
  std::int64_t log_tokens_ = 0;  // the last maneuver log token handed out
  std::string channel_;
  std::unique_ptr<lcm::LCM> lcm_;
  core::SpscQueue<CommandItem, kQueueCapacity> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<long long> dropped_{0};
  std::thread thread_;
};

}  // namespace velbench::daemon
