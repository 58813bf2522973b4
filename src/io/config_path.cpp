// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/config_path.hpp"

#include <cstdlib>

#ifndef VELBENCH_CONFIG_DIR
#define VELBENCH_CONFIG_DIR "config"
#endif

namespace velbench::io {

std::string ConfigPath(const std::string& relative) {
  const char* env = std::getenv("VELBENCH_CONFIG_DIR");  // NOLINT(concurrency-mt-unsafe): nothing calls setenv
  const std::string dir = env != nullptr && *env != '\0' ? env : VELBENCH_CONFIG_DIR;
  return dir + "/" + relative;
}

}  // namespace velbench::io
