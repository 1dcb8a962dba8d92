<?xml version="1.0"?>
<package format="3">
  <name>ncs_compensation</name>
  <version>0.2.0</version>
  <description>
    Random-delay compensation for networked state-feedback control: m-step prediction in the
    controller, a buffer of future control actions in the actuator, Markov delay models, the
    offline loop simulator, the delay-chain fit and the stability analysis.
  </description>
  <maintainer email="ncs@example.org">ncs developers</maintainer>
  <license>BSD-3-Clause</license>

  <!-- rosdep keys of rosdistro's base.yaml; libsdp-dev (CSDP) and cyclonedds-dev have no key
       there: they are the Debian package names (ncs setup installs them). -->
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosbag</depend>
  <depend>diagnostic_updater</depend>
  <build_depend>roslib</build_depend>  <!-- bag_to_results finds the package's config at run time -->
  <exec_depend>roslib</exec_depend>
  <depend>diagnostic_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libceres-dev</depend>
  <depend>libsdp-dev</depend>
  <depend>atlas</depend>  <!-- lapack, blas (CSDP links them): libatlas-base-dev -->
  <depend>cyclonedds-dev</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>gtest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <rosbag migration_rule_file="migration_rules/AppliedControl.bmr"/>
  </export>
</package>
