// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/config_path.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

// The build's config/ and the install layout (GNUInstallDirs, relative to the prefix): set by
// src/CMakeLists.txt and cmake/VelbenchInstall.cmake.
#ifndef VELBENCH_CONFIG_DIR
#define VELBENCH_CONFIG_DIR "config"
#endif
#ifndef VELBENCH_INSTALL_BINDIR
#define VELBENCH_INSTALL_BINDIR "bin"
#endif
#ifndef VELBENCH_INSTALL_DATADIR
#define VELBENCH_INSTALL_DATADIR "share"
#endif
#ifndef VELBENCH_INSTALL_SYSCONFDIR
#define VELBENCH_INSTALL_SYSCONFDIR "etc"
#endif

namespace velbench::io {
namespace {

namespace fs = std::filesystem;

bool IsDirectory(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}

/// The install prefix of the running program: <prefix> when it is <prefix>/<bindir>/NAME, else
/// empty (a build tree, or a program that is not velbench's own, e.g. a user's test).
fs::path InstallPrefix() {
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path bindir(VELBENCH_INSTALL_BINDIR);
  fs::path prefix = exe.parent_path();
  for (auto it = bindir.end(); it != bindir.begin();) {
    --it;
    if (prefix.filename() != *it) return {};
    prefix = prefix.parent_path();
  }
  return prefix;
}

/// The install's configuration directories, in order (system configuration, shipped tree);
/// empty when the program is not installed.
struct InstallDirs {
  fs::path sysconf;
  fs::path shipped;
};

InstallDirs FindInstallDirs() {
  const fs::path prefix = InstallPrefix();
  if (prefix.empty()) return {};
  // GNUInstallDirs: the prefix /usr keeps its configuration in /etc, any other in <prefix>/etc.
  const fs::path sysconf = prefix == "/usr" ? fs::path("/etc") : prefix / VELBENCH_INSTALL_SYSCONFDIR;
  return {sysconf / "velbench", prefix / VELBENCH_INSTALL_DATADIR / "velbench" / "config"};
}

}  // namespace

std::string ConfigDir() {
  const char* env = std::getenv("VELBENCH_CONFIG_DIR");  // NOLINT(concurrency-mt-unsafe): nothing calls setenv
  if (env != nullptr && *env != '\0') return env;
  static const InstallDirs kInstall = FindInstallDirs();
  if (IsDirectory(kInstall.sysconf)) return kInstall.sysconf.string();
  if (IsDirectory(kInstall.shipped)) return kInstall.shipped.string();
  return VELBENCH_CONFIG_DIR;
}

std::string ConfigPath(const std::string& relative) { return ConfigDir() + "/" + relative; }

}  // namespace velbench::io
