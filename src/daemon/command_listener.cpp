// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/command_listener.hpp"

#include <cstdio>
#include <lcm/lcm-cpp.hpp>

#include "velbench/bench_command_t.hpp"
#include "velbench/io/lcm_channels.hpp"
#include "velbench/io/lcm_wire.hpp"

namespace velbench::daemon {
namespace {

CommandItem Malformed(const std::string& why) {
  CommandItem item;
  item.malformed = true;
  item.reason.Set("malformed: " + why);
  return item;
}

StartRequest ToStartRequest(const velbench::bench_command_t& m) {
  return {.maneuver = m.maneuver, .controller = m.controller, .log_path = m.log_path, .duration_s = m.duration_s};
}

}  // namespace

ParsedCommand ParseCommandMessage(const void* data, int size) {
  ParsedCommand parsed;
  // The encoding checked first (io/lcm_wire.hpp): lcm-gen's decode trusts the string lengths.
  // Fields: hash, utime, request_id, command; maneuver, controller, log_path; duration_s, sender.
  io::LcmWire wire(data, size);
  wire.Fixed(8).Fixed(8).Fixed(8).Fixed(1).String().String().String().Fixed(8).String();
  const bool well_formed = wire.ok();
  velbench::bench_command_t m;
  if (!well_formed || m.decode(data, 0, size) != size) {
    parsed.item = Malformed("not a bench_command_t (" + std::to_string(size) + " bytes)");
    return parsed;
  }
  const std::optional<OperatorCommand> command = OperatorCommandFromCode(m.command);
  CommandItem& item = parsed.item;
  if (command) {
    item.command = *command;
  } else {
    item = Malformed("unknown command code " + std::to_string(m.command));
  }
  item.request_id = m.request_id;
  item.code = m.command;
  if (!command) return parsed;
  parsed.start = ToStartRequest(m);
  parsed.sender = m.sender;
  return parsed;
}

std::string PrepareStart(const ManeuverFactory& factory, const StartRequest& start, CommandItem& item) {
  try {
    std::unique_ptr<Maneuver> prepared = factory.Prepare(start);
    prepared->request_id = item.request_id;
    item.maneuver = prepared.release();
    return {};
  } catch (const std::exception& e) {
    item.invalid = true;
    item.reason.Set(e.what());  // the ack's 63 characters; the whole reason returned
    return e.what();
  }
}

CommandListener::CommandListener(const CommandListenerOptions& options, const ManeuverFactory* factory,
                                 rt::LcmPublisher* publisher)
    : o_(options),
      factory_(factory),
      publisher_(publisher),
      channel_(options.channel_prefix + io::kCommandChannel),
      lcm_(std::make_unique<lcm::LCM>(options.url)) {
  if (!lcm_->good()) throw std::runtime_error("LCM: cannot open '" + options.url + "' for the operator commands");
  lcm_->subscribe(channel_, &CommandListener::OnMessage, this);
}

CommandListener::~CommandListener() { Stop(); }

void CommandListener::Start() {
  thread_ = std::thread([this] { ThreadMain(); });
}

void CommandListener::Stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
  CommandItem item;
  while (queue_.TryPop(item)) delete item.maneuver;
}

void CommandListener::ThreadMain() {
  while (!stop_.load(std::memory_order_relaxed)) lcm_->handleTimeout(10);  // Stop() waits at most this
}

void CommandListener::OnMessage(const lcm::ReceiveBuffer* buffer, const std::string&) {
  ParsedCommand parsed = ParseCommandMessage(buffer->data, static_cast<int>(buffer->data_size));
  CommandItem& item = parsed.item;
  if (item.malformed) {
    Push(item);
    return;
  }
  if (o_.echo) {
    const std::string& maneuver = parsed.start.maneuver;
    std::fprintf(stderr, "velbenchd: command %s%s%s (request %lld%s%s)\n", ToString(item.command),
                 maneuver.empty() ? "" : " ", maneuver.c_str(), static_cast<long long>(item.request_id),
                 parsed.sender.empty() ? "" : ", from ", parsed.sender.c_str());
  }
  if (item.command == OperatorCommand::kStart) {
    const std::string why = PrepareStart(*factory_, parsed.start, item);
    if (!why.empty() && o_.echo) std::fprintf(stderr, "velbenchd: START rejected: %s\n", why.c_str());
    if (item.maneuver != nullptr && !item.maneuver->log_path.empty() && publisher_ != nullptr) {
      item.maneuver->log_token = ++log_tokens_;
      publisher_->PrepareManeuverLog(item.maneuver->log_token, item.maneuver->log_path);
    }
  }
  Push(item);
}

void CommandListener::Push(CommandItem item) {
  if (queue_.TryPush(item)) return;
  dropped_.fetch_add(1, std::memory_order_relaxed);
  delete item.maneuver;
}

}  // namespace velbench::daemon
