// SPDX-License-Identifier: Apache-2.0
#pragma once
// An errno value as text, "EADDRINUSE: Address already in use": the one way every module says
// why a system call failed. Thread-safe (glibc's strerrorname_np/strerrordesc_np return static
// strings; std::strerror may write a shared buffer, and the daemon's I/O threads fail concurrently).
//
// Usage:
//   if (bind(fd, ...) != 0) throw CanBusError(url, "cannot bind: " + core::ErrnoText(errno));

#include <cstring>
#include <string>

namespace velbench::core {

inline std::string ErrnoText(int err) {
  const char* name = strerrorname_np(err);
  const char* text = strerrordesc_np(err);
  if (name == nullptr || text == nullptr) return "error " + std::to_string(err);
  return std::string(name) + ": " + text;
}

}  // namespace velbench::core
