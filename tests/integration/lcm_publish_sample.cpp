// SPDX-License-Identifier: Apache-2.0
// lcm_publish_sample --url URL [--prefix P] [--seconds S] [--rate HZ]: a miniature bench daemon
// for the subscriber tests. An RtLoop at HZ (default 1000, normal scheduling) posts a
// bench_state_t every step and a loop_stats_t every 100 steps to an LcmPublisher; at the end a
// bench_status_t FINISHED and a run_summary_t (last). Prints the publisher's counts; exit 1 if anything
// was dropped or failed to publish.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "velbench/rt/lcm_publisher.hpp"
#include "velbench/rt/rt_loop.hpp"

namespace rt = velbench::rt;
namespace telemetry = velbench::telemetry;

int main(int argc, char** argv) {
  rt::LcmPublisherOptions po;
  double seconds = 2.0, rate_hz = 1000.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "usage: %s --url URL [--prefix P] [--seconds S] [--rate HZ]\n", argv[0]);
      return 2;
    }
    const char* v = argv[++i];
    if (a == "--url")
      po.url = v;
    else if (a == "--prefix")
      po.channel_prefix = v;
    else if (a == "--seconds")
      seconds = std::atof(v);
    else if (a == "--rate")
      rate_hz = std::atof(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    rt::LcmPublisher pub(po);
    rt::RtLoopOptions lo;
    lo.period_s = 1.0 / rate_hz;
    lo.max_steps = std::llround(seconds * rate_hz);
    lo.lock_memory = false;
    std::int64_t states = 0;
    rt::RtLoop* self = nullptr;
    rt::RtLoop loop(lo, [&](const rt::StepInfo& s) {
      const std::int64_t utime = std::llround(s.t_s * 1e6);
      telemetry::BenchState b;
      b.utime = utime;
      b.step = s.step;
      b.omega_ref_rad_s = {0.01 * static_cast<double>(s.step), 0.01 * static_cast<double>(s.step)};
      b.omega_hub_rad_s = b.omega_ref_rad_s;
      b.vehicle_speed_m_s = 0.001 * static_cast<double>(s.step);
      states += pub.Post(b);
      if (s.step % 100 == 99) pub.Post(rt::MakeLoopStats(utime, self->Stats(), pub.dropped()));
      return true;
    });
    self = &loop;
    loop.Start();
    for (const auto& w : loop.warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
    loop.Join();
    const rt::LoopStatistics st = loop.Stats();
    telemetry::RunSummary summary;
    summary.utime = static_cast<std::int64_t>(seconds * 1e6);
    summary.duration_s = seconds;
    summary.steps = st.steps;
    summary.overruns = st.overruns;
    summary.exit_reason.Set("finished");
    summary.latency = rt::ToLatencies(st);
    summary.lcm_dropped = pub.dropped();
    telemetry::BenchStatus done;
    done.utime = summary.utime;
    done.state = 4;  // bench_status_t::FINISHED
    done.message.Set("finished");
    done.overruns = st.overruns;
    pub.Post(done);
    pub.Post(summary);  // last: subscribers may stop when they see it
    pub.Stop();
    const rt::LcmPublisherStats ps = pub.Stats();
    std::printf("published %lld states, %lld messages, %lld dropped, %lld errors; %lld steps, %lld overruns\n",
                static_cast<long long>(states), static_cast<long long>(ps.published),
                static_cast<long long>(ps.dropped), static_cast<long long>(ps.errors), static_cast<long long>(st.steps),
                static_cast<long long>(st.overruns));
    if (!ps.last_error.empty()) std::fprintf(stderr, "last error: %s\n", ps.last_error.c_str());
    return ps.dropped == 0 && ps.errors == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcm_publish_sample: %s\n", e.what());
    return 1;
  }
}
