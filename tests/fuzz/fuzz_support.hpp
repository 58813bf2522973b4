// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers of the fuzz targets (tests/fuzz/*_fuzz.cpp).
//
// A target feeds the bytes to the parser exactly as the program does, catches only the error
// type the parser documents (the located "file:line: ..." error a user sees), and lets anything
// else escape: an escaped std::exception, a crash or a sanitizer report is a finding. On success
// it checks what the parser promises (finite values, increasing time, ...) with Require.
//
// Parsers that take a path read the input from a file written by InputFile (per process, under
// $TMPDIR or /tmp, removed at exit).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

namespace velbench::fuzz {

/// Aborts (a finding) with `what` when `ok` is false.
inline void Require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
  std::abort();
}

/// The input as text.
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Writes the input to this process's scratch file `<tmp>/velbench-fuzz-<pid>-<name>` (name with
/// the extension the parser expects, e.g. "cycle.csv") and returns its path.
inline std::string InputFile(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");  // NOLINT(concurrency-mt-unsafe): libFuzzer runs one thread
  std::string path = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/velbench-fuzz-" +
                     std::to_string(::getpid()) + "-" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  Require(static_cast<bool>(out), "the scratch input file is written");
  static const struct Remover {  // one scratch file per target and process
    std::string path;
    ~Remover() { std::remove(path.c_str()); }
  } remover{path};
  return path;
}

}  // namespace velbench::fuzz
