// SPDX-License-Identifier: Apache-2.0
// lcm_log_sample PATH [STEPS]: writes a deterministic LCM log (for tests and peer scripts).
// Per step i (utime = 1000*i µs): bench_state_t on VELBENCH_STATE; every 2nd step energy_state_t
// on VELBENCH_ENERGY; every 10th bench_status_t RUNNING on VELBENCH_STATUS; finally one
// bench_status_t FINISHED with message "finished" at utime 1000*STEPS. `seq` counts per channel
// from 0 (so the status seq of step i is i/10, the final one (STEPS+9)/10).
#include <velbench/bench_state_t.hpp>
#include <velbench/bench_status_t.hpp>
#include <velbench/energy_state_t.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "velbench/io/lcm_log_writer.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s PATH [STEPS]\n", argv[0]);
    return 2;
  }
  const int steps = argc == 3 ? std::atoi(argv[2]) : 500;
  try {
    velbench::io::LcmLogWriter log(argv[1]);
    std::int64_t state_seq = 0, energy_seq = 0, status_seq = 0;
    for (int i = 0; i < steps; ++i) {
      const std::int64_t t = std::int64_t{1000} * i;
      const double x = static_cast<double>(i);
      velbench::bench_state_t s{};
      s.utime = t;
      s.seq = state_seq++;
      s.step = i;
      for (int w = 0; w < 2; ++w) {
        s.omega_ref_rad_s[w] = 10.0 * x + w;
        s.omega_hub_rad_s[w] = 10.0 * x + w + 0.25;
        s.omega_machine_rad_s[w] = 10.0 * x + w + 0.5;
        s.machine_moment_nm[w] = -1.5 * x - w;
        s.hub_moment_nm[w] = 2.5 * x + w;
      }
      s.drive_moment_ref_nm = 100.0 + x;
      s.drive_moment_nm = 99.0 + x;
      s.brake_moment_nm = 0.125 * x;
      s.vehicle_speed_m_s = 0.01 * x;
      s.pedal = (i % 101) / 100.0;
      log.Write(velbench::io::kStateChannel, t, s);
      if (i % 2 == 0) {
        velbench::energy_state_t e{};
        e.utime = t;
        e.seq = energy_seq++;
        e.soc = 0.9 - 1e-4 * x;
        e.battery_voltage_v = 400.0 - 0.01 * x;
        e.battery_current_a = 0.5 * x;
        e.battery_power_w = e.battery_voltage_v * e.battery_current_a;
        e.energy_j = 3.0 * x;
        e.mech_power_w = 0.9 * e.battery_power_w;
        e.distance_m = 0.02 * x;
        log.Write(velbench::io::kEnergyChannel, t, e);
      }
      if (i % 10 == 0) {
        velbench::bench_status_t st{};
        st.utime = t;
        st.seq = status_seq++;
        st.state = velbench::bench_status_t::RUNNING;
        st.message = "step " + std::to_string(i);
        log.Write(velbench::io::kStatusChannel, t, st);
      }
    }
    velbench::bench_status_t done{};
    done.utime = std::int64_t{1000} * steps;
    done.seq = status_seq++;
    done.state = velbench::bench_status_t::FINISHED;
    done.message = "finished";
    log.Write(velbench::io::kStatusChannel, done.utime, done);
    log.Close();
    std::printf("%lld events -> %s\n", log.events(), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcm_log_sample: %s\n", e.what());
    return 1;
  }
  return 0;
}
