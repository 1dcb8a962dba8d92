<?xml version="1.0"?>
<package format="3">
  <name>ncs_launch</name>
  <version>0.2.0</version>
  <description>Launch files, scenario overlays and the ncs entry script of the ncs project.</description>
  <maintainer email="ncs@example.org">ncs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>ncs_compensation</exec_depend>
  <exec_depend>ncs_plant</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <!-- rosbag record / play nodes in paper.launch, dds_*_host.launch, replay_bag.launch -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <!-- loop.launch composed:=true loads the loop's nodes into a nodelet manager -->
  <exec_depend>nodelet</exec_depend>
</package>
