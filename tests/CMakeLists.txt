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

# Every C++ test and benchmark here is a ROS program.
include_directories(${catkin_INCLUDE_DIRS})

# ncs_test_executable(TARGET [LIBRARY...]): what every C++ test and benchmark here needs: the ROS
# libraries, and where the built tools, nodes and shipped configs are.
function(ncs_test_executable target)
  target_link_libraries(${target} ${catkin_LIBRARIES} ${ARGN})
  target_compile_definitions(${target} PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_PLANT_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_plant"
    NCS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/../ncs_compensation/config"
    NCS_SOURCE_ROOT="${PROJECT_SOURCE_DIR}/..")
endfunction()

# ncs_tool_test(NAME [LIBRARIES lib...] [DEPENDS target...]): integration/NAME.cpp, a gtest that
# runs the built tools (DEPENDS) as a user would; target run_tests_ncs_tests_gtest_NAME (also run
# by the sanitize pass).
function(ncs_tool_test name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES;DEPENDS" ${ARGN})
  catkin_add_gtest(${name} integration/${name}.cpp)
  ncs_test_executable(${name} ${ARG_LIBRARIES} gtest_main)
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
endfunction()

# ncs_rostest(TEST_FILE [EXECUTABLE NAME] [SOURCES file...] [LIBRARIES lib...]
#             [DEPENDS target...]): the whole-loop rostest rostest/TEST_FILE; with EXECUTABLE its
# test node rostest/NAME.cpp (and rostest/SOURCES) is built here, without it the launch file
# reuses a test node built for another (DEPENDS). Target
# run_tests_ncs_tests_rostest_rostest_TEST_FILE.
function(ncs_rostest test_file)
  cmake_parse_arguments(ARG "" "EXECUTABLE" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
  if(ARG_EXECUTABLE)
    list(TRANSFORM ARG_SOURCES PREPEND rostest/)
    add_rostest_gtest(${ARG_EXECUTABLE} rostest/${test_file} rostest/${ARG_EXECUTABLE}.cpp
                      ${ARG_SOURCES})
    ncs_test_executable(${ARG_EXECUTABLE} ${ARG_LIBRARIES})
    if(ARG_DEPENDS)
      add_dependencies(${ARG_EXECUTABLE} ${ARG_DEPENDS})
    endif()
  else()
    add_rostest(rostest/${test_file} DEPENDENCIES ${ARG_DEPENDS})
  endif()
endfunction()

# ncs_script_test(TYPE NAME SCRIPT [PARALLEL] [ARGS arg...] [DEPENDS target...]): the
# shell-driven test scripts/SCRIPT, called with its JUnit file TYPE-NAME.xml and ARGS; target
# run_tests_ncs_tests_TYPE_NAME. PARALLEL: it runs nothing in real time, so `ncs test` may run it
# beside another such target (the list: ncs_parallel_tests.txt in the build tree).
function(ncs_script_test type name script)
  cmake_parse_arguments(ARG "PARALLEL" "" "ARGS;DEPENDS" ${ARGN})
  if(ARG_PARALLEL)
    set_property(GLOBAL APPEND PROPERTY NCS_PARALLEL_TESTS run_tests_${PROJECT_NAME}_${type}_${name})
  endif()
  set(xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/${type}-${name}.xml)
  string(REPLACE ";" " " args "${ARG_ARGS}")
  set(dependencies)
  if(ARG_DEPENDS)
    set(dependencies DEPENDENCIES ${ARG_DEPENDS})
  endif()
  catkin_run_tests_target(${type} ${name} ${type}-${name}.xml
    COMMAND "${PROJECT_SOURCE_DIR}/scripts/${script} ${xml} ${args}" ${dependencies})
endfunction()

# The nodes of a loop around the simulated plant, which most script tests launch.
set(loop_nodes run_logger_node plant_node controller_node actuator_node delay_proxy_node)

if(CATKIN_ENABLE_TESTING)
  # --- Tools, run as a user would: files written, exit codes, refusals (tests/integration).
  ncs_tool_test(test_simulate_tool DEPENDS simulate_scenario)
  # Every shipped config/*.yaml through the reader of the component that loads it.
  ncs_tool_test(test_shipped_configs LIBRARIES ncs_plant_ros)
  ncs_tool_test(test_stability_tool DEPENDS check_stability)
  ncs_tool_test(test_design_gain_tool DEPENDS design_gain check_stability)
  # fit_delay_chain on CSVs and bags written by the test (rosbag C++ API), every bad input class.
  ncs_tool_test(test_fit_tool DEPENDS fit_delay_chain simulate_scenario)
  # Every tool's exit codes and resource bounds (docs/testing.md "Exit codes").
  ncs_tool_test(test_tool_exit_codes
    DEPENDS simulate_scenario replay_check check_stability fit_delay_chain bag_to_results)

  # --- Whole-loop rostests: the nodes, launched as a user would, checked against the core.
  ncs_rostest(paper_loop.test EXECUTABLE test_paper_loop)
  ncs_rostest(paper_loop_composed.test DEPENDS test_paper_loop)
  # The paper loop on a simulated clock at 10 x real time, checked by the paper loop's test node.
  ncs_rostest(sim_time_loop.test DEPENDS test_paper_loop sim_clock)
  ncs_rostest(proxy_models.test EXECUTABLE test_proxy_models)
  # The delay monitor on a loop whose network switches chain (docs/monitor.md).
  ncs_rostest(delay_monitor.test EXECUTABLE test_delay_monitor_node LIBRARIES yaml-cpp
    DEPENDS delay_monitor_node fit_delay_chain)
  # Hostile messages and crafted raw bytes against the running nodes (docs/testing.md "Reliability").
  ncs_rostest(hostile_input.test EXECUTABLE test_hostile_input)
  # The controller's set-point topic (docs/lab_model.md).
  ncs_rostest(setpoint_topic.test EXECUTABLE test_setpoint_topic)
  # A plant held at an operating point u_op != 0 (docs/lab.md "Operating point").
  ncs_rostest(operating_point.test EXECUTABLE test_operating_point_loop)
  # Lifecycle faults (docs/testing.md "Reliability"): the test starts, kills (by pid) and restarts
  # the nodes itself (rostest/loop_harness.h).
  ncs_rostest(lifecycle.test EXECUTABLE test_lifecycle
    DEPENDS plant_node controller_node actuator_node delay_proxy_node)
  # Network collapse (trace replay), loss bursts, duplication, reordering on the control channel.
  ncs_rostest(network_faults.test EXECUTABLE test_network_faults
    DEPENDS plant_node controller_node actuator_node delay_proxy_node)
  # Loops by name: two loops inside <group ns="lab/robot1"> / "lab/robot2", one run logger.
  ncs_rostest(named_loops.test EXECUTABLE test_named_loops)
  # The lab loop around the example cart-pole (docs/lab.md "Your own plant"), and the actuator's
  # fallbacks in the same launch (docs/lab.md "When things fail").
  ncs_rostest(lab_loop.test EXECUTABLE test_lab_loop SOURCES test_lab_fallback.cpp
    DEPENDS sensor_node cartpole_node controller_node actuator_node delay_proxy_node)

  # --- Shell-driven tests (tests/scripts).
  # rosbag round trip of a whole run (two launches in sequence).
  ncs_script_test(bag replay test_bag_replay.sh DEPENDS ${loop_nodes})
  # A recorded run's measurements into a fresh controller on the bag's clock: every control
  # packet again, bit for bit, none lost (replay_controller.launch).
  ncs_script_test(replay controller test_replay_controller.sh DEPENDS ${loop_nodes})
  # ncs report (bag -> byte-identical CSVs, summary.md, PNGs) and ncs watch on a played bag.
  ncs_script_test(report bag test_report.sh DEPENDS ${loop_nodes} bag_to_results fit_delay_chain)
  # Two hosts over Cyclone DDS in network namespaces (docs/multihost_dds.md); as root only,
  # otherwise reported as skipped.
  ncs_script_test(multihost dds test_multihost_dds.sh DEPENDS ${loop_nodes} replay_check)
  # docs/testing.md "Reliability": every node and tool refuses bad configuration (exit 3,
  # parameter, value, rule); nodes wait for /clock under /use_sim_time.
  ncs_script_test(param refusal test_param_refusal.sh PARALLEL
    DEPENDS ${loop_nodes} simulate_scenario check_stability replay_check)
  # The install space alone: installed to a temporary prefix, paper.launch and fit_delay_chain
  # run from its setup.bash in a clean environment (docs/testing.md "Install space").
  ncs_script_test(install space test_install_space.sh PARALLEL ARGS ${CMAKE_BINARY_DIR}
    DEPENDS ${loop_nodes} fit_delay_chain)
  # Every launch and rostest file: `roslaunch --nodes` resolves it, roslaunch-check validates it.
  ncs_script_test(launch files test_launch_files.sh PARALLEL ARGS ${CMAKE_CURRENT_SOURCE_DIR}/..
    DEPENDS ${loop_nodes} test_paper_loop test_proxy_models test_hostile_input test_lifecycle
            test_network_faults)
  # Every YAML file of the tree loads with PyYAML (rosparam load, roslaunch, the Python tools).
  ncs_script_test(yaml files test_yaml_files.sh PARALLEL ARGS ${CMAKE_CURRENT_SOURCE_DIR}/..)
  # ncs format --check: every C++ file as clang-format writes it, no line over 100 columns.
  ncs_script_test(format check test_format.sh PARALLEL)
  # catkin_lint over the four packages (docs/testing.md "Lint").
  ncs_script_test(lint catkin_lint test_catkin_lint.sh PARALLEL)
  # count_results.py (the last line of `ncs test`) on hand-made result trees: rostest wrappers
  # add no passes, their failures count.
  ncs_script_test(count results test_count_results.sh PARALLEL)
  # CI stops only the processes it started: a roscore started beforehand survives (.ci/run).
  ncs_script_test(ci processes test_ci_processes.sh PARALLEL)
  # Docs that cannot drift: no commit hash in docs/, CHANGELOG's hashes exist, every test target
  # in docs/testing_claims.md, every ncs command shown exists, versions agree.
  ncs_script_test(docs check test_docs.sh PARALLEL ARGS ${CMAKE_BINARY_DIR})
  # libFuzzer harnesses (tests/fuzz/CMakeLists.txt, clang), each run for a fixed number of inputs.
  add_subdirectory(fuzz)
  set(fuzz_dependencies ncs_compensation_generate_messages_cpp)
  if(TARGET ncs_fuzzers)
    list(APPEND fuzz_dependencies ncs_fuzzers)
  endif()
  ncs_script_test(fuzz harnesses test_fuzz.sh PARALLEL ARGS ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20000
    DEPENDS ${fuzz_dependencies})
endif()

# Benchmarks (tests/bench, docs/benchmarks.md; run by `ncs bench`, not by `ncs test`) and their
# smoke test.
add_subdirectory(bench)

# The targets `ncs test` may run side by side (launch_scripts/lib/test.sh).
get_property(parallel_tests GLOBAL PROPERTY NCS_PARALLEL_TESTS)
string(REPLACE ";" "\n" parallel_tests "${parallel_tests}")
file(WRITE ${CMAKE_BINARY_DIR}/ncs_parallel_tests.txt "${parallel_tests}\n")
