cmake_minimum_required(VERSION 3.16)
project(ncs_compensation)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_message_files(FILES Measurement.msg ControlPacket.msg AppliedControl.msg ProxyEvent.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ncs_core
  CATKIN_DEPENDS message_runtime std_msgs
  DEPENDS EIGEN3 YAML_CPP)

# ROS-free core: Eigen and yaml-cpp only (DESIGN.md §4).
add_library(ncs_core
  src/actuator_buffer.cpp
  src/cli_args.cpp
  src/loop_simulator.cpp
  src/markov_chain.cpp
  src/matrix_format.cpp
  src/metrics.cpp
  src/plant_model.cpp
  src/predictor.cpp
  src/results_writer.cpp
  src/scenario.cpp
  src/setpoint_schedule.cpp
  src/yaml_reader.cpp)
target_include_directories(ncs_core PUBLIC include ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(ncs_core PUBLIC Eigen3::Eigen ${YAML_CPP_LIBRARIES})

add_executable(simulate_scenario src/tools/simulate_scenario_main.cpp)
target_link_libraries(simulate_scenario ncs_core)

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
install(TARGETS ncs_core simulate_scenario
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ncs_compensation/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)

if(CATKIN_ENABLE_TESTING)
  foreach(name actuator_buffer loop_simulator markov_chain metrics plant_model predictor
               results_writer scenario)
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
