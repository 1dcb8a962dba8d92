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
endif()

# Delay-chain fit (README, "Fitting the delay chain"): ROS-free library ncs_fit (Ceres), and the
# tool fit_delay_chain, whose bag reader is its only ROS-using part.
find_package(Ceres REQUIRED)
# Debian's rosbag pulls in pluginlib and ament_cmake, whose generators run Python3::Interpreter:
# it must be Debian's python, the one given as PYTHON_EXECUTABLE (DESIGN.md section 5).
if(PYTHON_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE "${PYTHON_EXECUTABLE}")
endif()
find_package(rosbag REQUIRED)
add_library(ncs_fit
  src/age_log_reader.cpp
  src/fit_report.cpp
  src/fit_tool.cpp
  src/markov_fit.cpp
  src/transition_statistics.cpp)
target_include_directories(ncs_fit PUBLIC include)
target_link_libraries(ncs_fit PUBLIC ncs_core Ceres::ceres)

add_executable(fit_delay_chain src/tools/fit_delay_chain_main.cpp src/tools/age_bag_reader.cpp)
target_include_directories(fit_delay_chain PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${rosbag_INCLUDE_DIRS})
target_link_libraries(fit_delay_chain ncs_fit ${rosbag_LIBRARIES})
add_dependencies(fit_delay_chain ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS ncs_fit fit_delay_chain
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_markov_fit test/test_markov_fit.cpp WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_markov_fit ncs_fit gtest_main)
endif()
