<?xml version="1.0"?>
<package format="3">
  <name>ncs_tests</name>
  <version>0.1.0</version>
  <description>Integration and fault tests (tools, rostest) and benchmarks of the ncs project.</description>
  <maintainer email="ncs@example.org">ncs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>ncs_compensation</depend>
  <depend>ncs_plant</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
</package>
