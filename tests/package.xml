<?xml version="1.0"?>
<package format="3">
  <name>ncs_tests</name>
  <version>0.2.0</version>
  <description>Integration and fault tests (tools, rostest) and benchmarks of the ncs project.</description>
  <maintainer email="ncs@example.org">ncs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>ncs_compensation</depend>
  <depend>ncs_plant</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>rosbag</depend>
  <depend>diagnostic_msgs</depend>
  <build_depend>benchmark</build_depend>
  <exec_depend>ncs_launch</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>clang</test_depend>
  <test_depend>python3-catkin-lint</test_depend>
  <test_depend>roslaunch</test_depend>
</package>
