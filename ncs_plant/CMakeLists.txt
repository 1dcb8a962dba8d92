cmake_minimum_required(VERSION 3.16)
project(ncs_plant)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS roscpp std_msgs sensor_msgs ncs_compensation nodelet
             pluginlib)
find_package(Eigen3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ncs_plant_core
  CATKIN_DEPENDS roscpp std_msgs sensor_msgs ncs_compensation nodelet
  DEPENDS EIGEN3)

include_directories(include ${catkin_INCLUDE_DIRS})

# ROS-free core (docs/design.md §6): sampling clock, simulated plant and sensor.
add_library(ncs_plant_core src/plant_simulator.cpp src/cartpole.cpp)
target_link_libraries(ncs_plant_core PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen)

# The ROS node: a thin adapter over the core.
add_library(ncs_plant_ros src/plant_node.cpp)
target_link_libraries(ncs_plant_ros PUBLIC ncs_plant_core ${catkin_LIBRARIES})
add_executable(plant_node src/nodes/plant_node_main.cpp)
target_link_libraries(plant_node ncs_plant_ros)
# The same node as a nodelet (nodelet_plugins.xml).
add_library(ncs_plant_nodelet src/plant_nodelet.cpp)
target_link_libraries(ncs_plant_nodelet ncs_plant_ros)

# The example lab plant (docs/lab.md): a plain ROS node, sensor_msgs/std_msgs only.
add_executable(cartpole_node src/cartpole_node.cpp)
target_link_libraries(cartpole_node ncs_plant_core ${catkin_LIBRARIES})

install(TARGETS ncs_plant_core ncs_plant_ros ncs_plant_nodelet plant_node cartpole_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ncs_plant/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_plant_simulator test/test_plant_simulator.cpp)
  target_link_libraries(test_plant_simulator ncs_plant_core gtest_main)
  catkin_add_gtest(test_cartpole test/test_cartpole.cpp)
  target_link_libraries(test_cartpole ncs_plant_core gtest_main)
  target_compile_definitions(test_cartpole PRIVATE
    NCS_CARTPOLE_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/../ncs_compensation/config/cartpole_scenario.yaml")
endif()
