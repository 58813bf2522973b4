// SPDX-License-Identifier: Apache-2.0
// Fuzz target: a bench configuration file (loop::LoadBenchConfig, `--bench FILE.yaml`), then what
// every program does with it: loop::BenchSetup::FromConfig (the controllers designed or the fixed
// gains taken). Errors are io::ConfigError (file:line: key: ...), a failed design included; a
// configuration read is checked against the ranges docs/configuration.md promises.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "velbench/io/config_reader.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_setup.hpp"

namespace {

template <class Matrix>
bool AllFinite(const Matrix& m) {
  return m.allFinite();
}

void CheckPromises(const velbench::loop::BenchConfig& cfg, const velbench::loop::BenchSetup& setup) {
  using velbench::fuzz::Require;
  const auto& loop = cfg.loop;
  Require(loop.step_s >= 1e-6 && loop.step_s <= 1e-2 && setup.step_s == loop.step_s, "step_s in [1e-6, 1e-2]");
  Require(loop.T_d_s >= 0.0 && loop.T_d_s <= 0.1 && loop.T_m_s >= 0.0 && loop.T_m_s <= 0.1, "dead times in [0, 0.1]");
  Require(loop.plant.J_M_kgm2 > 0.0 && loop.plant.J_W_kgm2 > 0.0 && loop.plant.i_g > 0.0 && loop.plant.i_D > 0.0 &&
              loop.plant.K_S_nm_per_rad > 0.0 && loop.plant.K_Ax_nm_per_rad > 0.0,
          "positive inertias, ratios and stiffnesses");
  Require(loop.drive.alpha_t_rad_s > 0.0 && loop.encoder.counts_per_rev >= 0, "positive drive bandwidth");
  Require(cfg.limits.machine_moment_nm >= 1.0 && cfg.limits.drive_moment_nm >= 1.0 &&
              cfg.safety.machine_moment_limit_nm == cfg.limits.machine_moment_nm,
          "moment limits >= 1 N*m, the safety monitor's limit the machine's");
  Require(cfg.safety.max_speed_rad_s > 0.0 && cfg.safety.max_saturation_s > 0.0 && cfg.safety.ramp_nm_per_s > 0.0,
          "positive safety limits");
  const auto& g = setup.gains;
  Require(std::isfinite(g.pi.kp) && std::isfinite(g.pi.ki), "finite PI gains");
  Require(AllFinite(g.lq.K) && AllFinite(g.lq.L) && std::isfinite(g.lq.F), "finite LQ gains");
  Require(AllFinite(g.lqi.K_x) && std::isfinite(g.lqi.K_xi) && AllFinite(g.lqi.L) && std::isfinite(g.lqi.F),
          "finite LQI gains");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = velbench::fuzz::InputFile(data, size, "bench.yaml");
  try {
    const velbench::loop::BenchConfig cfg = velbench::loop::LoadBenchConfig(path);
    const velbench::loop::BenchSetup setup = velbench::loop::BenchSetup::FromConfig(cfg);
    CheckPromises(cfg, setup);
  } catch (const velbench::io::ConfigError&) {
    // the located error a user sees
  }
  return 0;
}
