<!-- Two machines over Cyclone DDS (docs/multihost_dds.md), PLANT HOST: plant + sensor,
     actuator, run logger and rosbag, on this host's own master. The channel to the controller host
     is DDS (unicast, no multicast, no shared master):
       export CYCLONEDDS_URI=file://<repo>/launch_scripts/cyclonedds/unicast.xml
       export NCS_DDS_INTERFACE=<this host's interface> NCS_DDS_SELF=<this host> NCS_DDS_PEER=<controller host>
       roslaunch ncs_launch dds_plant_host.launch output_dir:=/tmp/ncs_plant_host
     and dds_controller_host.launch on the other machine. The logger ends this launch once it has
     written the results contract (trajectory, ages: replay_check works on them). -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="variant" default="compensated"/>
  <arg name="mode" default="compensated"/>
  <arg name="dds_domain_id" default="0"/>
  <arg name="output_dir" default="/tmp/ncs_plant_host"/>
  <arg name="record" default="true"/>
  <arg name="start_delay_s" default="3.0"/>  <!-- lets DDS discovery match the remote readers first -->
  <arg name="output" default="screen"/>

  <env name="CYCLONEDDS_URI" value="$(eval optenv('CYCLONEDDS_URI', 'file://' + find('ncs_launch') + '/cyclonedds/unicast.xml'))"/>
  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <group ns="$(arg variant)">
    <node pkg="ncs_plant" type="plant_node" name="plant" output="$(arg output)">
      <rosparam file="$(find ncs_plant)/config/plant.yaml" command="load"/>
      <param name="transport" value="dds"/>
      <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
      <!-- the actuator, the run logger, rosbag when recording, and the remote proxy_measurement (DDS) -->
      <param name="expected_subscribers" value="4" if="$(arg record)"/>
      <param name="expected_subscribers" value="3" unless="$(arg record)"/>
      <param name="start_delay_s" value="$(arg start_delay_s)" type="double"/>
      <remap from="measurement" to="plant/measurement"/>
      <remap from="applied" to="actuator/applied"/>
    </node>
    <node pkg="ncs_compensation" type="actuator_node" name="actuator" output="$(arg output)">
      <rosparam file="$(find ncs_compensation)/config/actuator.yaml" command="load"/>
      <param name="transport" value="dds"/>
      <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
      <param name="mode" value="$(arg mode)"/>
      <remap from="control" to="actuator/control"/>
      <remap from="measurement" to="plant/measurement"/>
      <remap from="applied" to="actuator/applied"/>
    </node>
  </group>
  <node pkg="ncs_compensation" type="run_logger_node" name="run_logger" output="$(arg output)" required="true">
    <param name="output_dir" value="$(arg output_dir)"/>
    <rosparam param="variants" subst_value="true">[$(arg variant)]</rosparam>
  </node>
  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-a -O $(arg output_dir)/plant_host.bag --tcpnodelay"/>
</launch>
