cmake_minimum_required(VERSION 3.16)
project(ncs_tests)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The tests, benchmarks and their scripts run from the build and source trees (ncs test, ncs
# bench): none is installed.
#catkin_lint: ignore uninstalled_target
#catkin_lint: ignore uninstalled_script
# Debian's rosbag pulls in ament_cmake generators that must run under Debian's python.
if(PYTHON_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE "${PYTHON_EXECUTABLE}")
endif()
find_package(catkin REQUIRED COMPONENTS diagnostic_msgs ncs_compensation ncs_plant rosbag roscpp rostest
             std_msgs)
catkin_package(CATKIN_DEPENDS diagnostic_msgs ncs_compensation ncs_plant rosbag roscpp std_msgs)

if(CATKIN_ENABLE_TESTING)
  # Runs the installed tools as a user would, checking files written and exit codes.
  catkin_add_gtest(test_simulate_tool integration/test_simulate_tool.cpp)
  target_include_directories(test_simulate_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_simulate_tool ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_simulate_tool simulate_scenario)
  target_compile_definitions(test_simulate_tool PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")

  # Whole-loop rostests: the nodes, launched as a user would, checked against the core.
  add_rostest_gtest(test_paper_loop rostest/paper_loop.test rostest/test_paper_loop.cpp)
  add_rostest(rostest/paper_loop_composed.test DEPENDENCIES test_paper_loop)
  target_include_directories(test_paper_loop PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_paper_loop ${catkin_LIBRARIES})
  add_rostest_gtest(test_proxy_models rostest/proxy_models.test rostest/test_proxy_models.cpp)
  target_include_directories(test_proxy_models PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_proxy_models ${catkin_LIBRARIES})
  # The delay monitor on a loop whose network switches chain (docs/monitor.md).
  add_rostest_gtest(test_delay_monitor_node rostest/delay_monitor.test rostest/test_delay_monitor_node.cpp)
  target_include_directories(test_delay_monitor_node PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_delay_monitor_node ${catkin_LIBRARIES} yaml-cpp)
  target_compile_definitions(test_delay_monitor_node PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation")
  add_dependencies(test_delay_monitor_node delay_monitor_node fit_delay_chain)
  # Hostile messages and crafted raw bytes against the running nodes (docs/testing.md "Reliability").
  add_rostest_gtest(test_hostile_input rostest/hostile_input.test rostest/test_hostile_input.cpp)
  target_include_directories(test_hostile_input PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_hostile_input ${catkin_LIBRARIES})
  # The controller's set-point topic (docs/lab_model.md).
  add_rostest_gtest(test_setpoint_topic rostest/setpoint_topic.test rostest/test_setpoint_topic.cpp)
  target_include_directories(test_setpoint_topic PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_setpoint_topic ${catkin_LIBRARIES})

  # Lifecycle faults (docs/testing.md "Reliability"): the test starts, kills (by pid) and restarts the
  # nodes itself (rostest/loop_harness.h).
  add_rostest_gtest(test_lifecycle rostest/lifecycle.test rostest/test_lifecycle.cpp)
  target_include_directories(test_lifecycle PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_lifecycle ${catkin_LIBRARIES})
  target_compile_definitions(test_lifecycle PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_PLANT_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_plant")
  add_dependencies(test_lifecycle plant_node controller_node actuator_node delay_proxy_node)
  # Network collapse (trace replay), loss bursts, duplication, reordering on the control channel.
  add_rostest_gtest(test_network_faults rostest/network_faults.test rostest/test_network_faults.cpp)
  target_include_directories(test_network_faults PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_network_faults ${catkin_LIBRARIES})
  target_compile_definitions(test_network_faults PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_PLANT_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_plant")
  add_dependencies(test_network_faults plant_node controller_node actuator_node delay_proxy_node)

  # Loops by name: two loops inside <group ns="lab/robot1"> / "lab/robot2", one run logger.
  add_rostest_gtest(test_named_loops rostest/named_loops.test rostest/test_named_loops.cpp)
  target_include_directories(test_named_loops PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_named_loops ${catkin_LIBRARIES})
  # The paper loop on a simulated clock at 10 x real time, checked by the paper loop's test node.
  add_rostest(rostest/sim_time_loop.test DEPENDENCIES test_paper_loop sim_clock)
  # The lab loop around the example cart-pole (docs/lab.md "Your own plant").
  add_rostest_gtest(test_lab_loop rostest/lab_loop.test rostest/test_lab_loop.cpp)
  target_include_directories(test_lab_loop PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_lab_loop ${catkin_LIBRARIES})
  target_compile_definitions(test_lab_loop PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_PLANT_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_plant")
  add_dependencies(test_lab_loop sensor_node cartpole_node controller_node actuator_node delay_proxy_node)

  # rosbag round trip of a whole run (shell-driven: two launches in sequence).
  catkin_run_tests_target("bag" "replay" "bag-replay.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_bag_replay.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/bag-replay.xml"
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node)
  # A recorded run's measurements into a fresh controller on the bag's clock: every control
  # packet again, bit for bit, none lost (replay_controller.launch).
  catkin_run_tests_target("replay" "controller" "replay-controller.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_replay_controller.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/replay-controller.xml"
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node delay_proxy_node)
  # ncs report (bag -> byte-identical CSVs, summary.md, PNGs) and ncs watch on a played bag.
  catkin_run_tests_target("report" "bag" "report.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_report.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/report.xml"
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node bag_to_results fit_delay_chain)

  # Two hosts over Cyclone DDS in network namespaces (docs/multihost_dds.md); as
  # root only, otherwise reported as skipped.
  catkin_run_tests_target("multihost" "dds" "multihost-dds.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_multihost_dds.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/multihost-dds.xml"
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node delay_proxy_node replay_check)

  # Every shipped config/*.yaml through the reader of the component that loads it.
  catkin_add_gtest(test_shipped_configs integration/test_shipped_configs.cpp)
  target_include_directories(test_shipped_configs PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_shipped_configs ncs_plant_ros ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_shipped_configs PRIVATE NCS_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/..")

  # check_stability (docs/stability.md).
  catkin_add_gtest(test_stability_tool integration/test_stability_tool.cpp)
  target_include_directories(test_stability_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_stability_tool ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_stability_tool check_stability)
  target_compile_definitions(test_stability_tool PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")
  # design_gain (docs/stability.md "Designing a gain").
  catkin_add_gtest(test_design_gain_tool integration/test_design_gain_tool.cpp)
  target_include_directories(test_design_gain_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_design_gain_tool ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_design_gain_tool design_gain check_stability)
  target_compile_definitions(test_design_gain_tool PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")
endif()

if(CATKIN_ENABLE_TESTING)
  # fit_delay_chain on CSVs and bags written by the test (rosbag C++ API), every bad input class.
  catkin_add_gtest(test_fit_tool integration/test_fit_tool.cpp)
  target_include_directories(test_fit_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_fit_tool ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_fit_tool fit_delay_chain simulate_scenario)
  target_compile_definitions(test_fit_tool PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")
  # Every tool's exit codes and resource bounds (docs/testing.md "Exit codes").
  catkin_add_gtest(test_tool_exit_codes integration/test_tool_exit_codes.cpp)
  target_include_directories(test_tool_exit_codes PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_tool_exit_codes ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_tool_exit_codes simulate_scenario replay_check check_stability fit_delay_chain
                   bag_to_results)
  target_compile_definitions(test_tool_exit_codes PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")
endif()

# Benchmark input generator for tests/bench/bench_fit.sh (not a test).
add_executable(generate_ages bench/generate_ages.cpp)
target_include_directories(generate_ages PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(generate_ages ${catkin_LIBRARIES})

# Benchmarks (tests/bench, docs/benchmarks.md; run by `ncs bench`, not by `ncs test`).
find_package(benchmark REQUIRED)
add_executable(bench_compute bench/bench_compute.cpp)
target_include_directories(bench_compute PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(bench_compute ${catkin_LIBRARIES} benchmark::benchmark)
add_executable(bench_bare_pair bench/bare_pair.cpp)
target_include_directories(bench_bare_pair PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(bench_bare_pair ${catkin_LIBRARIES})
add_dependencies(bench_bare_pair ncs_compensation_generate_messages_cpp)
add_executable(bench_loop_probe bench/loop_probe.cpp)
target_include_directories(bench_loop_probe PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(bench_loop_probe ${catkin_LIBRARIES})
add_dependencies(bench_loop_probe ncs_compensation_generate_messages_cpp)
add_executable(bench_scale_probe bench/scale_probe.cpp)
target_include_directories(bench_scale_probe PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(bench_scale_probe ${catkin_LIBRARIES})
add_dependencies(bench_scale_probe ncs_compensation_generate_messages_cpp)
add_executable(bench_timer_probe bench/timer_probe.cpp)
target_link_libraries(bench_timer_probe pthread)
add_executable(bench_hop_probe bench/hop_probe.cpp)
target_include_directories(bench_hop_probe PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(bench_hop_probe ${catkin_LIBRARIES})
add_dependencies(bench_hop_probe ncs_compensation_generate_messages_cpp)
if(CATKIN_ENABLE_TESTING)
  # The benchmark binaries start and print their header (measures nothing).
  catkin_run_tests_target("bench" "smoke" "bench-smoke.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_bench_smoke.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/bench-smoke.xml ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}"
    DEPENDENCIES bench_compute bench_bare_pair bench_loop_probe bench_scale_probe bench_timer_probe
                 bench_hop_probe)
endif()

if(CATKIN_ENABLE_TESTING)
  # docs/testing.md "Reliability": every node and tool refuses bad configuration (exit 3, parameter, value,
  # rule); nodes wait for /clock under /use_sim_time.
  catkin_run_tests_target("param" "refusal" "param-refusal.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_param_refusal.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/param-refusal.xml"
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node delay_proxy_node
                 simulate_scenario check_stability replay_check)
  # The install space alone: installed to a temporary prefix, paper.launch and fit_delay_chain
  # run from its setup.bash in a clean environment (docs/testing.md "Install space").
  catkin_run_tests_target("install" "space" "install-space.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_install_space.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/install-space.xml ${CMAKE_BINARY_DIR}"
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node delay_proxy_node fit_delay_chain)
  # ncs format --check: every C++ file as clang-format writes it, no line over 100 columns.
  catkin_run_tests_target("format" "check" "format-check.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_format.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/format-check.xml")
  # catkin_lint over the four packages (docs/testing.md "Lint").
  catkin_run_tests_target("lint" "catkin_lint" "catkin-lint.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_catkin_lint.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/catkin-lint.xml")
  # libFuzzer harnesses (tests/fuzz/CMakeLists.txt, clang), each run for a fixed number of inputs.
  add_subdirectory(fuzz)
  set(fuzz_dependencies ncs_compensation_generate_messages_cpp)
  if(TARGET ncs_fuzzers)
    list(APPEND fuzz_dependencies ncs_fuzzers)
  endif()
  # Every launch and rostest file: `roslaunch --nodes` resolves it, roslaunch-check validates it.
  catkin_run_tests_target("launch" "files" "launch-files.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_launch_files.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/launch-files.xml ${CMAKE_CURRENT_SOURCE_DIR}/.."
    DEPENDENCIES run_logger_node plant_node controller_node actuator_node delay_proxy_node
                 test_paper_loop test_proxy_models test_hostile_input test_lifecycle test_network_faults)
  # count_results.py (the last line of `ncs test`) on hand-made result trees: rostest wrappers
  # add no passes, their failures count.
  catkin_run_tests_target("count" "results" "count-results.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_count_results.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/count-results.xml")
  catkin_run_tests_target("fuzz" "harnesses" "fuzz.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_fuzz.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/fuzz.xml ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20000"
    DEPENDENCIES ${fuzz_dependencies})
endif()
