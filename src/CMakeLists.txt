add_library(velbench_core
  core/dead_time.cpp
  bench/driven_wheel.cpp
  bench/encoder.cpp
  control/zoh.cpp
  control/care.cpp
  control/pole_placement.cpp
  control/design.cpp
  control/speed_controllers.cpp
  control/moment_controller.cpp
  control/axle_controller.cpp
  control/loop_analysis.cpp
  control/bench_controllers.cpp
  control/bench_analysis.cpp
  io/config_reader.cpp
  io/bench_config.cpp
  io/csv_writer.cpp
  io/drive_cycle.cpp
  bench/simulated_wheel.cpp
  bench/safety_monitor.cpp
)
target_include_directories(velbench_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(velbench_core PUBLIC Eigen3::Eigen PRIVATE velbench_warnings)
target_link_libraries(velbench_core PUBLIC yaml-cpp)
target_compile_definitions(velbench_core PRIVATE VELBENCH_CONFIG_DIR="${VELBENCH_CONFIG_DIR}")

# Reference/stiff integration (SUNDIALS ARKODE): kept out of the loop library.
add_library(velbench_ode core/arkode_integrator.cpp)
target_link_libraries(velbench_ode PUBLIC velbench_core SUNDIALS::arkode SUNDIALS::nvecserial PRIVATE velbench_warnings)

# Scenarios (ch. 4.3.4-4.3.7): lockstep runs of the two-wheel bench, Monte Carlo studies.
add_library(velbench_scenario scenario/smooth_profile.cpp scenario/scenario_runner.cpp scenario/scenario_library.cpp)
target_link_libraries(velbench_scenario PUBLIC velbench_core PRIVATE velbench_warnings)

# Street vehicle and energy model (ch. 2).
add_library(velbench_vehicle
  vehicle/battery.cpp
  vehicle/powertrain.cpp
  vehicle/street_model.cpp
  io/vehicle_config.cpp
)
target_link_libraries(velbench_vehicle PUBLIC velbench_core velbench_ode PRIVATE velbench_warnings)

# Replay of drive cycles on the VEL bench (model levels, ch. 5).
add_library(velbench_replay replay/vel_replay.cpp)
target_link_libraries(velbench_replay PUBLIC velbench_scenario velbench_vehicle PRIVATE velbench_warnings)
