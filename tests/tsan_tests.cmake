# SPDX-License-Identifier: Apache-2.0
# ThreadSanitizer (issue 17 item 3): the tests of the threaded code, discovered a second time with
# the prefix "tsan." and the label `tsan`, in the tsan build only (included from tests/CMakeLists.txt
# when VELBENCH_SANITIZERS has "thread"; the unit and integration labels stay as they are).
# `ctest --preset tsan` runs this label; scripts/tsan.sh builds velbench_tsan_tests and runs it.
#
#   canbus_test            CanReceiver thread + SPSC queue, UDP/cannelloni bus, lockstep input
#   core_test              SpscQueue: two threads, every item in order
#   rt_test                RtLoop (stop and Stats() from another thread: the seqlock), LcmPublisher thread
#   daemon_core_test       BenchCore and the lifecycle (in-process)
#   operator_client_test   OperatorClient / `velbench bench` against a fake velbenchd thread over LCM
#   drive_test             UdpDriveBench against the drive simulator in a thread
#   hil_test               velbenchd (RtLoop, CanReceiver, CanSender, LcmPublisher, command listener)
#   daemon_lifecycle_test  velbenchd built with TSan as a process in lockstep; `velbench ecu-sim` and
#                          `velbench bench` are the release build's (VELBENCH_TEST_CLI, tests/CMakeLists.txt)
#
# Left out (not races: wall-clock throughput or timing under TSan's 5-15x slowdown):
#   Hil.TrackingDuringAManeuverInLockstep, DaemonLifecycle.TwoManeuversBackToBackTwoSummaries and
#   DaemonLifecycle.ADriveLinkFault*: ecu-sim plays a WLTC minute at --speed 20 (200,000 loop steps
#   per wall second); velbenchd under TSan (compute p99 ~350 us) falls behind, the CAN datagrams
#   overflow the socket (RcvbufErrors) and the CAN watchdog trips at ~7 s of simulated time.
#   UdpDriveBench.KeepAlivesFeedTheWatchdogWithoutSteppingAndSilenceTripsIt: compares wall times
#   taken before the drive-simulator thread starts with its trip time; a slow thread start breaks it.
# Reports in child processes (velbenchd, ecu-sim) go to TSAN_OPTIONS log_path files that
# scripts/tsan.sh checks after the run (a child's stderr is a test's temporary file).
set(_tsan_properties LABELS tsan TIMEOUT 300)
set(_tsan_env ENVIRONMENT "VELBENCH_CONFIG_DIR=${PROJECT_SOURCE_DIR}/config")
gtest_discover_tests(canbus_test TEST_PREFIX tsan. PROPERTIES ${_tsan_properties} DISCOVERY_TIMEOUT 60)
gtest_discover_tests(core_test TEST_PREFIX tsan. TEST_FILTER "SpscQueue.*" PROPERTIES ${_tsan_properties}
                     DISCOVERY_TIMEOUT 60)
gtest_discover_tests(rt_test TEST_PREFIX tsan. TEST_FILTER "RtLoop.*:LcmPublisher.*" PROPERTIES ${_tsan_properties}
                     DISCOVERY_TIMEOUT 60)
gtest_discover_tests(daemon_core_test TEST_PREFIX tsan. PROPERTIES ${_tsan_properties} DISCOVERY_TIMEOUT 60)
gtest_discover_tests(operator_client_test TEST_PREFIX tsan. PROPERTIES ${_tsan_properties} DISCOVERY_TIMEOUT 60)
gtest_discover_tests(drive_test TEST_PREFIX tsan.
                     TEST_FILTER "UdpDriveBench.*:-UdpDriveBench.KeepAlivesFeedTheWatchdogWithoutSteppingAndSilenceTripsIt"
                     PROPERTIES ${_tsan_properties} DISCOVERY_TIMEOUT 60)
gtest_discover_tests(hil_test TEST_PREFIX tsan. TEST_FILTER "-Hil.TrackingDuringAManeuverInLockstep"
                     PROPERTIES ${_tsan_properties} ${_tsan_env} DISCOVERY_TIMEOUT 60)
gtest_discover_tests(daemon_lifecycle_test TEST_PREFIX tsan.
                     TEST_FILTER "-DaemonLifecycle.TwoManeuversBackToBackTwoSummaries:DaemonLifecycle.ADriveLinkFault*"
                     PROPERTIES ${_tsan_properties} ${_tsan_env} DISCOVERY_TIMEOUT 60)

# What the tsan label needs, so scripts/tsan.sh builds only that (velbenchd comes with the HIL
# tests' dependencies; the CLI is the release build's).
add_custom_target(velbench_tsan_tests)
add_dependencies(velbench_tsan_tests canbus_test core_test rt_test daemon_core_test operator_client_test drive_test
                 hil_test daemon_lifecycle_test)
