// SPDX-License-Identifier: Apache-2.0
#pragma once
// FNV-1a, 64 bit: the checksum of NARX model files and the hash that keys a sweep's points. Not
// cryptographic; stable across platforms and runs (the same bytes give the same hash anywhere).
//
// Usage:
//   std::uint64_t h = core::Fnv1a64(text);      // 0xcbf29ce484222325 for ""
//   std::string hex = core::Fnv1a64Hex(text);   // 16 lower-case hex digits

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace velbench::core {

constexpr std::uint64_t Fnv1a64(std::string_view data) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : data) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// Fnv1a64(data) as 16 lower-case hex digits, as NARX files and sweep results write it.
inline std::string Fnv1a64Hex(std::string_view data) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(Fnv1a64(data)));
  return hex;
}

}  // namespace velbench::core
