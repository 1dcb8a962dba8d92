cmake_minimum_required(VERSION 3.16)
project(ncs_compensation)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# rosbag brings pluginlib, whose CMake runs ament's Python helpers through FindPython3: make that
# the interpreter catkin uses (Debian's, DESIGN.md §5), not whatever python3 is first on PATH.
if(PYTHON_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${PYTHON_EXECUTABLE})
endif()
find_package(catkin REQUIRED COMPONENTS roscpp message_generation std_msgs rosbag)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# Cyclone DDS between hosts (README "Cyclone DDS between hosts"): idlc generates the C types of
# idl/ncs_loop.idl at build time; only src/ros/dds_channel.cpp includes them and <dds/dds.h>.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET ncs_loop_idl FILES idl/ncs_loop.idl DEFAULT_EXTENSIBILITY final)

add_message_files(FILES Measurement.msg ControlPacket.msg AppliedControl.msg ProxyEvent.msg Counters.msg
                  PacketReceipt.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ncs_core ncs_proxy_core ncs_proxy_ros ncs_ros
  CATKIN_DEPENDS roscpp rosbag message_runtime std_msgs
  DEPENDS EIGEN3 YAML_CPP)

# ROS-free core: Eigen and yaml-cpp only (DESIGN.md §4).
add_library(ncs_core
  src/actuator_buffer.cpp
  src/cli_args.cpp
  src/loop_simulator.cpp
  src/markov_chain.cpp
  src/matrix_format.cpp
  src/measurement_filter.cpp
  src/stamp_check.cpp
  src/metrics.cpp
  src/plant_model.cpp
  src/predictor.cpp
  src/replay.cpp
  src/results_writer.cpp
  src/scenario.cpp
  src/setpoint_schedule.cpp
  src/yaml_reader.cpp)
target_include_directories(ncs_core PUBLIC include ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(ncs_core PUBLIC Eigen3::Eigen ${YAML_CPP_LIBRARIES})

# Delay proxy core (DESIGN.md §2): ROS-free network emulator on top of ncs_core.
add_library(ncs_proxy_core
  src/age_schedule.cpp
  src/chi_square.cpp
  src/delay_trace.cpp
  src/emulator_options.cpp
  src/network_emulator.cpp)
target_link_libraries(ncs_proxy_core PUBLIC ncs_core)

# Delay proxy, ROS side: the bag trace reader (rosbag); its header is ROS-free.
add_library(ncs_proxy_ros src/ros/delay_trace_bag.cpp)
target_include_directories(ncs_proxy_ros PUBLIC src
                           PRIVATE ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(ncs_proxy_ros PUBLIC ncs_proxy_core PRIVATE ${catkin_LIBRARIES})
add_dependencies(ncs_proxy_ros ${PROJECT_NAME}_generate_messages_cpp)

add_executable(simulate_scenario src/tools/simulate_scenario_main.cpp)
target_link_libraries(simulate_scenario ncs_core)
add_executable(replay_check src/tools/replay_check_main.cpp)
target_link_libraries(replay_check ncs_core)

# Stability analysis (README "Stability analysis"): ROS-free, Eigen + CSDP (libsdp-dev). CSDP is
# only included by csdp_solver.cpp and only ever runs in a forked child (isolated_call.cpp).
add_library(ncs_stability
  src/csdp_solver.cpp
  src/extended_model.cpp
  src/isolated_call.cpp
  src/lmi_condition.cpp
  src/monte_carlo.cpp
  src/ms_stability.cpp
  src/stability_analysis.cpp
  src/stability_tool.cpp)
target_include_directories(ncs_stability PUBLIC include)
target_link_libraries(ncs_stability PUBLIC ncs_core PRIVATE sdp lapack blas m)

add_executable(check_stability src/tools/check_stability_main.cpp)
target_link_libraries(check_stability ncs_stability)

install(TARGETS ncs_stability check_stability
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Thin ROS adapters over the core (DESIGN.md §4) and the nodes' few-line mains.
add_library(ncs_ros
  src/ros/actuator_node.cpp
  src/ros/controller_node.cpp
  src/ros/dds_channel.cpp
  src/ros/delay_proxy_node.cpp
  src/ros/loop_channel.cpp
  src/ros/msg_conversions.cpp
  src/ros/node_runner.cpp
  src/ros/param_yaml.cpp
  src/ros/run_logger_node.cpp
  src/ros/run_recorder.cpp)
target_include_directories(ncs_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(ncs_ros PUBLIC ncs_core ncs_proxy_ros ${catkin_LIBRARIES} PRIVATE ncs_loop_idl CycloneDDS::ddsc)
add_dependencies(ncs_ros ${PROJECT_NAME}_generate_messages_cpp)
foreach(node controller actuator delay_proxy run_logger)
  add_executable(${node}_node src/nodes/${node}_node_main.cpp)
  target_link_libraries(${node}_node ncs_ros)
endforeach()

# Reports (README "Reports and plots"): a bag of a run into the results contract, via RunRecorder.
add_executable(bag_to_results src/tools/bag_to_results_main.cpp)
target_link_libraries(bag_to_results ncs_ros)
target_compile_definitions(bag_to_results PRIVATE NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
install(TARGETS bag_to_results RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ncs_core ncs_ros simulate_scenario replay_check controller_node actuator_node
                delay_proxy_node run_logger_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ncs_proxy_core ncs_proxy_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ncs_compensation/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)

if(CATKIN_ENABLE_TESTING)
  foreach(name actuator_buffer loop_simulator markov_chain measurement_filter metrics plant_model predictor
               replay results_writer scenario)
    catkin_add_gtest(test_${name} test/test_${name}.cpp
                     WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${name} ncs_core gtest_main)
    target_compile_definitions(test_${name} PRIVATE
      NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  endforeach()
  foreach(name csdp_solver extended_model lmi_condition ms_stability stability_analysis)
    catkin_add_gtest(test_${name} test/test_${name}.cpp
                     WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${name} ncs_stability gtest_main)
    target_compile_definitions(test_${name} PRIVATE
      NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  endforeach()
endif()

if(CATKIN_ENABLE_TESTING)
  foreach(name age_model chi_square emulator_options network_emulator)
    catkin_add_gtest(test_${name} test/test_${name}.cpp
                     WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${name} ncs_proxy_core gtest_main)
    target_compile_definitions(test_${name} PRIVATE
      NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  endforeach()
  catkin_add_gtest(test_delay_trace_bag test/test_delay_trace_bag.cpp)
  target_include_directories(test_delay_trace_bag PRIVATE ${catkin_INCLUDE_DIRS}
                             ${CATKIN_DEVEL_PREFIX}/include)
  target_link_libraries(test_delay_trace_bag ncs_proxy_ros ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_delay_trace_bag ${PROJECT_NAME}_generate_messages_cpp)
  # The layout check before deserialization (README "Reliability", F1); no roscore.
  catkin_add_gtest(test_serialized_layout test/test_serialized_layout.cpp)
  target_include_directories(test_serialized_layout PRIVATE include ${catkin_INCLUDE_DIRS}
                             ${CATKIN_DEVEL_PREFIX}/include)
  target_link_libraries(test_serialized_layout ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_serialized_layout ${PROJECT_NAME}_generate_messages_cpp)
endif()

# Delay-chain fit (README, "Fitting the delay chain"): ROS-free library ncs_fit (Ceres), and the
# tool fit_delay_chain, whose bag reader is its only ROS-using part.
find_package(Ceres REQUIRED)
add_library(ncs_fit
  src/age_log_reader.cpp
  src/fit_report.cpp
  src/fit_tool.cpp
  src/markov_fit.cpp
  src/transition_statistics.cpp)
target_include_directories(ncs_fit PUBLIC include)
target_link_libraries(ncs_fit PUBLIC ncs_core Ceres::ceres)

add_executable(fit_delay_chain src/tools/fit_delay_chain_main.cpp src/tools/age_bag_reader.cpp)
target_include_directories(fit_delay_chain PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(fit_delay_chain ncs_fit ${catkin_LIBRARIES})
add_dependencies(fit_delay_chain ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS ncs_fit fit_delay_chain
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_markov_fit test/test_markov_fit.cpp WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_markov_fit ncs_fit gtest_main)
endif()
