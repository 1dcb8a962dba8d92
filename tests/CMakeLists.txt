cmake_minimum_required(VERSION 3.16)
project(ncs_tests)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(catkin REQUIRED COMPONENTS ncs_compensation ncs_plant)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  # Runs the installed tools as a user would, checking files written and exit codes.
  catkin_add_gtest(test_simulate_tool integration/test_simulate_tool.cpp)
  target_include_directories(test_simulate_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_simulate_tool ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_simulate_tool simulate_scenario)
  target_compile_definitions(test_simulate_tool PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")

  # check_stability (README "Stability analysis").
  catkin_add_gtest(test_stability_tool integration/test_stability_tool.cpp)
  target_include_directories(test_stability_tool PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_stability_tool ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_stability_tool check_stability)
  target_compile_definitions(test_stability_tool PRIVATE
    NCS_BIN_DIR="${CATKIN_DEVEL_PREFIX}/lib/ncs_compensation"
    NCS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config")
endif()
