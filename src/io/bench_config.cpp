#include "velbench/io/bench_config.hpp"

#include <cstdlib>

#include "velbench/io/config_reader.hpp"

#ifndef VELBENCH_CONFIG_DIR
#define VELBENCH_CONFIG_DIR "config"
#endif

namespace velbench::io {
namespace {

// Reads the plant map. With `base`, every key is optional and defaults to base's value (used
// for control.design_plant, the model the fixed gains were designed on).
bench::ThreeMassParams ReadPlant(const ConfigNode& n, const bench::ThreeMassParams* base) {
  bench::ThreeMassParams p = base != nullptr ? *base : bench::ThreeMassParams{};
  auto read = [&](const char* key, double& field, bool positive) {
    if (base != nullptr && !n.Has(key)) {
      (void)n.NumberOr(key, field);  // marks the key as known
      return;
    }
    field = positive ? n.Positive(key) : n.NonNegative(key);
  };
  read("J_M_kgm2", p.J_M_kgm2, true);
  read("J_S_kgm2", p.J_S_kgm2, false);
  read("J_W_kgm2", p.J_W_kgm2, true);
  read("J_Ax_kgm2", p.J_Ax_kgm2, false);
  read("J_D_kgm2", p.J_D_kgm2, false);
  read("J_E_kgm2", p.J_E_kgm2, false);
  read("J_g_kgm2", p.J_g_kgm2, false);
  read("i_g", p.i_g, true);
  read("i_D", p.i_D, true);
  read("K_S_nm_per_rad", p.K_S_nm_per_rad, true);
  read("D_S_nms_per_rad", p.D_S_nms_per_rad, false);
  read("K_Ax_nm_per_rad", p.K_Ax_nm_per_rad, true);
  read("D_Ax_nms_per_rad", p.D_Ax_nms_per_rad, false);
  n.RejectUnknownKeys();
  return p;
}

template <int N>
Eigen::Matrix<double, N, 1> ReadPositiveVector(const ConfigNode& n, const std::string& key) {
  const auto v = n.Numbers(key, N);
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!(v[static_cast<std::size_t>(i)] > 0.0)) n.Fail(key, "weights must be > 0");
    out(i) = v[static_cast<std::size_t>(i)];
  }
  return out;
}

Eigen::Matrix<double, 5, 1> ReadVector5(const ConfigNode& n, const std::string& key) {
  const auto v = n.Numbers(key, 5);
  return Eigen::Map<const Eigen::Matrix<double, 5, 1>>(v.data());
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
  c.source = n.Text("gains", {"design", "fixed"}) == "design" ? control::GainSource::kDesign
                                                              : control::GainSource::kFixed;
  const ConfigNode lq = n.Child("lq");
  c.lq_weights.Q_diag = ReadPositiveVector<5>(lq, "Q_diag");
  c.lq_weights.R = lq.Positive("R");
  lq.RejectUnknownKeys();
  const ConfigNode lqi = n.Child("lqi");
  c.lqi_weights.Q_diag = ReadPositiveVector<6>(lqi, "Q_diag");
  c.lqi_weights.R = lqi.Positive("R");
  lqi.RejectUnknownKeys();
  const ConfigNode pi = n.Child("pi");
  c.pi.kp = pi.Positive("kp");
  c.pi.ki = pi.NonNegative("ki");
  pi.RejectUnknownKeys();
  if (n.Has("fixed")) {
    const ConfigNode f = n.Child("fixed");
    c.fixed_lq.K = ReadVector5(f, "K_LQ").transpose();
    c.fixed_lq.L = ReadVector5(f, "L_LQ");
    c.fixed_lq.F = f.Number("F_LQ");
    const auto k = f.Numbers("K_LQI", 6);
    for (int i = 0; i < 5; ++i) c.fixed_lqi.K_x(i) = k[static_cast<std::size_t>(i)];
    c.fixed_lqi.K_xi = k[5];
    c.fixed_lqi.L = ReadVector5(f, "L_LQI");
    c.fixed_lqi.F = f.Number("F_LQI");
    f.RejectUnknownKeys();
  } else if (c.source == control::GainSource::kFixed) {
    n.Fail("fixed", "missing key 'fixed' (required with gains: fixed)");
  }
  n.RejectUnknownKeys();
  return c;
}

}  // namespace

control::PlantModel BenchConfig::PlantModel() const {
  return control::PlantModel::FromPlant(bench::ThreeMassPlant<double>::FromTable(loop.plant));
}

control::PlantModel BenchConfig::DesignModel() const {
  return control::PlantModel::FromPlant(bench::ThreeMassPlant<double>::FromTable(design_plant));
}

BenchConfig LoadBenchConfig(const std::string& path) {
  const ConfigFile file(path);
  const ConfigNode& root = file.root();
  BenchConfig cfg;
  cfg.source_file = path;
  cfg.name = root.TextOr("name", "unnamed bench", {});
  cfg.loop.step_s = root.Positive("step_s");
  cfg.loop.plant = ReadPlant(root.Child("plant"), nullptr);
  const ConfigNode drive = root.Child("drive");
  cfg.loop.drive.alpha_t_rad_s = drive.Positive("alpha_t_rad_s");
  cfg.loop.T_d_s = drive.NonNegative("T_d_s");
  drive.RejectUnknownKeys();
  const ConfigNode sensor = root.Child("sensor");
  cfg.loop.T_m_s = sensor.NonNegative("T_m_s");
  cfg.loop.encoder.counts_per_rev = sensor.IntegerOr("encoder_counts_per_rev", 0, 0);
  sensor.RejectUnknownKeys();
  cfg.control = ReadControl(root.Child("control"), cfg.loop.plant, &cfg.design_plant);
  cfg.differential.i_D = cfg.loop.plant.i_D;
  if (const auto d = root.OptionalChild("differential")) {
    cfg.differential.M_F0_nm = d->NonNegativeOr("M_F0_nm", cfg.differential.M_F0_nm);
    cfg.differential.k_M = d->NonNegativeOr("k_M", cfg.differential.k_M);
    cfg.differential.k_dw_nms_per_rad = d->NonNegativeOr("k_dw_nms_per_rad", cfg.differential.k_dw_nms_per_rad);
    cfg.differential.sign_smoothing_rad_s = d->PositiveOr("sign_smoothing_rad_s", cfg.differential.sign_smoothing_rad_s);
    d->RejectUnknownKeys();
  }
  if (const auto l = root.OptionalChild("limits")) {
    cfg.limits.machine_moment_nm = l->PositiveOr("machine_moment_nm", cfg.limits.machine_moment_nm);
    cfg.limits.drive_moment_nm = l->PositiveOr("drive_moment_nm", cfg.limits.drive_moment_nm);
    l->RejectUnknownKeys();
  }
  if (const auto m = root.OptionalChild("moment_control")) {
    cfg.moment.k_FF = m->NonNegativeOr("k_FF", cfg.moment.k_FF);
    cfg.moment.k_I_per_s = m->NonNegativeOr("k_I_per_s", cfg.moment.k_I_per_s);
    m->RejectUnknownKeys();
  }
  cfg.safety.machine_moment_limit_nm = cfg.limits.machine_moment_nm;
  if (const auto s = root.OptionalChild("safety")) {
    cfg.safety.max_speed_rad_s = s->PositiveOr("max_speed_rad_s", cfg.safety.max_speed_rad_s);
    cfg.safety.max_tracking_error_rad_s = s->PositiveOr("max_tracking_error_rad_s", cfg.safety.max_tracking_error_rad_s);
    cfg.safety.max_saturation_s = s->PositiveOr("max_saturation_s", cfg.safety.max_saturation_s);
    cfg.safety.ramp_nm_per_s = s->PositiveOr("ramp_nm_per_s", cfg.safety.ramp_nm_per_s);
    s->RejectUnknownKeys();
  }
  root.RejectUnknownKeys();
  return cfg;
}

bench::TwoWheelParams BenchConfig::TwoWheel() const { return {loop, loop, differential}; }

std::string ConfigPath(const std::string& relative) {
  const char* env = std::getenv("VELBENCH_CONFIG_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : VELBENCH_CONFIG_DIR;
  return dir + "/" + relative;
}

std::string DefaultBenchConfigPath() { return ConfigPath("bench/default.yaml"); }

}  // namespace velbench::io
