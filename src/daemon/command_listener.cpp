// SPDX-License-Identifier: Apache-2.0
#include "velbench/daemon/command_listener.hpp"

#include <cstdio>
#include <lcm/lcm-cpp.hpp>

#include "velbench/bench_command_t.hpp"
#include "velbench/io/lcm_channels.hpp"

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
  velbench::bench_command_t m;
  const int size = static_cast<int>(buffer->data_size);
  if (m.decode(buffer->data, 0, size) != size) {
    Push(Malformed("not a bench_command_t (" + std::to_string(size) + " bytes)"));
    return;
  }
  const std::optional<OperatorCommand> command = OperatorCommandFromCode(m.command);
  if (!command) {
    CommandItem item = Malformed("unknown command code " + std::to_string(m.command));
    item.request_id = m.request_id;
    item.code = m.command;
    Push(item);
    return;
  }
  CommandItem item;
  item.request_id = m.request_id;
  item.code = m.command;
  item.command = *command;
  if (o_.echo) {
    std::fprintf(stderr, "velbenchd: command %s%s%s (request %lld%s%s)\n", ToString(*command),
                 m.maneuver.empty() ? "" : " ", m.maneuver.c_str(), static_cast<long long>(m.request_id),
                 m.sender.empty() ? "" : ", from ", m.sender.c_str());
  }
  if (*command == OperatorCommand::kStart) {
    try {
      std::unique_ptr<Maneuver> prepared = factory_->Prepare(ToStartRequest(m));
      prepared->request_id = m.request_id;
      if (!prepared->log_path.empty() && publisher_ != nullptr) {
        prepared->log_token = ++log_tokens_;
        publisher_->PrepareManeuverLog(prepared->log_token, prepared->log_path);
      }
      item.maneuver = prepared.release();
    } catch (const std::exception& e) {
      item.invalid = true;
      item.reason.Set(e.what());  // the ack's 63 characters; the whole reason here:
      if (o_.echo) std::fprintf(stderr, "velbenchd: START rejected: %s\n", e.what());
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
