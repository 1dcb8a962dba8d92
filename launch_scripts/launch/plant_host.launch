<!-- Two-machine example, PLANT HOST: plant + sensor, actuator, and the delay proxies (they
     emulate the network; on the plant host they share the plant's clock, which the age model
     compares with the packets' sample stamps). Run the master here:
       export ROS_MASTER_URI=http://<plant-host>:11311 ROS_IP=<plant-host address>
       roslaunch ncs_launch plant_host.launch
     then controller_host.launch on the other machine with the same ROS_MASTER_URI. The loop
     crosses the network twice: plant/measurement -> controller and controller/control -> here. -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="variant" default="compensated"/>
  <arg name="mode" default="compensated"/>
  <arg name="proxy_measurement_config" default="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
  <arg name="proxy_control_config" default="$(find ncs_compensation)/config/proxy_paper_age.yaml"/>
  <arg name="output_dir" default="/tmp/ncs_plant_host"/>

  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <group ns="$(arg variant)">
    <node pkg="ncs_plant" type="plant_node" name="plant" output="screen">
      <rosparam file="$(find ncs_plant)/config/plant.yaml" command="load"/>
      <!-- proxy_measurement and the actuator; the remote controller subscribes behind the proxy. -->
      <param name="expected_subscribers" value="2"/>
      <param name="start_delay_s" value="3.0"/>
      <remap from="measurement" to="plant/measurement"/>
      <remap from="applied" to="actuator/applied"/>
    </node>
    <node pkg="ncs_compensation" type="actuator_node" name="actuator" output="screen">
      <rosparam file="$(find ncs_compensation)/config/actuator.yaml" command="load"/>
      <param name="mode" value="$(arg mode)"/>
      <remap from="control" to="actuator/control"/>
      <remap from="measurement" to="plant/measurement"/>
      <remap from="applied" to="actuator/applied"/>
    </node>
    <node pkg="ncs_compensation" type="delay_proxy_node" name="proxy_measurement" output="screen">
      <rosparam file="$(arg proxy_measurement_config)" command="load"/>
      <param name="stream" value="measurement"/>
      <remap from="in" to="plant/measurement"/>
      <remap from="out" to="controller/measurement"/>
    </node>
    <node pkg="ncs_compensation" type="delay_proxy_node" name="proxy_control" output="screen">
      <rosparam file="$(arg proxy_control_config)" command="load"/>
      <param name="stream" value="control"/>
      <remap from="in" to="controller/control"/>
      <remap from="out" to="actuator/control"/>
    </node>
  </group>
  <node pkg="ncs_compensation" type="run_logger_node" name="run_logger" output="screen">
    <param name="output_dir" value="$(arg output_dir)"/>
    <rosparam param="variants" subst_value="true">[$(arg variant)]</rosparam>
  </node>
</launch>
