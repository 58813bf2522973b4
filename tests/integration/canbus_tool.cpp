// SPDX-License-Identifier: Apache-2.0
// The CAN transports and the SignalMailbox from the command line, for the Python cross-checks
// against cantools and python-can (tests/integration/vehicle_dbc_crosscheck.py,
// canbus_log_crosscheck.py).
//
// Usage:
//   canbus_tool decode DBC LOG
//       Replays LOG through the log: transport (fast) into a SignalMailbox of every signal of DBC;
//       per frame "<index> <message> <signal>=<value> ..." ("<index> -" for ids not in the DBC),
//       then "# frames <n> malformed <m> out_of_range <k> nan <j>".
//   canbus_tool encode DBC MESSAGE SIG=VALUE...
//   canbus_tool encode DBC -
//       Encodes physical values (unset signals: raw 0) into a frame of the message's DLC and
//       prints it as a candump line; with '-', one "MESSAGE SIG=VALUE..." per stdin line.
//   canbus_tool replay URL [IDLE_S]
//       Prints every frame the bus receives as a candump line (interface "bus", time as the bus
//       gives it) until a log bus ends or IDLE_S (default 1) seconds pass without a frame; then
//       "# frames <n> malformed <m>".
#include <array>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "velbench/can/can_bus.hpp"
#include "velbench/can/can_receiver.hpp"
#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"
#include "velbench/io/text_fields.hpp"

namespace {

using namespace velbench;

int Usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s decode DBC LOG\n"
               "       %s encode DBC MESSAGE SIG=VALUE... | encode DBC -\n"
               "       %s replay URL [IDLE_S]\n",
               argv0, argv0, argv0);
  return 2;
}

int Decode(const std::string& dbc_path, const std::string& log_path) {
  const io::DbcDatabase db = io::LoadDbc(dbc_path);
  std::vector<can::SignalName> names;
  for (const auto& m : db.messages) {
    for (const auto& s : m.signals) names.push_back({m.name, s.name});
  }
  can::SignalMailbox mailbox(db, names);
  const std::unique_ptr<can::CanBus> bus = can::OpenCanBus("log:" + log_path + "?fast");
  long long index = 0;
  can::TimedFrame rx[64];
  while (!bus->at_end()) {
    const int n = bus->Receive(rx, 64, 0.0);
    for (int i = 0; i < n; ++i, ++index) {
      const can_frame& f = rx[i].frame;
      mailbox.Update(f, rx[i].time_s);
      const bool extended = (f.can_id & CAN_EFF_FLAG) != 0;
      const io::DbcMessage* msg = db.FindMessageById(f.can_id & (extended ? CAN_EFF_MASK : CAN_SFF_MASK), extended);
      if (msg == nullptr) {
        std::printf("%lld -\n", index);
        continue;
      }
      std::printf("%lld %s", index, msg->name.c_str());
      for (std::size_t k = 0; k < mailbox.size(); ++k) {
        if (mailbox.name(k).message == msg->name)
          std::printf(" %s=%.17g", mailbox.name(k).signal.c_str(), mailbox[k].value);
      }
      std::printf("\n");
    }
  }
  std::printf("# frames %lld malformed %lld out_of_range %lld nan %lld\n", index,
              bus->malformed() + mailbox.malformed(), mailbox.out_of_range(), mailbox.nan_count());
  return 0;
}

// "MESSAGE SIG=VALUE..." -> candump line; throws std::runtime_error naming what is wrong.
std::string EncodeLine(const io::DbcDatabase& db, const std::vector<std::string>& words, double time_s) {
  if (words.empty()) throw std::runtime_error("no message given");
  const io::DbcMessage* msg = db.FindMessage(words[0]);
  if (msg == nullptr) throw std::runtime_error("no message '" + words[0] + "' in " + db.source);
  io::CanFrame frame;
  frame.id = msg->id;
  frame.extended = msg->extended;
  frame.len = msg->dlc;
  frame.time_s = time_s;
  for (std::size_t i = 1; i < words.size(); ++i) {
    const auto eq = words[i].find('=');
    const io::DbcSignal* sig = eq == std::string::npos ? nullptr : msg->FindSignal(words[i].substr(0, eq));
    double value = 0.0;
    if (sig == nullptr || !io::ParseNumber(words[i].substr(eq + 1), value)) {
      throw std::runtime_error("'" + words[i] + "': expected SIGNAL=NUMBER with a signal of " + msg->name);
    }
    sig->Encode(value, frame.data.data());
  }
  return io::FormatCandumpLine(frame, "can0");
}

int Encode(const std::string& dbc_path, const std::vector<std::string>& args) {
  const io::DbcDatabase db = io::LoadDbc(dbc_path);
  if (args.size() == 1 && args[0] == "-") {
    std::string line;
    for (long long k = 0; std::getline(std::cin, line); ++k) {
      std::istringstream words_in(line);
      std::vector<std::string> words;
      for (std::string w; words_in >> w;) words.push_back(w);
      if (words.empty()) continue;
      std::printf("%s\n", EncodeLine(db, words, static_cast<double>(k) * 1e-3).c_str());
    }
    return 0;
  }
  std::printf("%s\n", EncodeLine(db, args, 0.0).c_str());
  return 0;
}

int Replay(const std::string& url, double idle_s) {
  const std::unique_ptr<can::CanBus> bus = can::OpenCanBus(url);
  long long frames = 0;
  can::TimedFrame rx[64];
  double last = can::MonotonicSeconds();
  while (!bus->at_end() && can::MonotonicSeconds() - last < idle_s) {
    const int n = bus->Receive(rx, 64, 0.05);
    if (n > 0) last = can::MonotonicSeconds();
    for (int i = 0; i < n; ++i, ++frames) {
      if ((rx[i].frame.can_id & CAN_ERR_FLAG) != 0) {
        std::printf("error frame %08X\n", rx[i].frame.can_id);
        continue;
      }
      std::printf("%s\n", io::FormatCandumpLine(can::FromLinuxFrame(rx[i].frame, rx[i].time_s), "bus").c_str());
    }
  }
  std::printf("# frames %lld malformed %lld\n", frames, bus->malformed());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 3 && args[0] == "decode") return Decode(args[1], args[2]);
    if (args.size() >= 3 && args[0] == "encode") return Encode(args[1], {args.begin() + 2, args.end()});
    if ((args.size() == 2 || args.size() == 3) && args[0] == "replay") {
      double idle_s = 1.0;
      if (args.size() == 3 && !io::ParseNumber(args[2], idle_s)) return Usage(argv[0]);
      return Replay(args[1], idle_s);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canbus_tool: %s\n", e.what());
    return 1;
  }
  return Usage(argv[0]);
}
