# SPDX-License-Identifier: Apache-2.0
add_executable(velbench_core_bench core_loop_bench.cpp)
target_link_libraries(velbench_core_bench PRIVATE velbench_loop benchmark::benchmark velbench_warnings)
set_target_properties(velbench_core_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(velbench_two_wheel_bench two_wheel_bench.cpp)
target_link_libraries(velbench_two_wheel_bench PRIVATE velbench_scenario benchmark::benchmark velbench_warnings)
set_target_properties(velbench_two_wheel_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(velbench_street_bench street_model_bench.cpp)
target_link_libraries(velbench_street_bench PRIVATE velbench_vehicle benchmark::benchmark velbench_warnings)
set_target_properties(velbench_street_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(velbench_replay_bench vel_replay_bench.cpp)
target_link_libraries(velbench_replay_bench PRIVATE velbench_replay benchmark::benchmark velbench_warnings)
set_target_properties(velbench_replay_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Real-time loop latency at 10 kHz next to cyclictest (a plain executable: one long run).
add_executable(velbench_rt_latency_bench rt_latency_bench.cpp)
target_link_libraries(velbench_rt_latency_bench PRIVATE velbench_rt velbench_warnings)
set_target_properties(velbench_rt_latency_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Offline plant identification (issue 7): FitPlant on 10 s of 10 kHz data, target <= 10 s.
add_executable(velbench_fit_bench fit_bench.cpp)
target_link_libraries(velbench_fit_bench PRIVATE velbench_fit benchmark::benchmark velbench_warnings)
set_target_properties(velbench_fit_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# NARX torque model (ch. 5.3): ns per evaluation step, training time on one hour of 100 Hz data.
add_executable(velbench_narx_bench narx_bench.cpp)
target_link_libraries(velbench_narx_bench PRIVATE velbench_narx benchmark::benchmark velbench_warnings)
set_target_properties(velbench_narx_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Roller dynamometer (ch. 3, issue 8): NEDC on the roller at 1 ms, target <= 200 ms wall.
add_executable(velbench_roller_bench roller_bench.cpp)
target_link_libraries(velbench_roller_bench PRIVATE velbench_roller benchmark::benchmark velbench_warnings)
set_target_properties(velbench_roller_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
