cmake_minimum_required(VERSION 3.16)
project(ncs_plant)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS roscpp ncs_compensation nodelet pluginlib)
find_package(Eigen3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ncs_plant_core
  CATKIN_DEPENDS roscpp ncs_compensation nodelet
  DEPENDS EIGEN3)

# ROS-free core (DESIGN.md §4): sampling clock, simulated plant and sensor.
add_library(ncs_plant_core src/plant_simulator.cpp)
target_include_directories(ncs_plant_core PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(ncs_plant_core PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen)

# The ROS node: a thin adapter over the core.
add_library(ncs_plant_ros src/plant_node.cpp)
target_link_libraries(ncs_plant_ros PUBLIC ncs_plant_core ${catkin_LIBRARIES})
add_executable(plant_node src/nodes/plant_node_main.cpp)
target_link_libraries(plant_node ncs_plant_ros)
# The same node as a nodelet (nodelet_plugins.xml).
add_library(ncs_plant_nodelet src/plant_nodelet.cpp)
target_link_libraries(ncs_plant_nodelet ncs_plant_ros)

install(TARGETS ncs_plant_core ncs_plant_ros ncs_plant_nodelet plant_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ncs_plant/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_plant_simulator test/test_plant_simulator.cpp)
  target_link_libraries(test_plant_simulator ncs_plant_core gtest_main)
endif()
