// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the shipped configuration lives, so that a build tree, a prefix install (also moved
// elsewhere) and the Debian package each find their own copy without being told.
//
// Usage:
//   std::string dbc = ConfigPath("can/vehicle.dbc");   // "<config dir>/can/vehicle.dbc"
//   std::string dir = ConfigDir();                     // the directory ConfigPath uses
//
// The directory is the first of these that applies (docs/deployment.md "Where the configuration
// comes from"); the first existing directory wins as a whole, files are not mixed across them:
//   1. $VELBENCH_CONFIG_DIR, if set and not empty (read at every call);
//   2. the install's system configuration, if the running program is installed (its folder is
//      <prefix>/bin) and the directory exists: /etc/velbench for the prefix /usr (the Debian
//      package), <prefix>/etc/velbench for any other prefix (never /etc/velbench, so a prefix
//      install next to the package keeps its own files);
//   3. the install tree's <prefix>/share/velbench/config, if it exists;
//   4. the build's configuration directory (CMake VELBENCH_CONFIG_DIR: the source tree's config/).
// The program's location is /proc/self/exe with symbolic links resolved, looked up once.

#include <string>

namespace velbench::io {

std::string ConfigDir();
std::string ConfigPath(const std::string& relative);

}  // namespace velbench::io
