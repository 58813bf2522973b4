// SPDX-License-Identifier: Apache-2.0
// Synthetic identification logs (what each contains: synthetic_logs.hpp).
#include "velbench/fit/synthetic_logs.hpp"

#include <cmath>
#include <numbers>

#include "velbench/core/zoh.hpp"
#include "velbench/core/random.hpp"
#include "velbench/vehicle/battery.hpp"
#include "velbench/vehicle/road_load.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::fit {
namespace {

// Box-Muller on core::Random's platform-independent uniforms (std::normal_distribution is
// implementation-defined, so the logs would differ between standard libraries).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double operator()(double sigma) {
    if (sigma == 0.0) return 0.0;
    const double u1 = 1.0 - rng_.Uniform01(), u2 = rng_.Uniform01();
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  core::Random& rng() { return rng_; }

 private:
  core::Random rng_;
};

}  // namespace

PlantLog SynthesizePlantLog(const bench::ThreeMassPlant<double>& truth, const PlantSynthOptions& o) {
  Gaussian noise(o.seed);
  core::Random& rng = noise.rng();
  const auto n = static_cast<std::size_t>(std::llround(o.duration_s / o.step_s));
  PlantLog log;
  log.source = "synthetic plant";
  log.step_s = o.step_s;
  log.machine_moment_nm.resize(n);
  log.side_moment_nm.resize(n);

  if (o.low_frequency_only_nm > 0.0) {
    for (std::size_t k = 0; k < n; ++k) {
      log.machine_moment_nm[k] =
          o.low_frequency_only_nm * std::sin(2.0 * std::numbers::pi * static_cast<double>(k) * o.step_s);
    }
  } else {
    constexpr int kTones = 60;
    std::vector<double> freq(kTones), phase(kTones);
    for (int i = 0; i < kTones; ++i) {
      freq[i] = 0.5 * std::pow(400.0 / 0.5, static_cast<double>(i) / (kTones - 1));
      phase[i] = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    }
    const double amp = o.multisine_rms_nm * std::sqrt(2.0 / kTones);  // RMS of the sum
    double prbs = o.prbs_amplitude_nm;
    std::size_t next_switch = 0, next_side = 0;
    double side = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * o.step_s;
      double m = 0.0;
      for (int i = 0; i < kTones; ++i) m += amp * std::sin(2.0 * std::numbers::pi * freq[i] * t + phase[i]);
      if (k == next_switch) {
        prbs = rng.Uniform01() < 0.5 ? -o.prbs_amplitude_nm : o.prbs_amplitude_nm;
        next_switch = k + static_cast<std::size_t>(std::llround(rng.Uniform(1e-3, 10e-3) / o.step_s));
      }
      if (k == next_side) {
        side = rng.Uniform(-o.side_step_nm, o.side_step_nm);
        next_side = k + static_cast<std::size_t>(std::llround(rng.Uniform(0.2, 1.0) / o.step_s));
      }
      log.machine_moment_nm[k] = m + prbs;
      log.side_moment_nm[k] = side;
    }
  }

  // Exact ZOH of the plant with u = [M_M, M_Sx + M_F/2] (B columns 0 and 1).
  const Eigen::MatrixXd a = truth.A();
  const Eigen::MatrixXd b = truth.B().leftCols<2>();
  const auto [phi, gamma] = core::ZohDiscretize(a, b, o.step_s);
  Eigen::Matrix<double, 5, 5> phi5 = phi;
  Eigen::Matrix<double, 5, 2> gamma5 = gamma;
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();
  x[bench::kOmegaM] = x[bench::kOmegaW] = x[bench::kOmegaSx] = 20.0;  // rolling at ~20 rad/s
  log.omega_machine_rad_s.resize(n);
  if (o.hub_speed) log.omega_hub_rad_s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    log.omega_machine_rad_s[k] = x[bench::kOmegaM] + noise(o.noise_rad_s);
    if (o.hub_speed) log.omega_hub_rad_s[k] = x[bench::kOmegaW] + noise(o.noise_rad_s);
    x = phi5 * x + gamma5 * Eigen::Vector2d(log.machine_moment_nm[k], log.side_moment_nm[k]);
  }
  return log;
}

EquivalentCircuit DefaultBatteryTruth() {
  EquivalentCircuit c;
  c.R0_ohm = 0.08;
  c.R1_ohm = 0.04;
  c.C1_f = 500.0;
  c.R2_ohm = 0.06;
  c.C2_f = 5000.0;
  const vehicle::BatteryParams p;
  for (int k = 0; k <= 10; ++k) {
    const double soc = 0.1 * k;
    c.ocv_soc.push_back(soc);
    // SOC 1 is the model's singular point (battery.cpp clamps it); the knot value is the clamp's.
    c.ocv_v.push_back(p.cells_series * vehicle::Battery::OcvDischargeCell(p, soc, 25.0));
  }
  return c;
}

BatteryLog SynthesizeBatteryLog(const EquivalentCircuit& truth, const BatterySynthOptions& o) {
  Gaussian noise(o.seed);
  core::Random& rng = noise.rng();
  BatteryLog log;
  log.source = "synthetic battery";
  log.step_s = o.step_s;
  const double c_rate_a = o.capacity_ah;  // 1 C
  double soc = o.soc0, current = 0.0;
  std::size_t hold = 0;
  // Current profile and coulomb-counted SOC; the voltage is simulated afterwards.
  while (soc > o.soc_end) {
    if (hold == 0) {
      const double pick = rng.Uniform01();
      current = pick < 0.45 ? rng.Uniform(0.3, 2.0) * c_rate_a : pick < 0.7 ? -rng.Uniform(0.2, 1.0) * c_rate_a : 0.0;
      hold = static_cast<std::size_t>(std::llround(rng.Uniform(5.0, 300.0) / o.step_s));
    }
    log.current_a.push_back(current);
    log.soc.push_back(soc);
    soc -= current * o.step_s / (3600.0 * o.capacity_ah);
    --hold;
  }
  log.voltage_v = truth.Simulate(log);
  for (double& v : log.voltage_v) v += noise(o.noise_v);
  return log;
}

RoadLoadCoefficients DefaultCoastdownTruth() {
  const vehicle::BodyParams body;
  const vehicle::RollingResistanceParams rr;
  return {rr.f_RR * body.mass_kg * body.gravity_m_s2, 1.5,
          0.5 * body.air_density_kg_m3 * body.frontal_area_m2 * body.drag_coefficient};
}

CoastdownLog SynthesizeCoastdownLog(const RoadLoadCoefficients& truth, const CoastdownSynthOptions& o) {
  Gaussian noise(o.seed);
  const double lambda = o.rotational_mass_factor > 0.0
                            ? o.rotational_mass_factor
                            : vehicle::RotationalMassFactor(vehicle::BodyParams{}, vehicle::DrivelineParams{});
  // Length: simulate until v_end, then sample.
  double v = o.v0_m_s;
  std::size_t n = 0;
  while (v > o.v_end_m_s && n < 100000000) {
    v = SimulateCoastdown(truth, o.mass_kg, lambda, v, o.step_s, 2, 20)[1];
    ++n;
  }
  CoastdownLog log;
  log.source = "synthetic coast-down";
  log.step_s = o.step_s;
  log.mass_kg = o.mass_kg;
  log.rotational_mass_factor = lambda;
  log.speed_m_s = SimulateCoastdown(truth, o.mass_kg, lambda, o.v0_m_s, o.step_s, n, 20);
  for (double& s : log.speed_m_s) s += noise(o.noise_m_s);
  return log;
}

}  // namespace velbench::fit
