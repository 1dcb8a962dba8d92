cmake_minimum_required(VERSION 3.16)
project(ncs_compensation)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# rosbag brings pluginlib, whose CMake runs ament's Python helpers through FindPython3: make that
# the interpreter catkin uses (Debian's), not whatever python3 is first on PATH.
if(PYTHON_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${PYTHON_EXECUTABLE})
endif()
find_package(catkin REQUIRED COMPONENTS roscpp message_generation std_msgs sensor_msgs rosbag roslib
             diagnostic_updater diagnostic_msgs nodelet pluginlib)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
find_package(CycloneDDS REQUIRED)

add_message_files(FILES Measurement.msg ControlPacket.msg AppliedControl.msg ProxyEvent.msg Counters.msg
                  PacketReceipt.msg DelayChainEstimate.msg SetpointChange.msg)
generate_messages(DEPENDENCIES std_msgs)

# One library per folder of src/ (docs/design.md "Source layout"); the ROS-free ones depend on
# Eigen, yaml-cpp, Ceres (fit) and CSDP (stability) only.
set(NCS_CORE_LIBRARIES ncs_common ncs_cli ncs_model ncs_estimation ncs_loop ncs_evaluation ncs_network
                       ncs_fit ncs_monitor ncs_stability)
set(NCS_ROS_LIBRARIES ncs_ros_runtime ncs_ros_loop_node ncs_ros_convert ncs_ros_transport ncs_ros_bag ncs_ros_node)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${NCS_CORE_LIBRARIES} ${NCS_ROS_LIBRARIES}
  CATKIN_DEPENDS roscpp rosbag message_runtime std_msgs sensor_msgs diagnostic_updater
                 diagnostic_msgs nodelet
  DEPENDS EIGEN3 YAML_CPP)

# Include directories of the ROS side: the package's headers, roscpp's, and the generated messages.
# Given per target (ncs_add_ros_library), never directory-wide, so that the core libraries cannot
# include a ROS header; catkin_lint sees only include_directories():
#catkin_lint: ignore unused_catkin_include_dirs
#catkin_lint: ignore unused_include_path
set(NCS_ROS_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS}
                         ${CATKIN_DEVEL_PREFIX}/include)

# ncs_add_library(NAME SOURCES...): a library of this package, built and installed alike.
function(ncs_add_library name)
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  install(TARGETS ${name}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()
# ncs_add_ros_library(NAME SOURCES...): the same, for a library that uses roscpp or the messages.
function(ncs_add_ros_library name)
  ncs_add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${NCS_ROS_INCLUDE_DIRS})
  target_link_libraries(${name} PUBLIC ${catkin_LIBRARIES})
  add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp)
endfunction()

foreach(dir common cli model estimation loop evaluation network fit monitor stability design
            ros/runtime ros/convert ros/transport ros/bag ros/loop_node ros/node ros/nodelet nodes
            tools)
  add_subdirectory(src/${dir})
endforeach()

install(DIRECTORY include/ncs_compensation/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY migration_rules/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/migration_rules)

if(CATKIN_ENABLE_TESTING)
  add_subdirectory(test)
endif()
