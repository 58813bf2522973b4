// SPDX-License-Identifier: Apache-2.0
// Fuzz target: NARX identification data (narx::LoadNarxCsv, `velbench narx train --data FILE.csv`).
// Errors are narx::NarxDataError; a record read is checked against narx_data.hpp: at least
// kMinSamples rows, one value per row in each column, finite values, pedal 0..100 %, strictly
// increasing and uniform time, a finite sample period > 0, and ValidateNarxData accepting it.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "velbench/narx/narx_data.hpp"

namespace {

using velbench::fuzz::Require;
namespace narx = velbench::narx;

void CheckData(const narx::NarxData& d) {
  const std::size_t n = d.size();
  Require(n >= narx::kMinSamples, "at least kMinSamples rows");
  Require(d.vx_m_s.size() == n && d.pedal_pct.size() == n && d.omega_rad_s.size() == n && d.me_nm.size() == n,
          "one value per row in every column");
  Require(std::isfinite(d.sample_period_s) && d.sample_period_s > 0.0, "a finite sample period > 0");
  for (std::size_t k = 0; k < n; ++k) {
    Require(std::isfinite(d.t_s[k]) && std::isfinite(d.vx_m_s[k]) && std::isfinite(d.omega_rad_s[k]) &&
                std::isfinite(d.me_nm[k]),
            "finite values");
    Require(d.pedal_pct[k] >= -1e-9 && d.pedal_pct[k] <= 100.0 + 1e-9, "pedal 0..100 %");
    Require(k == 0 || d.t_s[k] > d.t_s[k - 1], "strictly increasing time");
  }
  narx::ValidateNarxData(d, "fuzz.csv");  // NarxDataError here is a finding: the reader accepted it
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = velbench::fuzz::InputFile(data, size, "narx.csv");
  narx::NarxData d;
  try {
    d = narx::LoadNarxCsv(path);
  } catch (const narx::NarxDataError&) {
    return 0;  // the located error a user sees
  }
  CheckData(d);
  return 0;
}
