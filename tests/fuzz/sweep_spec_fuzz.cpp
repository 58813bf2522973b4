// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a sweep spec file (sweep::LoadSweepSpec, `velbench sweep SPEC.yaml`), then its
// expansion into points when it has at most 10,000 (what the runner does before any task).
// Errors are io::ConfigError (file:line: key: ...); a spec read must expand to exactly its point
// count, each point with its index and a distinct 16-hex-digit hash, every swept value as text.

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "fuzz_support.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/sweep/sweep.hpp"

namespace {

constexpr std::size_t kMaxExpanded = 10000;

std::size_t CountAtMost(const velbench::sweep::SweepSpec& spec, std::size_t limit) {
  std::size_t n = spec.configs.size();
  auto times = [&](std::size_t m) { n = (m == 0 || n <= limit / m) ? n * std::max<std::size_t>(1, m) : limit + 1; };
  times(spec.controllers.size());
  times(spec.cycles.size());
  times(spec.seeds.size());
  times(static_cast<std::size_t>(spec.draws));
  for (const auto& a : spec.grid) times(a.values.size());
  return n;
}

void CheckPoints(const velbench::sweep::SweepSpec& spec) {
  using velbench::fuzz::Require;
  const std::size_t count = CountAtMost(spec, kMaxExpanded);
  if (count > kMaxExpanded) return;
  const auto points = velbench::sweep::ExpandSweep(spec);
  Require(points.size() == count, "the expansion has the spec's point count");
  std::set<std::string> hashes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    Require(p.index == static_cast<std::int64_t>(i), "points are numbered in order");
    Require(p.hash.size() == 16 && p.hash.find_first_not_of("0123456789abcdef") == std::string::npos,
            "16 hex digits of hash");
    Require(hashes.insert(p.hash).second, "distinct points have distinct hashes");
    for (const auto& o : p.overrides) Require(!o.key.empty() && !o.value.empty(), "overrides name a key and a value");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = velbench::fuzz::InputFile(data, size, "sweep.yaml");
  try {
    CheckPoints(velbench::sweep::LoadSweepSpec(path));
  } catch (const velbench::io::ConfigError&) {
    // the located error a user sees
  }
  return 0;
}
