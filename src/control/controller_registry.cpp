// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/controller_registry.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace velbench::control {
namespace {

// Both wheels' speed controllers of type Speed, built as Speed(design..., step_s, machine limit).
template <class Speed, class... Design>
AxleLoops SpeedLoops(const AxleLimits& limits, double step_s, const Design&... design) {
  const MomentLimit machine{limits.machine_moment_nm};
  AxleLoops loops;
  for (auto& s : loops.speed) s = std::make_unique<Speed>(design..., step_s, machine);
  return loops;
}

AxleLoops MakePi(const BenchControllers& gains, const AxleLimits& limits, const MomentControllerParams& /*moment*/,
                 double step_s) {
  return SpeedLoops<PiSpeedController>(limits, step_s, gains.pi);
}

AxleLoops MakeLq(const BenchControllers& gains, const AxleLimits& limits, const MomentControllerParams& /*moment*/,
                 double step_s) {
  return SpeedLoops<LqSpeedController>(limits, step_s, gains.model, gains.lq);
}

AxleLoops MakeLqi(const BenchControllers& gains, const AxleLimits& limits, const MomentControllerParams& /*moment*/,
                  double step_s) {
  return SpeedLoops<LqiSpeedController>(limits, step_s, gains.model, gains.lqi);
}

// LQI speed loops plus the driving-moment loop of eq. 4.30, limited to the powertrain's moment.
AxleLoops MakeLqiStar(const BenchControllers& gains, const AxleLimits& limits, const MomentControllerParams& moment,
                      double step_s) {
  AxleLoops loops = MakeLqi(gains, limits, moment, step_s);
  MomentControllerParams p = moment;
  p.max_drive_moment_nm = limits.drive_moment_nm;
  loops.moment.emplace(p, step_s);
  return loops;
}

LoopController PiLoop(const BenchControllers& gains) { return LoopController::Pi(gains.pi); }
LoopController LqLoop(const BenchControllers& gains) { return LoopController::Lq(gains.lq, gains.model); }
LoopController LqiLoop(const BenchControllers& gains) { return LoopController::Lqi(gains.lqi, gains.model); }

// The registry, one row per controller. The LCM codes are controller_status_t's constants
// (lcmtypes/velbench/controller_status_t.lcm; tests/unit/controller_registry_test.cpp checks).
constexpr std::array kRegistry{
    ControllerEntry{.kind = AxleControllerKind::kPi,
                    .name = "PI",
                    .alias = nullptr,
                    .description = "PI speed controller per wheel (4.3.2.3); the powertrain gets the reference moment",
                    .lcm_code = 0,
                    .make = MakePi,
                    .speed_loop = PiLoop,
                    .in_analyze_report = true},
    ControllerEntry{.kind = AxleControllerKind::kLq,
                    .name = "LQ",
                    .alias = nullptr,
                    .description = "LQ state feedback with observer per wheel (eq. 4.8-4.19), no integrator",
                    .lcm_code = 1,
                    .make = MakeLq,
                    .speed_loop = LqLoop,
                    .in_analyze_report = true},
    ControllerEntry{.kind = AxleControllerKind::kLqi,
                    .name = "LQI",
                    .alias = nullptr,
                    .description = "LQ with integral action and observer per wheel (eq. 4.20-4.22)",
                    .lcm_code = 2,
                    .make = MakeLqi,
                    .speed_loop = LqiLoop,
                    .in_analyze_report = true},
    ControllerEntry{.kind = AxleControllerKind::kLqiStar,
                    .name = "LQI*",
                    .alias = "LQISTAR",
                    .description = "LQI speed loops plus the driving-moment loop of eq. 4.30 on the powertrain",
                    .lcm_code = 3,
                    .make = MakeLqiStar,
                    .speed_loop = LqiLoop,
                    .in_analyze_report = false},
};

bool SameName(const std::string& a, const char* b) {
  return b != nullptr &&
         std::equal(a.begin(), a.end(), b, b + std::char_traits<char>::length(b),
                    [](unsigned char x, unsigned char y) { return std::toupper(x) == std::toupper(y); });
}

}  // namespace

std::span<const ControllerEntry> ControllerRegistry() { return kRegistry; }

const ControllerEntry& FindController(AxleControllerKind kind) {
  for (const ControllerEntry& e : kRegistry) {
    if (e.kind == kind) return e;
  }
  throw std::logic_error("controller kind " + std::to_string(static_cast<int>(kind)) + " has no registry row");
}

const ControllerEntry* FindControllerByName(const std::string& name) {
  for (const ControllerEntry& e : kRegistry) {
    if (SameName(name, e.name) || SameName(name, e.alias)) return &e;
  }
  return nullptr;
}

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  names.reserve(kRegistry.size());
  for (const ControllerEntry& e : kRegistry) names.emplace_back(e.name);
  return names;
}

std::string ControllerNameList() {
  std::string list;
  for (std::size_t i = 0; i < kRegistry.size(); ++i) {
    if (i > 0) list += i + 1 < kRegistry.size() ? ", " : " or ";
    list += kRegistry[i].name;
  }
  return list;
}

const char* ToString(AxleControllerKind kind) { return FindController(kind).name; }

AxleControllerKind ParseAxleControllerKind(const std::string& name) {
  if (const ControllerEntry* e = FindControllerByName(name)) return e->kind;
  throw std::invalid_argument("unknown controller '" + name + "' (expected " + ControllerNameList() + ")");
}

}  // namespace velbench::control
