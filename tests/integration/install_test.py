#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The installed velbench runs without the source tree (docs/deployment.md).

  install_test.py install  --build B --prefix P           cmake --install B into P (ctest fixture)
  install_test.py tree     --prefix P --version V --work W the installed programs, their configuration
  install_test.py consumer --prefix P --source S --work W  tests/consumer built against P, its test run
  install_test.py deb      --build B --version V --work W  cpack -G DEB, its contents, the extracted tree

`tree` and `deb` run the daemon in lockstep (`--clock sim`) from a candump log for 0.5 s of bench
time, with LCM on a loopback multicast port unique to this process (ttl=0).
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

SIM_DURATION_S = 0.5
PEDAL_LOG = "maneuvers/example_pedal.log"  # a candump log of the shipped configuration tree
TOOLS = {"cmake": "cmake", "ctest": "ctest", "cpack": "cpack"}  # --cmake/--ctest/--cpack


def run(cmd, env=None, cwd=None, timeout=120):
    """Runs cmd; fails the test with its output when it exits non-zero."""
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, env=env, cwd=cwd, timeout=timeout)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, cmd))} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p.stdout


def check(condition, message):
    if not condition:
        sys.exit(f"FAIL: {message}")
    print(f"ok: {message}")


def clean_env():
    """The environment without VELBENCH_CONFIG_DIR: the programs must find their own files."""
    env = dict(os.environ)
    env.pop("VELBENCH_CONFIG_DIR", None)
    return env


def lcm_url():
    return f"udpm://239.255.76.67:{20000 + os.getpid() % 10000}?ttl=0"


def sim_run(velbenchd, log, env, config=None):
    """A short lockstep run of the daemon from `log`; returns its --json summary."""
    cmd = [velbenchd, "--clock", "sim", "--duration", SIM_DURATION_S, "--can", f"log:{log}?fast",
           "--lcm-url", lcm_url(), "--json"]
    if config is not None:
        cmd += ["--config", config]
    summary = json.loads(run(cmd, env=env, cwd="/"))
    check(not summary["tripped"] and summary["exit_reason"] == "duration reached",
          f"{velbenchd}: sim run ran its {SIM_DURATION_S} s ({summary['exit_reason']}, trip: {summary['trip_reason']})")
    check(summary["can"]["frames"] > 0 and summary["can"]["malformed"] == 0,
          f"{velbenchd}: {summary['can']['frames']} CAN frames from {log}")
    return summary


def commands_expected(summary, rate_hz):
    """BENCH_TorqueCmd frames a run of summary['steps'] periods sends at rate_hz (10 kHz loop)."""
    return round(summary["steps"] * 1e-4 * rate_hz)


def set_torque_rate(daemon_yaml, rate_hz):
    text = daemon_yaml.read_text()
    new, n = re.subn(r"(torque_command_rate_hz:\s*)[0-9.eE+-]+", rf"\g<1>{rate_hz}", text)
    check(n == 1, f"{daemon_yaml}: torque_command_rate_hz set to {rate_hz}")
    daemon_yaml.write_text(new)


def cmd_install(a):
    prefix = Path(a.prefix)
    shutil.rmtree(prefix, ignore_errors=True)
    run([TOOLS["cmake"], "--install", a.build, "--prefix", prefix])
    for f in ["bin/velbenchd", "bin/velbench", "lib/cmake/velbench/velbenchConfig.cmake",
              "include/velbench/version.hpp", "include/velbench/bench_state_t.hpp",
              "share/velbench/config/daemon/default.yaml", "share/velbench/python/velbench/bench_state_t.py",
              "share/velbench/scripts/replay_report.py"]:
        check((prefix / f).is_file(), f"installed {f}")
    check(not (prefix / "etc").exists(), "a prefix install writes no etc/ (that is the package's)")
    return 0


def python_types(prefix, env):
    """The installed Python LCM types encode and decode (PyPI lcm; skipped without it)."""
    env = dict(env, PYTHONPATH=str(prefix / "share/velbench/python"))
    code = ("import lcm, velbench; from velbench import bench_state_t as t; m = t(); m.seq = 7; "
            "print(t.decode(m.encode()).seq, velbench.__file__)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd="/")
    if "No module named 'lcm'" in p.stderr:
        print("skip: installed Python LCM types (no PyPI lcm module)")
        return
    seq, where = (p.stdout.split() + ["", ""])[:2]
    check(p.returncode == 0 and seq == "7" and where.startswith(str(prefix)),
          f"installed Python LCM types round-trip bench_state_t ({where or p.stderr.strip()})")


def cmd_tree(a):
    prefix = Path(a.prefix).resolve()
    env = clean_env()
    out = run([prefix / "bin/velbenchd", "--help"], env=env, cwd="/")
    check("--clock" in out and "--config" in out, "installed velbenchd --help")
    out = run([prefix / "bin/velbench", "--version"], env=env, cwd="/")
    check(out.strip() == f"velbench {a.version}", f"installed velbench --version: {out.strip()}")
    shipped = prefix / "share/velbench/config"
    analyze = json.loads(run([prefix / "bin/velbench", "analyze", "--json"], env=env, cwd="/"))
    check(analyze["config"] == str(shipped / "bench/default.yaml"),
          f"velbench analyze reads the installed bench file: {analyze['config']}")
    base = sim_run(prefix / "bin/velbenchd", shipped / PEDAL_LOG, env)
    check(base["can"]["torque_commands_sent"] == commands_expected(base, 100),
          "the daemon ran the installed configuration (100 Hz torque commands)")

    python_types(prefix, env)

    # A moved prefix finds its own tree; its etc/velbench, when there is one, comes first.
    work = Path(a.work)
    shutil.rmtree(work, ignore_errors=True)
    moved = work / "moved-prefix"
    shutil.copytree(prefix, moved, symlinks=True)
    set_torque_rate(moved / "share/velbench/config/daemon/default.yaml", 50)
    moved_run = sim_run(moved / "bin/velbenchd", moved / "share/velbench/config" / PEDAL_LOG, env)
    check(moved_run["can"]["torque_commands_sent"] == commands_expected(moved_run, 50),
          f"a moved prefix reads its own share/velbench/config ({moved_run['can']['torque_commands_sent']} commands at 50 Hz)")
    shutil.copytree(moved / "share/velbench/config", moved / "etc/velbench")
    set_torque_rate(moved / "etc/velbench/daemon/default.yaml", 20)
    sysconf_run = sim_run(moved / "bin/velbenchd", moved / "share/velbench/config" / PEDAL_LOG, env)
    check(sysconf_run["can"]["torque_commands_sent"] == commands_expected(sysconf_run, 20),
          "<prefix>/etc/velbench comes before <prefix>/share/velbench/config (20 Hz)")
    return 0


def cmd_consumer(a):
    prefix = Path(a.prefix).resolve()
    work = Path(a.work)
    shutil.rmtree(work, ignore_errors=True)
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    env = clean_env()
    run([TOOLS["cmake"], "-S", a.source, "-B", work, *generator, "-DCMAKE_BUILD_TYPE=Release",
         f"-DCMAKE_PREFIX_PATH={prefix}"], env=env)
    cache = (work / "CMakeCache.txt").read_text()
    found = re.search(r"^velbench_DIR:PATH=(.*)$", cache, re.M)
    check(found is not None and Path(found.group(1)).resolve() == prefix / "lib/cmake/velbench",
          f"find_package(velbench) found the installed package: {found.group(1) if found else None}")
    run([TOOLS["cmake"], "--build", work], env=env, timeout=300)
    out = run([TOOLS["ctest"], "--test-dir", work, "--output-on-failure"], env=env)
    check("100% tests passed" in out, "the consumer's HIL test passes against the install")
    return 0


def deb_contents(deb):
    listing = run(["dpkg-deb", "-c", deb])
    return {line.split()[5] for line in listing.splitlines() if line.strip()}  # mode owner size date time PATH


def verify_unit(unit, velbenchd, work):
    """systemd-analyze verify on the unit, ExecStart pointed at the extracted binary."""
    tool = shutil.which("systemd-analyze")
    if tool is None:
        print("skip: systemd-analyze verify (systemd-analyze not installed)")
        return
    copy = work / "velbenchd.service"
    copy.write_text(unit.read_text().replace("/usr/bin/velbenchd", str(velbenchd)))
    p = subprocess.run([tool, "verify", copy], capture_output=True, text=True, timeout=60)
    # Offline (no running systemd, e.g. a container) the verification of other units can fail;
    # only messages about this unit count.
    ours = [line for line in (p.stdout + p.stderr).splitlines() if copy.name in line]
    check(not ours, "systemd-analyze verify velbenchd.service" + ("" if not ours else ": " + "; ".join(ours)))


def cmd_deb(a):
    work = Path(a.work).resolve()
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    run([TOOLS["cpack"], "-G", "DEB", "--config", Path(a.build) / "CPackConfig.cmake", "-B", work / "out"], timeout=300)
    debs = sorted((work / "out").glob("velbench_*.deb"))
    check(len(debs) == 1, f"one package: {[d.name for d in debs]}")
    deb = debs[0]
    fields = {f: run(["dpkg-deb", "-f", deb, f]).strip() for f in ("Package", "Version", "Depends")}
    check(fields["Package"] == "velbench" and fields["Version"] == a.version,
          f"package {fields['Package']} {fields['Version']}, depends: {fields['Depends']}")
    contents = deb_contents(deb)
    for f in ["./usr/bin/velbenchd", "./usr/bin/velbench", "./etc/velbench/daemon/default.yaml",
              "./etc/velbench/can/vehicle.dbc", "./lib/systemd/system/velbenchd.service",
              "./usr/lib/cmake/velbench/velbenchConfig.cmake", "./usr/include/velbench/version.hpp",
              "./usr/share/velbench/config/bench/default.yaml"]:
        check(f in contents, f"{deb.name} holds {f}")
    control = work / "control"
    run(["dpkg-deb", "-e", deb, control])
    conffiles = (control / "conffiles").read_text().split()
    etc = sorted(f[1:] for f in contents if f.startswith("./etc/velbench/") and not f.endswith("/"))
    check(sorted(conffiles) == etc and etc, f"every file under /etc/velbench is a conffile ({len(etc)})")
    check((control / "postinst").is_file(), "postinst (the velbench system user)")

    root = work / "root"
    run(["dpkg-deb", "-x", deb, root])
    velbenchd = root / "usr/bin/velbenchd"
    out = run([velbenchd, "--help"], env=clean_env(), cwd="/")
    check("--clock" in out, "extracted velbenchd --help")
    env = clean_env()
    env["VELBENCH_CONFIG_DIR"] = str(root / "etc/velbench")
    summary = sim_run(velbenchd, root / "etc/velbench" / PEDAL_LOG, env, config=root / "etc/velbench/daemon/default.yaml")
    check(summary["version"] == a.version, f"the packaged daemon is version {summary['version']}")
    unit = root / "lib/systemd/system/velbenchd.service"
    text = unit.read_text()
    for line in ["ExecStart=/usr/bin/velbenchd --config /etc/velbench/daemon/default.yaml", "LimitRTPRIO=99",
                 "LimitMEMLOCK=infinity", "Restart=on-failure", "Type=simple"]:
        check(line in text.splitlines(), f"unit: {line}")
    exec_start = text.split("\nExecStart=")[1].splitlines()[0]
    check("--duration" not in exec_start and "--auto-start" not in exec_start,
          "the unit does not auto-start a maneuver (no --duration, no --auto-start)")
    verify_unit(unit, velbenchd, work)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("step", choices=["install", "tree", "consumer", "deb"])
    ap.add_argument("--build")
    ap.add_argument("--prefix")
    ap.add_argument("--source")
    ap.add_argument("--work")
    ap.add_argument("--version")
    for tool in TOOLS:
        ap.add_argument(f"--{tool}", default=TOOLS[tool])
    a = ap.parse_args()
    TOOLS.update({tool: getattr(a, tool) for tool in TOOLS})
    return {"install": cmd_install, "tree": cmd_tree, "consumer": cmd_consumer, "deb": cmd_deb}[a.step](a)


if __name__ == "__main__":
    sys.exit(main())
