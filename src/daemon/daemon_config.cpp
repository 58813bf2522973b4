#include "velbench/daemon/daemon_config.hpp"

#include <cmath>

#include "velbench/io/bench_config.hpp"
#include "velbench/io/config_reader.hpp"

namespace velbench::daemon {
namespace {

std::string Resolve(const std::string& path) { return !path.empty() && path.front() == '/' ? path : io::ConfigPath(path); }

// A rate that must divide into whole loop periods (the publishing schedule is a step count).
double Rate(const io::ConfigNode& n, const std::string& key, double fallback, double period_s) {
  const double hz = n.PositiveOr(key, fallback);
  const double steps = 1.0 / (hz * period_s);
  if (steps < 1.0 - 1e-9) n.Fail(key, "faster than the loop (" + std::to_string(1.0 / period_s) + " Hz)");
  return hz;
}

}  // namespace

DaemonConfig LoadDaemonConfig(const std::string& path) {
  const io::ConfigFile file(path);
  const io::ConfigNode& root = file.root();
  DaemonConfig c;
  c.source_file = path;
  c.bench_config = Resolve(root.TextOr("bench", "bench/default.yaml", {}));
  c.vehicle = root.TextOr("vehicle", "a_class_research_ev", {});
  c.controller = control::ParseAxleControllerKind(root.TextOr("controller", "LQI*", {"PI", "LQ", "LQI", "LQI*"}));
  c.vehicle_step_s = root.PositiveOr("vehicle_step_s", c.vehicle_step_s);
  if (const auto rt = root.OptionalChild("realtime")) {
    c.realtime.period_s = rt->PositiveOr("period_s", c.realtime.period_s);
    c.realtime.priority = static_cast<int>(rt->IntegerOr("priority", c.realtime.priority, 0));
    if (c.realtime.priority > 99) rt->Fail("priority", "SCHED_FIFO priorities are 1..99 (0: normal scheduling)");
    c.realtime.cpu = static_cast<int>(rt->IntegerOr("cpu", c.realtime.cpu, -1));
    c.realtime.lock_memory = rt->BoolOr("lock_memory", c.realtime.lock_memory);
    c.realtime.catch_up = rt->TextOr("overrun", "skip", {"skip", "catch_up"}) == "catch_up";
    c.realtime.max_catch_up = static_cast<int>(rt->IntegerOr("max_catch_up", c.realtime.max_catch_up, 0));
    rt->RejectUnknownKeys();
  }
  if (const auto can = root.OptionalChild("can")) {
    c.can_url = can->TextOr("url", c.can_url, {});
    c.dbc = Resolve(can->TextOr("dbc", "can/vehicle.dbc", {}));
    c.input_timeout_s = can->PositiveOr("input_timeout_s", c.input_timeout_s);
    c.torque_command_rate_hz = Rate(*can, "torque_command_rate_hz", c.torque_command_rate_hz, c.realtime.period_s);
    can->RejectUnknownKeys();
  } else {
    c.dbc = Resolve("can/vehicle.dbc");
  }
  if (const auto lcm = root.OptionalChild("lcm")) {
    c.lcm_url = lcm->TextOr("url", c.lcm_url, {});
    c.channel_prefix = lcm->TextOr("channel_prefix", "", {});
    c.state_rate_hz = Rate(*lcm, "state_rate_hz", c.state_rate_hz, c.realtime.period_s);
    c.stats_rate_hz = Rate(*lcm, "stats_rate_hz", c.stats_rate_hz, c.realtime.period_s);
    lcm->RejectUnknownKeys();
  }
  root.RejectUnknownKeys();
  return c;
}

}  // namespace velbench::daemon
