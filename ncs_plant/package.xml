<?xml version="1.0"?>
<package format="3">
  <name>ncs_plant</name>
  <version>0.2.0</version>
  <description>Plant simulator with sensor timestamping for the ncs networked control loop.</description>
  <maintainer email="ncs@example.org">ncs developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>ncs_compensation</depend>
  <depend>eigen</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <test_depend>gtest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
