// SPDX-License-Identifier: Apache-2.0
#include "velbench/loop/bench_config.hpp"

#include <sstream>

#include "velbench/io/config_path.hpp"
#include "velbench/io/config_reader.hpp"

namespace velbench::loop {
namespace {

using io::ConfigError;
using io::ConfigFile;
using io::ConfigNode;
using io::Range;

// The physical ranges a bench engineer would accept (docs/configuration.md lists them): generous,
// but they keep 1e308 or 1e-300 out of the design and the simulation.
struct PlantKey {
  const char* key;
  double bench::ThreeMassParams::*field;
  Range range;
};
constexpr PlantKey kPlantKeys[] = {
    {"J_M_kgm2", &bench::ThreeMassParams::J_M_kgm2, {1e-3, 100.0}},
    {"J_S_kgm2", &bench::ThreeMassParams::J_S_kgm2, {0.0, 10.0}},
    {"J_W_kgm2", &bench::ThreeMassParams::J_W_kgm2, {1e-3, 100.0}},
    {"J_Ax_kgm2", &bench::ThreeMassParams::J_Ax_kgm2, {0.0, 10.0}},
    {"J_D_kgm2", &bench::ThreeMassParams::J_D_kgm2, {0.0, 10.0}},
    {"J_E_kgm2", &bench::ThreeMassParams::J_E_kgm2, {0.0, 10.0}},
    {"J_g_kgm2", &bench::ThreeMassParams::J_g_kgm2, {0.0, 10.0}},
    {"i_g", &bench::ThreeMassParams::i_g, {0.1, 50.0}},
    {"i_D", &bench::ThreeMassParams::i_D, {0.1, 50.0}},
    {"K_S_nm_per_rad", &bench::ThreeMassParams::K_S_nm_per_rad, {10.0, 1e8}},
    {"D_S_nms_per_rad", &bench::ThreeMassParams::D_S_nms_per_rad, {0.0, 1e5}},
    {"K_Ax_nm_per_rad", &bench::ThreeMassParams::K_Ax_nm_per_rad, {10.0, 1e8}},
    {"D_Ax_nms_per_rad", &bench::ThreeMassParams::D_Ax_nms_per_rad, {0.0, 1e5}},
};
constexpr Range kDeadTimeS{0.0, 0.1};
constexpr Range kWeight{1e-9, 1e15};    // LQ/LQI Q and R
constexpr Range kFixedGain{-1e9, 1e9};  // K, L, F of `gains: fixed`

// Reads the plant map. With `base`, every key is optional and defaults to base's value (used
// for control.design_plant, the model the fixed gains were designed on).
bench::ThreeMassParams ReadPlant(const ConfigNode& n, const bench::ThreeMassParams* base) {
  bench::ThreeMassParams p = base != nullptr ? *base : bench::ThreeMassParams{};
  for (const PlantKey& k : kPlantKeys) {
    p.*k.field = base != nullptr ? n.InRangeOr(k.key, p.*k.field, k.range) : n.InRange(k.key, k.range);
  }
  n.RejectUnknownKeys();
  return p;
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const ConfigNode& n, const std::string& key, Range range) {
  const auto v = n.Numbers(key, N, range);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
}

control::ControlConfig ReadControl(const ConfigNode& n, const bench::ThreeMassParams& plant,
                                   bench::ThreeMassParams* design_plant) {
  control::ControlConfig c;
  if (n.Has("design_plant")) {
    *design_plant = ReadPlant(n.Child("design_plant"), &plant);
  } else {
    (void)n.NumberOr("design_plant", 0.0);  // optional: marks the key as known
    *design_plant = plant;
  }
  c.source =
      n.Text("gains", {"design", "fixed"}) == "design" ? control::GainSource::kDesign : control::GainSource::kFixed;
  const ConfigNode lq = n.Child("lq");
  c.lq_weights.Q_diag = ReadVector<5>(lq, "Q_diag", kWeight);
  c.lq_weights.R = lq.InRange("R", kWeight);
  lq.RejectUnknownKeys();
  const ConfigNode lqi = n.Child("lqi");
  c.lqi_weights.Q_diag = ReadVector<6>(lqi, "Q_diag", kWeight);
  c.lqi_weights.R = lqi.InRange("R", kWeight);
  lqi.RejectUnknownKeys();
  const ConfigNode pi = n.Child("pi");
  c.pi.kp = pi.InRange("kp", {1e-3, 1e5});
  c.pi.ki = pi.InRange("ki", {0.0, 1e7});
  pi.RejectUnknownKeys();
  if (n.Has("fixed")) {
    const ConfigNode f = n.Child("fixed");
    c.fixed_lq.K = ReadVector<5>(f, "K_LQ", kFixedGain).transpose();
    c.fixed_lq.L = ReadVector<5>(f, "L_LQ", kFixedGain);
    c.fixed_lq.F = f.InRange("F_LQ", kFixedGain);
    const auto k = ReadVector<6>(f, "K_LQI", kFixedGain);
    c.fixed_lqi.K_x = k.head<5>().transpose();
    c.fixed_lqi.K_xi = k(5);
    c.fixed_lqi.L = ReadVector<5>(f, "L_LQI", kFixedGain);
    c.fixed_lqi.F = f.InRange("F_LQI", kFixedGain);
    f.RejectUnknownKeys();
  } else if (c.source == control::GainSource::kFixed) {
    n.Fail("fixed", "missing key 'fixed' (required with gains: fixed)");
  }
  n.RejectUnknownKeys();
  return c;
}

void ReadOptionalSections(const ConfigNode& root, BenchConfig& cfg) {
  if (const auto d = root.OptionalChild("differential")) {
    auto& p = cfg.differential;
    p.M_F0_nm = d->InRangeOr("M_F0_nm", p.M_F0_nm, {0.0, 1000.0});
    p.k_M = d->InRangeOr("k_M", p.k_M, {0.0, 1.0});
    p.k_dw_nms_per_rad = d->InRangeOr("k_dw_nms_per_rad", p.k_dw_nms_per_rad, {0.0, 1000.0});
    p.sign_smoothing_rad_s = d->InRangeOr("sign_smoothing_rad_s", p.sign_smoothing_rad_s, {1e-6, 10.0});
    d->RejectUnknownKeys();
  }
  if (const auto l = root.OptionalChild("limits")) {
    cfg.limits.machine_moment_nm = l->InRangeOr("machine_moment_nm", cfg.limits.machine_moment_nm, {1.0, 1e6});
    cfg.limits.drive_moment_nm = l->InRangeOr("drive_moment_nm", cfg.limits.drive_moment_nm, {1.0, 1e6});
    l->RejectUnknownKeys();
  }
  if (const auto m = root.OptionalChild("moment_control")) {
    cfg.moment.k_FF = m->InRangeOr("k_FF", cfg.moment.k_FF, {0.0, 10.0});
    cfg.moment.k_I_per_s = m->InRangeOr("k_I_per_s", cfg.moment.k_I_per_s, {0.0, 1e4});
    m->RejectUnknownKeys();
  }
  cfg.safety.machine_moment_limit_nm = cfg.limits.machine_moment_nm;
  if (const auto s = root.OptionalChild("safety")) {
    auto& p = cfg.safety;
    p.max_speed_rad_s = s->InRangeOr("max_speed_rad_s", p.max_speed_rad_s, {1.0, 1e4});
    p.max_tracking_error_rad_s = s->InRangeOr("max_tracking_error_rad_s", p.max_tracking_error_rad_s, {0.01, 1e4});
    p.max_saturation_s = s->InRangeOr("max_saturation_s", p.max_saturation_s, {1e-3, 60.0});
    p.ramp_nm_per_s = s->InRangeOr("ramp_nm_per_s", p.ramp_nm_per_s, {1.0, 1e8});
    s->RejectUnknownKeys();
  }
}

std::string Describe(const bench::ThreeMassParams& p) {
  std::ostringstream os;
  for (const PlantKey& k : kPlantKeys) os << (&k == kPlantKeys ? "" : ", ") << k.key << " " << p.*k.field;
  return os.str();
}

template <class Weights>
std::string Describe(const Weights& w) {
  std::ostringstream os;
  const Eigen::IOFormat flat(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", ", ");
  os << "Q_diag [" << w.Q_diag.transpose().format(flat) << "], R " << w.R;
  return os.str();
}

}  // namespace

control::BenchControllers BenchConfig::Controllers() const {
  try {
    return control::ResolveControllers(DesignModel(), control);
  } catch (const control::DesignError& e) {
    const bool lq = e.step() == "LQ design";
    throw ConfigError(source_file, gains_line, "control.gains",
                      std::string(e.what()) + " (design plant: " + Describe(design_plant) + "; control." +
                          (lq ? "lq: " + Describe(control.lq_weights) : "lqi: " + Describe(control.lqi_weights)) + ")");
  }
}

control::PlantModel BenchConfig::PlantModel() const {
  return control::PlantModel::FromPlant(bench::ThreeMassPlant<double>::FromTable(loop.plant));
}

control::PlantModel BenchConfig::DesignModel() const {
  return control::PlantModel::FromPlant(bench::ThreeMassPlant<double>::FromTable(design_plant));
}

BenchConfig LoadBenchConfig(const std::string& path, const io::ConfigOverrides& overrides) {
  const ConfigFile file(path, overrides);
  const ConfigNode& root = file.root();
  BenchConfig cfg;
  cfg.source_file = path;
  cfg.name = root.TextOr("name", "unnamed bench", {});
  cfg.loop.step_s = root.InRange("step_s", {1e-6, 1e-2});
  cfg.loop.plant = ReadPlant(root.Child("plant"), nullptr);
  const ConfigNode drive = root.Child("drive");
  cfg.loop.drive.alpha_t_rad_s = drive.InRange("alpha_t_rad_s", {1.0, 1e5});
  cfg.loop.T_d_s = drive.InRange("T_d_s", kDeadTimeS);
  drive.RejectUnknownKeys();
  const ConfigNode sensor = root.Child("sensor");
  cfg.loop.T_m_s = sensor.InRange("T_m_s", kDeadTimeS);
  cfg.loop.encoder.counts_per_rev = sensor.IntegerOr("encoder_counts_per_rev", 0, 0, 1LL << 30);
  sensor.RejectUnknownKeys();
  const ConfigNode control = root.Child("control");
  cfg.control = ReadControl(control, cfg.loop.plant, &cfg.design_plant);
  cfg.gains_line = control.LineOf("gains");
  cfg.differential.i_D = cfg.loop.plant.i_D;
  ReadOptionalSections(root, cfg);
  root.RejectUnknownKeys();
  return cfg;
}

bench::TwoWheelParams BenchConfig::TwoWheel() const { return {loop, loop, differential}; }

std::string DefaultBenchConfigPath() { return io::ConfigPath("bench/default.yaml"); }

}  // namespace velbench::loop
