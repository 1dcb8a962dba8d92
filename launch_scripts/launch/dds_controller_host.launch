<!-- Two machines over Cyclone DDS (docs/multihost_dds.md), CONTROLLER HOST: the
     controller and the delay proxies of both channels, on this host's own master; rosbag records
     the proxies' ground truth (~events) and everybody's counters here. Start it first:
       export CYCLONEDDS_URI=file://<repo>/launch_scripts/cyclonedds/unicast.xml
       export NCS_DDS_INTERFACE=<this host's interface> NCS_DDS_SELF=<this host> NCS_DDS_PEER=<plant host>
       roslaunch ncs_launch dds_controller_host.launch bag:=/tmp/ncs_controller_host.bag
     Stop it (Ctrl-C) when the plant host's launch has ended. The age model compares arrival
     times with the plant's sample stamps: the two clocks must be synchronized (chrony/PTP). -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="variant" default="compensated"/>
  <arg name="dds_domain_id" default="0"/>
  <arg name="proxy_measurement_config" default="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
  <arg name="proxy_control_config" default="$(find ncs_compensation)/config/proxy_paper_age.yaml"/>
  <arg name="record" default="true"/>
  <arg name="bag" default="/tmp/ncs_controller_host.bag"/>
  <arg name="output" default="screen"/>

  <env name="CYCLONEDDS_URI" value="$(eval optenv('CYCLONEDDS_URI', 'file://' + find('ncs_launch') + '/cyclonedds/unicast.xml'))"/>
  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="variant" value="$(arg variant)"/>
    <arg name="transport" value="dds"/>
    <arg name="dds_domain_id" value="$(arg dds_domain_id)"/>
    <arg name="proxy_measurement_config" value="$(arg proxy_measurement_config)"/>
    <arg name="proxy_control_config" value="$(arg proxy_control_config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="plant_side" value="false"/>  <!-- plant and actuator run on the plant host -->
  </include>
  <node if="$(arg record)" pkg="rosbag" type="record" name="record" args="-a -O $(arg bag) --tcpnodelay"/>
</launch>
