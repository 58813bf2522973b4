// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a NARX model file (narx::ParseNarxModel, what LoadNarxModel parses: `--narx FILE`).
// Errors are narx::NarxFileError. So that mutations reach past the checksum, the harness writes
// the right FNV-1a hash into the last "checksum fnv1a64 <16 characters>" line before parsing (the
// checksum test itself is a unit test). A model read is checked against narx_model.hpp: it
// validates, it is within the documented limits, it formats and parses back bit for bit, and the
// evaluator (narx_evaluator.hpp) gives finite moments for inputs within the limits, free run and
// one step.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fuzz_support.hpp"
#include "velbench/core/fnv1a.hpp"
#include "velbench/narx/narx_evaluator.hpp"
#include "velbench/narx/narx_model.hpp"

namespace {

using velbench::fuzz::Require;
namespace narx = velbench::narx;

// The text with its last checksum line's 16 characters replaced by the hash of what precedes it.
std::string WithChecksum(std::string text) {
  const std::string key = "checksum fnv1a64 ";
  for (std::size_t at = text.rfind(key); at != std::string::npos;
       at = at == 0 ? std::string::npos : text.rfind(key, at - 1)) {
    if (at != 0 && text[at - 1] != '\n' && text[at - 1] != '\r') continue;
    if (text.size() - at < key.size() + 16) return text;
    text.replace(at + key.size(), 16, velbench::core::Fnv1a64Hex(std::string_view(text).substr(0, at)));
    return text;
  }
  return text;
}

bool SameModel(const narx::NarxModel& a, const narx::NarxModel& b) {
  auto same = [](double x, double y) { return std::signbit(x) == std::signbit(y) && x == y; };
  bool ok = same(a.sample_period_s, b.sample_period_s) && same(a.y0, b.y0) && a.units() == b.units() &&
            a.description == b.description;
  for (int j = 0; ok && j < narx::kRegressors; ++j) {
    ok = same(a.mean[j], b.mean[j]) && same(a.scale[j], b.scale[j]) && same(a.linear[j], b.linear[j]);
  }
  for (int i = 0; ok && i < a.units(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    ok = same(a.translation[k], b.translation[k]) && same(a.output_weight[k], b.output_weight[k]);
    for (int j = 0; ok && j < narx::kRegressors; ++j) ok = same(a.dilation[k][j], b.dilation[k][j]);
  }
  return ok;
}

void CheckModel(const narx::NarxModel& m) {
  m.Validate();  // std::invalid_argument escapes: a finding
  Require(m.units() >= 0 && m.units() <= narx::kNarxMaxUnits, "units 0..kNarxMaxUnits");
  Require(std::isfinite(m.sample_period_s) && m.sample_period_s > 0.0, "a finite sample period > 0");
  Require(std::fabs(m.y0) <= narx::kNarxMaxMoment_nm, "|y0| within the moment limit");
  for (int j = 0; j < narx::kRegressors; ++j) {
    Require(m.scale[j] >= narx::kNarxMinScale && std::isfinite(m.mean[j]), "scale >= the floor, finite mean");
  }
  Require(SameModel(narx::ParseNarxModel(narx::FormatNarxModel(m), "formatted.narx"), m),
          "format -> parse is bit-exact");

  narx::NarxEvaluator ev(m);
  ev.Reset(0.0);
  const double inputs[][3] = {{0.0, 0.0, 0.0},
                              {narx::kNarxMaxSpeed_m_s, narx::kNarxMaxPedal_pct, narx::kNarxMaxWheelSpeed_rad_s},
                              {10.0, 50.0, 30.0},
                              {-narx::kNarxMaxSpeed_m_s, 0.0, -narx::kNarxMaxWheelSpeed_rad_s}};
  for (int k = 0; k < 12; ++k) {
    const double* in = inputs[k % 4];
    const double me = ev.Step(in[0], in[1], in[2]);
    Require(std::isfinite(me), "a finite free-run moment");
    Require(std::isfinite(ev.Step(in[0], in[1], in[2], 100.0)), "a finite one-step moment");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    CheckModel(narx::ParseNarxModel(WithChecksum(std::string(velbench::fuzz::AsText(data, size))), "fuzz.narx"));
  } catch (const narx::NarxFileError&) {
    // the located error a user sees
  }
  return 0;
}
