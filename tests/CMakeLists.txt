include(GoogleTest)

# Unit tests: one executable per module, labelled "unit" (also run under ASan/UBSan in CI).
function(velbench_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE velbench_core velbench_ode velbench_scenario velbench_vehicle nlohmann_json::nlohmann_json
                        GTest::gtest_main velbench_warnings)
  target_compile_definitions(${name} PRIVATE
    VELBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

velbench_unit_test(core_test unit/dead_time_test.cpp unit/arkode_integrator_test.cpp)
velbench_unit_test(bench_test unit/three_mass_plant_test.cpp unit/encoder_test.cpp
                   unit/driven_wheel_arkode_test.cpp unit/two_wheel_blocks_test.cpp)
velbench_unit_test(control_test unit/design_test.cpp unit/design_crosscheck_test.cpp
                   unit/loop_analysis_test.cpp unit/speed_controllers_test.cpp)
velbench_unit_test(io_test unit/bench_config_test.cpp unit/csv_writer_test.cpp unit/drive_cycle_test.cpp)
velbench_unit_test(vehicle_test unit/battery_test.cpp unit/vehicle_blocks_test.cpp)

# Integration tests: closed loops in lockstep time and the CLI as a separate process.
add_executable(integration_test integration/single_wheel_loop_test.cpp integration/cli_analyze_test.cpp
               integration/scenarios_test.cpp integration/cli_scenario_test.cpp
               integration/street_model_test.cpp integration/cli_replay_test.cpp integration/vel_replay_test.cpp)
target_link_libraries(integration_test PRIVATE velbench_core velbench_scenario velbench_vehicle velbench_replay nlohmann_json::nlohmann_json
                      GTest::gtest_main velbench_warnings)
target_compile_definitions(integration_test PRIVATE
  VELBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VELBENCH_CLI="$<TARGET_FILE:velbench>")
add_dependencies(integration_test velbench)
gtest_discover_tests(integration_test PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)
