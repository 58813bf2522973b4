#pragma once
// Runs the velbench CLI as a separate process and captures its output and exit status.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace velbench::testing {

struct CliResult {
  int status;
  std::string out;  ///< stdout and stderr
};

inline CliResult RunCli(const std::string& args) {
  const std::string cmd = std::string(VELBENCH_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int raw = pipe != nullptr ? pclose(pipe) : -1;
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

}  // namespace velbench::testing
