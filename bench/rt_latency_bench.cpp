// SPDX-License-Identifier: Apache-2.0
// velbench_rt_latency_bench: how well the daemon's RtLoop keeps a 10 kHz period on this machine,
// next to cyclictest (Debian rt-tests) run right after with the same period, count, priority and
// CPU, so the ratio shows what the loop itself adds on top of the kernel and hardware.
//
//   velbench_rt_latency_bench [--seconds 60] [--rate 10000] [--priority 80] [--cpu -1]
//                             [--work 200] [--default-system] [--no-cyclictest]
//
// The step is synthetic: `--work` iterations of a small multiply-add recurrence on 8 doubles
// (about a microsecond by default), standing in for the bench core. Prints wake-up latency
// p50/p99/p99.9/max and compute p99 of the RtLoop, then cyclictest's, parsed from its histogram
// (-h, 1 µs bins); both report a percentile as the upper edge of its 1 µs bin. cyclictest is
// run as `cyclictest -m -q -i <period us> -l <steps> -p <priority> -t 1 -h 10000 [-a <cpu>]`
// (-n, "use clock_nanosleep", is only added when the installed cyclictest lists it: since
// rt-tests 2.x it is the default and the option is gone; 2.4 rejects it with its usage text).
// Both hold /dev/cpu_dma_latency at 0 (RtLoopOptions::zero_cpu_dma_latency, cyclictest's default);
// --default-system turns that off on both sides (cyclictest --default-system).
// Not a Google Benchmark target: a single long run with percentiles is the measurement.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "velbench/rt/latency_histogram.hpp"
#include "velbench/rt/rt_loop.hpp"

namespace {

struct Args {
  double seconds = 60.0, rate_hz = 10000.0;
  int priority = 80, cpu = -1, work = 200;
  bool cyclictest = true, default_system = false;
};

[[noreturn]] void Usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s [--seconds S] [--rate HZ] [--priority 0..99] [--cpu N] [--work N] [--default-system]"
               " [--no-cyclictest]\n",
               argv0);
  std::exit(2);  // NOLINT(concurrency-mt-unsafe): the usage message, before any thread starts
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--no-cyclictest") {
      a.cyclictest = false;
      continue;
    }
    if (k == "--default-system") {
      a.default_system = true;
      continue;
    }
    if (i + 1 >= argc) Usage(argv[0]);
    const char* v = argv[++i];
    if (k == "--seconds")
      a.seconds = std::atof(v);
    else if (k == "--rate")
      a.rate_hz = std::atof(v);
    else if (k == "--priority")
      a.priority = std::atoi(v);
    else if (k == "--cpu")
      a.cpu = std::atoi(v);
    else if (k == "--work")
      a.work = std::atoi(v);
    else
      Usage(argv[0]);
  }
  if (!(a.seconds > 0.0) || !(a.rate_hz > 0.0) || a.work < 0) Usage(argv[0]);
  return a;
}

struct Percentiles {
  double p50_us = 0.0, p99_us = 0.0, p999_us = 0.0, max_us = 0.0;
};

struct CyclictestResult {
  Percentiles wakeup;
  long long total = 0, overflows = 0;
  double min_us = 0.0, avg_us = 0.0;
};

std::string RunCapture(const std::string& command, int* exit_code) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) {
    *exit_code = -1;
    return out;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

bool OnPath(const char* program) {
  int rc = 0;
  RunCapture(std::string("command -v ") + program + " >/dev/null 2>&1", &rc);
  return rc == 0;
}

// cyclictest -h output: "# Histogram" then "<us> <count>" rows (one column per thread), then
// "# Total:", "# Min Latencies:", "# Avg Latencies:", "# Max Latencies:", "# Histogram Overflows:".
std::optional<CyclictestResult> ParseCyclictest(const std::string& text) {
  std::vector<long long> counts;
  CyclictestResult r;
  bool have_max = false, have_hist = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    long long a = 0, b = 0;
    double x = 0.0;
    if (line == "# Histogram") {
      have_hist = true;
    } else if (std::sscanf(line.c_str(), "# Total: %lld", &a) == 1) {
      r.total = a;
    } else if (std::sscanf(line.c_str(), "# Min Latencies: %lf", &x) == 1) {
      r.min_us = x;
    } else if (std::sscanf(line.c_str(), "# Avg Latencies: %lf", &x) == 1) {
      r.avg_us = x;
    } else if (std::sscanf(line.c_str(), "# Max Latencies: %lf", &x) == 1) {
      r.wakeup.max_us = x;
      have_max = true;
    } else if (std::sscanf(line.c_str(), "# Histogram Overflows: %lld", &a) == 1) {
      r.overflows = a;
    } else if (have_hist && line[0] != '#' && std::sscanf(line.c_str(), "%lld %lld", &a, &b) == 2) {
      if (a >= 0 && a < 1'000'000) {
        if (counts.size() <= static_cast<std::size_t>(a)) counts.resize(static_cast<std::size_t>(a) + 1, 0);
        counts[static_cast<std::size_t>(a)] += b;
      }
    }
  }
  if (!have_hist || !have_max) return std::nullopt;
  long long n = r.overflows;
  for (long long c : counts) n += c;
  if (n == 0) return std::nullopt;
  if (r.total == 0) r.total = n;
  auto at = [&](double q) {
    const long long rank = std::max(1LL, static_cast<long long>(std::ceil(q * static_cast<double>(n) - 1e-9)));
    long long cum = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      cum += counts[i];
      if (cum >= rank) return std::min(static_cast<double>(i + 1), r.wakeup.max_us);  // upper bin edge
    }
    return r.wakeup.max_us;  // among the overflows
  };
  r.wakeup.p50_us = at(0.5);
  r.wakeup.p99_us = at(0.99);
  r.wakeup.p999_us = at(0.999);
  return r;
}

double Us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  namespace rt = velbench::rt;
  rt::RtLoopOptions o;
  o.period_s = 1.0 / args.rate_hz;
  o.priority = args.priority;
  o.cpu = args.cpu;
  o.lock_memory = true;
  o.zero_cpu_dma_latency = !args.default_system;
  o.max_steps = std::llround(args.seconds * args.rate_hz);
  const long long steps = o.max_steps;
  const long long period_us = std::llround(1e6 / args.rate_hz);

  // The synthetic step: a dependent multiply-add chain the compiler cannot fold away.
  std::array<double, 8> x{};
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1.0 + 0.1 * static_cast<double>(i);
  volatile double sink = 0.0;
  rt::RtLoop loop(o, [&](const rt::StepInfo&) {
    for (int k = 0; k < args.work; ++k) {
      for (double& v : x) v = v * 0.999999 + 1e-6;
    }
    sink = sink + x[0];
    return true;
  });
  std::printf("RtLoop: %.0f Hz for %.1f s (%lld steps), priority %d, cpu %d, work %d%s\n", args.rate_hz, args.seconds,
              steps, args.priority, args.cpu, args.work,
              args.default_system ? ", default system (no cpu_dma_latency)" : "");
  std::fflush(stdout);
  loop.Start();
  for (const auto& w : loop.warnings()) std::printf("  warning: %s\n", w.c_str());
  loop.Join();
  const rt::LoopStatistics st = loop.Stats();
  const rt::LatencyHistogram& wh = loop.wakeup_histogram();
  const rt::LatencyHistogram& ch = loop.compute_histogram();
  Percentiles ours{Us(wh.Percentile(0.5)), Us(wh.Percentile(0.99)), Us(wh.Percentile(0.999)), Us(wh.max())};
  std::printf("  %lld steps, %lld overruns, %lld skipped; wake-up mean %.1f us, %lld above 10 ms\n",
              static_cast<long long>(st.steps), static_cast<long long>(st.overruns), static_cast<long long>(st.skipped),
              wh.mean() * 1e-3, static_cast<long long>(wh.overflow()));
  std::printf("  compute p50 %.1f us, p99 %.1f us, max %.1f us\n", Us(ch.Percentile(0.5)), Us(ch.Percentile(0.99)),
              Us(ch.max()));

  std::optional<CyclictestResult> ct;
  std::string ct_note;
  if (!args.cyclictest) {
    ct_note = "not run (--no-cyclictest)";
  } else if (!OnPath("cyclictest")) {
    ct_note = "not on PATH (Debian: apt-get install rt-tests)";
  } else {
    int rc = 0;
    const std::string help = RunCapture("cyclictest --help 2>&1", &rc);
    const bool has_n = help.find("\n-n ") != std::string::npos || help.find(" --nanosleep") != std::string::npos;
    std::string cmd = "cyclictest -m -q" + std::string(has_n ? " -n" : "") + " -i " + std::to_string(period_us) +
                      " -l " + std::to_string(steps) + " -p " + std::to_string(args.priority) + " -t 1 -h 10000";
    if (args.cpu >= 0) cmd += " -a " + std::to_string(args.cpu);
    if (args.default_system) cmd += " --default-system";
    std::printf("\n%s\n", cmd.c_str());
    std::fflush(stdout);
    const std::string out = RunCapture(cmd + " 2>&1", &rc);
    ct = ParseCyclictest(out);
    if (!ct) {
      ct_note = "output not understood (exit " + std::to_string(rc) + "): " + out.substr(0, 300);
    } else {
      std::printf("  %lld samples, min %.0f us, avg %.0f us, %lld overflows\n", ct->total, ct->min_us, ct->avg_us,
                  ct->overflows);
    }
  }

  std::printf("\nwake-up latency [us]   %12s %12s\n", "RtLoop", "cyclictest");
  auto row = [&](const char* name, double a, double b) {
    if (ct)
      std::printf("  %-20s %12.1f %12.1f\n", name, a, b);
    else
      std::printf("  %-20s %12.1f %12s\n", name, a, "-");
  };
  row("p50", ours.p50_us, ct ? ct->wakeup.p50_us : 0.0);
  row("p99", ours.p99_us, ct ? ct->wakeup.p99_us : 0.0);
  row("p99.9", ours.p999_us, ct ? ct->wakeup.p999_us : 0.0);
  row("max", ours.max_us, ct ? ct->wakeup.max_us : 0.0);
  std::printf("  %-20s %12.1f %12s\n", "compute p99", Us(ch.Percentile(0.99)), "-");
  if (ct) {
    std::printf("ratio RtLoop p99 / cyclictest p99: %.2f\n",
                ct->wakeup.p99_us > 0 ? ours.p99_us / ct->wakeup.p99_us : 0.0);
  } else {
    std::printf("cyclictest: %s\n", ct_note.c_str());
  }
  return 0;
}
