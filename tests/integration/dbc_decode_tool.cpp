// SPDX-License-Identifier: Apache-2.0
// Decodes a candump log with a DBC, for tests/integration/dbc_crosscheck.py to compare with
// cantools. One line per frame of a DBC message:
//   <frame index> <message> <hex> <signal>=<value> ...
// where <hex> is the payload re-encoded from the decoded values into a zeroed buffer of the
// message's DLC, so that the script checks Encode as well as Decode. Frames of ids not in the
// DBC print "<frame index> -". The first line is "# frames <n> malformed <m>".
//
// Usage: dbc_decode_tool <file.dbc> <candump.log>
#include <array>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "velbench/io/candump_log.hpp"
#include "velbench/io/dbc.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <file.dbc> <candump.log>\n", argv[0]);
    return 2;
  }
  try {
    const velbench::io::DbcDatabase db = velbench::io::LoadDbc(argv[1]);
    const velbench::io::CandumpReadResult log = velbench::io::ReadCandumpLog(argv[2]);
    std::printf("# frames %zu malformed %d\n", log.frames.size(), log.malformed_lines);
    for (std::size_t i = 0; i < log.frames.size(); ++i) {
      const velbench::io::CanFrame& f = log.frames[i];
      const velbench::io::DbcMessage* msg = db.FindMessageById(f.id, f.extended);
      if (msg == nullptr) {
        std::printf("%zu -\n", i);
        continue;
      }
      std::array<uint8_t, 64> again{};
      std::printf("%zu %s", i, msg->name.c_str());
      // Values first, hex after: the re-encoding must see every decoded value.
      std::string values;
      for (const auto& s : msg->signals) {
        const double v = s.Decode(f.data.data(), f.len);
        s.Encode(v, again.data());
        char buf[96];
        std::snprintf(buf, sizeof buf, " %s=%.17g", s.name.c_str(), v);
        values += buf;
      }
      std::printf(" ");
      for (std::size_t b = 0; b < msg->dlc; ++b) std::printf("%02X", again[b]);
      std::printf("%s\n", values.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dbc_decode_tool: %s\n", e.what());
    return 1;
  }
  return 0;
}
