// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs the velbench CLI as a separate process and captures its output and exit status.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace velbench::testing {

struct CliResult {
  int status;
  std::string out;  ///< stdout and stderr (RunCliStdout: stdout only)
};

inline CliResult RunShell(const std::string& cmd) {
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int raw = pipe != nullptr ? pclose(pipe) : -1;
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

inline CliResult RunCli(const std::string& args) { return RunShell(std::string(VELBENCH_CLI) + " " + args + " 2>&1"); }

/// stdout alone, stderr into `stderr_path`: --json output must be nothing but the JSON.
inline CliResult RunCliStdout(const std::string& args, const std::string& stderr_path) {
  return RunShell(std::string(VELBENCH_CLI) + " " + args + " 2>" + stderr_path);
}

}  // namespace velbench::testing
