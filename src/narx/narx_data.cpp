// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx/narx_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <numbers>

#include "velbench/core/random.hpp"
#include "velbench/io/csv_writer.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/vehicle/road_load.hpp"

namespace velbench::narx {

void NarxData::Reserve(std::size_t n) {
  t_s.reserve(n);
  vx_m_s.reserve(n);
  pedal_pct.reserve(n);
  omega_rad_s.reserve(n);
  me_nm.reserve(n);
}

void NarxData::Push(double t, double vx, double sd, double w, double me) {
  t_s.push_back(t);
  vx_m_s.push_back(vx);
  pedal_pct.push_back(sd);
  omega_rad_s.push_back(w);
  me_nm.push_back(me);
}

NarxDataError::NarxDataError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(io::ErrorText(file, line, message)), file_(file), line_(line) {}

NarxDataOptions NarxDataOptions::Training(std::uint64_t seed) {
  NarxDataOptions o;
  o.seed = seed;
  return o;
}

NarxDataOptions NarxDataOptions::Validation(std::uint64_t seed) {
  NarxDataOptions o;
  o.maneuver = Maneuver::kMotorway;
  // A different random stream from the training data of the same seed.
  o.seed = seed * 0x9E3779B97F4A7C15ull + 0x5851F42D4C957F2Dull;
  o.duration_s = 1068.0;  // the length of the Artemis motorway cycle
  o.max_pedal_pct = 77.0;
  o.kickdowns = false;
  return o;
}

namespace {

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// The synthetic control unit (issue 7 item 4): static demand, then latency and a first-order lag.
class VirtualControlUnit {
 public:
  explicit VirtualControlUnit(const NarxDataOptions& o)
      : o_(o),
        delay_samples_(static_cast<int>(std::lround(o.latency_s / o.sample_period_s))),
        a_(std::exp(-o.sample_period_s / o.lag_s)),
        line_(static_cast<std::size_t>(delay_samples_ + 1), 0.0) {}

  double Demand(double pedal_pct, double vx, double omega_wheel) const {
    const double p = std::clamp(pedal_pct, 0.0, 100.0) / 100.0;
    const double omega_motor = std::abs(omega_wheel) * o_.total_ratio;
    // Max-torque curve: constant torque up to the corner speed, then constant power.
    const double t_max = std::min(o_.peak_torque_nm, o_.peak_power_w / std::max(omega_motor, 1e-6));
    // Progressive pedal map: fine control at small pedal, full torque only at 100 %.
    const double drive = std::pow(p, 1.6) * t_max;
    // Regen on pedal release above 5 km/h, limited to 30 kW, faded in below 4 % pedal.
    const double v_regen = 5.0 / 3.6;
    double regen = -2.6 * std::max(0.0, vx - v_regen);
    regen = std::max(regen, -30e3 / std::max(omega_motor, 1e-6));
    const double release = 1.0 - SmoothStep(pedal_pct / 4.0);
    return drive + release * regen;
  }

  /// One sample: M_e(t) = a M_e(t-1) + (1 - a) D(t - latency).
  double Step(double demand) {
    line_[head_] = demand;
    head_ = (head_ + 1) % line_.size();
    const double delayed = line_[head_];  // the oldest entry: delay_samples_ samples ago
    me_ = a_ * me_ + (1.0 - a_) * delayed;
    return me_;
  }

 private:
  NarxDataOptions o_;
  int delay_samples_;
  double a_;
  std::vector<double> line_;
  std::size_t head_ = 0;
  double me_ = 0.0;
};

struct Segment {
  double limit_mps = 0.0, end_s = 0.0, a_up = 1.0, a_down = 1.0;
  double kick_start_s = -1.0, kick_end_s = -1.0;
};

Segment NextSegment(const NarxDataOptions& o, core::Random& rng, double t0, double t_end) {
  Segment s;
  const double u = rng.Uniform01();
  double kmh;
  double duration;
  if (o.maneuver == NarxDataOptions::Maneuver::kRoute) {
    // Urban / suburban / motorway mix with stops (the "RWD-like" route).
    if (u < 0.12)
      kmh = 0.0;
    else if (u < 0.22)
      kmh = 30.0;
    else if (u < 0.45)
      kmh = 50.0;
    else if (u < 0.60)
      kmh = 70.0;
    else if (u < 0.70)
      kmh = 80.0;
    else if (u < 0.80)
      kmh = 100.0;
    else if (u < 0.91)
      kmh = 120.0;
    else
      kmh = 130.0;
    duration = kmh == 0.0 ? rng.Uniform(4.0, 12.0) : rng.Uniform(15.0, 55.0);
    s.a_up = rng.Uniform(0.4, 3.5);
    s.a_down = rng.Uniform(0.5, 3.0);
    if (o.kickdowns && kmh > 0.0 && rng.Uniform01() < 0.3) {
      s.kick_start_s = t0 + rng.Uniform(0.0, duration * 0.7);
      s.kick_end_s = s.kick_start_s + rng.Uniform(0.8, 3.0);
    }
  } else {
    // Motorway-like: mostly 80..130 km/h, a few slower sections, stop at the end.
    if (u < 0.10)
      kmh = 60.0;
    else if (u < 0.30)
      kmh = 90.0;
    else if (u < 0.50)
      kmh = 110.0;
    else if (u < 0.75)
      kmh = 120.0;
    else
      kmh = 130.0;
    duration = rng.Uniform(20.0, 60.0);
    s.a_up = rng.Uniform(0.5, 2.5);
    s.a_down = rng.Uniform(0.4, 2.0);
  }
  if (t_end - (t0 + duration) < 0.0 || (o.maneuver == NarxDataOptions::Maneuver::kMotorway && t_end - t0 < 45.0)) {
    kmh = 0.0;  // both maneuvers end at standstill
    duration = t_end - t0 + 1.0;
  }
  s.limit_mps = kmh / 3.6;
  s.end_s = t0 + duration;
  return s;
}

// Hills as a function of distance: two sines with random phases (grade up to ~6 %, about
// +-60 m of elevation; the RWD route of spec §6.6 spans > 400 m, which would need ~1 h of route).
struct Hills {
  double g1 = 0.0, g2 = 0.0, l1 = 0.0, l2 = 0.0, ph1 = 0.0, ph2 = 0.0;

  [[nodiscard]] double SlopeAt(double x) const {
    return std::atan(g1 * std::sin(2 * std::numbers::pi * x / l1 + ph1) +
                     g2 * std::sin(2 * std::numbers::pi * x / l2 + ph2));
  }
};

Hills RandomHills(bool route, core::Random& rng) {
  Hills h;
  h.g1 = route ? 0.045 : 0.02;
  h.g2 = route ? 0.02 : 0.01;
  h.l1 = rng.Uniform(6000.0, 9000.0);
  h.l2 = rng.Uniform(1200.0, 2500.0);
  h.ph1 = rng.Uniform(0.0, 2 * std::numbers::pi);
  h.ph2 = rng.Uniform(0.0, 2 * std::numbers::pi);
  return h;
}

// The synthetic driver: a target speed ramped to the segment's limit, a PI controller on the speed,
// a noisy, lagged pedal and the friction brake.
struct SyntheticDriver {
  SyntheticDriver(const NarxDataOptions& options, double step_s)
      : o(options),
        dt(step_s),
        noise_a(std::exp(-step_s / kNoiseTau_s)),
        noise_b(options.pedal_noise_pct * std::sqrt(1.0 - noise_a * noise_a) * std::sqrt(3.0)) {
  }  // uniform: std = b/sqrt(3)

  static constexpr double kNoiseTau_s = 0.5, kPedalTau_s = 0.12;
  const NarxDataOptions& o;
  double dt;
  double noise_a, noise_b;
  double v_target = 0.0, integral = 0.0, pedal = 0.0, noise = 0.0;
  double brake_n = 0.0;  // the friction brake force of the last Step

  // The pedal in % (at most o.max_pedal_pct) at time t and speed v; sets brake_n.
  double Step(const Segment& seg, double t, double v, const vehicle::BodyParams& body, core::Random& rng) {
    // Target speed ramps to the limit with the segment's aggressiveness.
    if (v_target < seg.limit_mps)
      v_target = std::min(seg.limit_mps, v_target + seg.a_up * dt);
    else
      v_target = std::max(seg.limit_mps, v_target - seg.a_down * dt);

    // PI driver: u > 0 pedal, u < 0 friction brake.
    const double e = v_target - v;
    integral = std::clamp(integral + e * dt, -5.0, 5.0);
    const double u = 0.35 * e + 0.08 * integral + (v_target > 0.0 ? 0.05 : -0.1);
    noise = noise_a * noise + noise_b * rng.Uniform(-1.0, 1.0);
    double pedal_cmd = u > 0.0 ? std::clamp(100.0 * u + noise, 0.0, 100.0) : 0.0;
    if (t >= seg.kick_start_s && t < seg.kick_end_s) pedal_cmd = 100.0;
    pedal += (pedal_cmd - pedal) * (1.0 - std::exp(-dt / kPedalTau_s));
    brake_n = u < 0.0 ? std::min(1.0, -u) * 0.8 * body.mass_kg * body.gravity_m_s2 : 0.0;
    return std::min(pedal, o.max_pedal_pct);
  }
};

// Longitudinal vehicle over one sample (semi-implicit Euler): the speed after it.
double NextSpeed(const vehicle::BodyParams& body, double m_eff, double slope, double f_drive, double brake_n, double v,
                 double dt) {
  const double f_roll = 0.011 * body.mass_kg * body.gravity_m_s2 * std::cos(slope);
  const double f_resist = vehicle::AeroDrag(body, v) + vehicle::GradeResistance(body, slope);
  double f = f_drive - f_resist;
  const double f_stop = f_roll + brake_n;  // only oppose motion
  double v_next;
  if (v > 1e-6) {
    v_next = v + (f - f_stop) / m_eff * dt;
    if (v_next < 0.0) v_next = 0.0;
  } else {
    v_next = f > f_stop ? (f - f_stop) / m_eff * dt : 0.0;  // standing: friction holds the car
  }
  return v_next;
}

}  // namespace

NarxData GenerateNarxData(const NarxDataOptions& o) {
  if (!(o.sample_period_s > 0.0) || !(o.duration_s > 0.0))
    throw std::invalid_argument("GenerateNarxData: period and duration must be > 0");
  core::Random rng(o.seed);
  const vehicle::BodyParams body;
  vehicle::DrivelineParams driveline;
  driveline.wheel_radius_m = o.wheel_radius_m;
  const double r = o.wheel_radius_m;
  const double lambda = vehicle::RotationalMassFactor(body, driveline);
  const double m_eff = body.mass_kg * lambda;
  const double dt = o.sample_period_s;
  const auto n = static_cast<std::size_t>(std::floor(o.duration_s / dt)) + 1;

  const bool route = o.maneuver == NarxDataOptions::Maneuver::kRoute;
  const Hills hills = RandomHills(route, rng);

  VirtualControlUnit vcu(o);
  NarxData d;
  d.name = route ? "route" : "motorway";
  d.sample_period_s = dt;
  d.Reserve(n);

  double v = 0.0, x = 0.0, me_prev = 0.0;
  Segment seg = NextSegment(o, rng, 0.0, o.duration_s);
  SyntheticDriver driver(o, dt);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    while (t >= seg.end_s) seg = NextSegment(o, rng, seg.end_s, o.duration_s);
    const double sd = driver.Step(seg, t, v, body, rng);
    const double brake_n = driver.brake_n;

    // Wheel speed with a little longitudinal slip, so w carries information beyond Vx.
    const double fx_drive = me_prev * o.total_ratio / r;
    const double slip = std::clamp((fx_drive - brake_n) / 1.5e5, -0.2, 0.2);
    const double omega = v / r * (1.0 + slip);
    const double me = vcu.Step(vcu.Demand(sd, v, omega));
    d.Push(t, v, sd, omega, me);

    const double v_next = NextSpeed(body, m_eff, hills.SlopeAt(x), me * o.total_ratio / r, brake_n, v, dt);
    x += 0.5 * (v + v_next) * dt;
    v = v_next;
    me_prev = me;
  }
  return d;
}

void ValidateNarxData(const NarxData& d, const std::string& file) {
  const std::size_t n = d.size();
  if (d.vx_m_s.size() != n || d.pedal_pct.size() != n || d.omega_rad_s.size() != n || d.me_nm.size() != n)
    throw NarxDataError(file, 0, "columns of different lengths");
  if (n < kMinSamples)
    throw NarxDataError(
        file, 0, "too short: " + std::to_string(n) + " samples, at least " + std::to_string(kMinSamples) + " needed");
  const double dt = d.t_s[1] - d.t_s[0];
  if (!(dt > 0.0)) throw NarxDataError(file, 3, "time must increase");
  for (std::size_t k = 0; k < n; ++k) {
    const int line = static_cast<int>(k) + 2;  // header is line 1
    const double vals[5] = {d.t_s[k], d.vx_m_s[k], d.pedal_pct[k], d.omega_rad_s[k], d.me_nm[k]};
    const char* const names[5] = {"t_s", "vx_m_s", "pedal_pct", "omega_rad_s", "me_nm"};
    for (int c = 0; c < 5; ++c)
      if (!std::isfinite(vals[c])) throw NarxDataError(file, line, std::string(names[c]) + " is not finite");
    if (k > 0) {
      const double step = d.t_s[k] - d.t_s[k - 1];
      // The slack is the rounding of the time stamps (a few ulps of t), not a fraction of |t|: with
      // 1e-9 |t|, t = 1e10 s let steps of 0 or -5 s pass as "uniform" with dt = 1 s.
      if (!(step > 0.0))
        throw NarxDataError(file, line,
                            "time " + io::FormatShortest(d.t_s[k]) + " s does not increase (after " +
                                io::FormatShortest(d.t_s[k - 1]) + " s)");
      if (std::abs(step - dt) > 1e-6 * dt + 8.0 * std::numeric_limits<double>::epsilon() * std::abs(d.t_s[k]))
        throw NarxDataError(file, line,
                            "time step " + io::FormatShortest(step) + " s differs from the first step " +
                                io::FormatShortest(dt) +
                                " s (a gap or an unsorted time: the NARX lags need uniform sampling)");
    }
    if (d.pedal_pct[k] < -1e-9 || d.pedal_pct[k] > 100.0 + 1e-9)
      throw NarxDataError(file, line, "pedal_pct " + io::FormatShortest(d.pedal_pct[k]) + " outside 0..100 %");
  }
}

NarxData LoadNarxCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw NarxDataError(path, 0, "cannot open");
  io::SignificantLines lines(in);
  std::string_view text;
  if (!lines.Next(text)) throw NarxDataError(path, 0, "empty file");
  const int header_line = lines.line();
  const char* const names[5] = {"t_s", "vx_m_s", "pedal_pct", "omega_rad_s", "me_nm"};
  int col[5] = {-1, -1, -1, -1, -1};
  const auto header = io::SplitCells(text);
  for (std::size_t c = 0; c < header.size(); ++c)
    for (int k = 0; k < 5; ++k)
      if (header[c] == names[k]) col[k] = static_cast<int>(c);
  for (int k = 0; k < 5; ++k)
    if (col[k] < 0)
      throw NarxDataError(
          path, header_line,
          std::string("missing column '") + names[k] + "' (need t_s,vx_m_s,pedal_pct,omega_rad_s,me_nm)");
  NarxData d;
  d.name = path;
  std::vector<int> line_of;
  while (lines.Next(text)) {
    const auto cells = io::SplitCells(text);
    if (cells.size() != header.size())
      throw NarxDataError(path, lines.line(),
                          std::to_string(cells.size()) + " cells, the header has " + std::to_string(header.size()));
    double v[5];
    for (int k = 0; k < 5; ++k) {
      if (!io::ParseNumber(cells[col[k]], v[k]))
        throw NarxDataError(path, lines.line(),
                            std::string("bad number in ") + names[k] + ": " + io::Quote(cells[col[k]]));
      if (!std::isfinite(v[k])) throw NarxDataError(path, lines.line(), std::string(names[k]) + " is not finite");
    }
    d.Push(v[0], v[1], v[2], v[3], v[4]);
    line_of.push_back(lines.line());
  }
  if (d.size() < kMinSamples)
    throw NarxDataError(
        path, 0,
        "too short: " + std::to_string(d.size()) + " samples, at least " + std::to_string(kMinSamples) + " needed");
  // Uniform sampling, with the file's own line numbers in the message.
  try {
    ValidateNarxData(d, path);
  } catch (const NarxDataError& e) {
    const int line =
        e.line() >= 2 && static_cast<std::size_t>(e.line() - 2) < line_of.size() ? line_of[e.line() - 2] : e.line();
    std::string msg = e.what();
    const std::string prefix = io::ErrorText(path, e.line(), "");
    msg = msg.substr(std::min(msg.size(), prefix.size()));
    throw NarxDataError(path, line, msg);
  }
  // The mean step: t[1] - t[0] alone carries the rounding of the first two time stamps.
  d.sample_period_s = (d.t_s.back() - d.t_s.front()) / static_cast<double>(d.size() - 1);
  return d;
}

void WriteNarxCsv(const NarxData& d, const std::string& path) {
  io::CsvWriter csv(path, {"t_s", "vx_m_s", "pedal_pct", "omega_rad_s", "me_nm"});
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double row[5] = {d.t_s[k], d.vx_m_s[k], d.pedal_pct[k], d.omega_rad_s[k], d.me_nm[k]};
    csv.Row(row, 5);
  }
  csv.Commit();
}

}  // namespace velbench::narx
