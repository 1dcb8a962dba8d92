<!-- The paper scenario with its three loops side by side, and a fourth beyond the paper, fed the
     same age sequence (the control proxies of /uncompensated, /compensated and /consistent run
     the same age model with the same seed):
       /delay_free     direct links, compensated actuator (ages 0)
       /uncompensated  age model on the control channel, actuator applies U(s|s)   (eq. 5)
       /compensated    age model on the control channel, actuator buffer U(k|s)    (eq. 9)
       /consistent     age model on the control channel, actuator corrects U(k|s) for the inputs
                       it really applied (mode consistent, docs/consistent.md)
     The run logger writes the results contract to $(arg output_dir) and ends the launch;
     rosbag records every topic to $(arg output_dir)/ncs.bag when record:=true. -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="output_dir" default="/tmp/ncs_evaluation"/>
  <arg name="record" default="true"/>
  <arg name="proxy_control_config" default="$(find ncs_compensation)/config/proxy_paper_age.yaml"/>
  <arg name="output" default="log"/>
  <arg name="logger_exit" default="true"/>
  <arg name="transport" default="ros"/>  <!-- the loops' channels: ros (TCPROS) | dds (Cyclone DDS) -->
  <!-- true: diagnostic_aggregator's aggregator_node with launch_scripts/config/diagnostics_aggregator.yaml
       (/diagnostics_agg, for rqt_robot_monitor; docs/ros_loop.md) -->
  <arg name="diagnostics_aggregator" default="false"/>
  <!-- true: each loop's nodes as nodelets in one manager per loop (loop.launch composed) -->
  <arg name="composed" default="false"/>
  <!-- DDS: the unicast Cyclone config shipped in launch_scripts/cyclonedds unless CYCLONEDDS_URI is set -->
  <env name="CYCLONEDDS_URI" value="$(eval optenv('CYCLONEDDS_URI', 'file://' + find('ncs_launch') + '/cyclonedds/unicast.xml'))"/>
  <!-- rosbag record looks for new topics once a second: give it time before the first sample. -->
  <arg name="start_delay_s" default="3.0" if="$(arg record)"/>
  <arg name="start_delay_s" default="1.0" unless="$(arg record)"/>  <!-- the logger ends the launch once it has written -->

  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <!-- The discrete results do not depend on T; a short period gives a sub-minute run. -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>

  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="variant" value="delay_free"/>
    <arg name="proxy" value="false"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="start_delay_s" value="$(arg start_delay_s)"/>
    <arg name="logged" value="true"/>
    <arg name="transport" value="$(arg transport)"/>
    <arg name="diagnostics_aggregator" value="false"/>
    <arg name="composed" value="$(arg composed)"/>
  </include>
  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="variant" value="uncompensated"/>
    <arg name="mode" value="uncompensated"/>
    <arg name="proxy_control_config" value="$(arg proxy_control_config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="start_delay_s" value="$(arg start_delay_s)"/>
    <arg name="logged" value="true"/>
    <arg name="transport" value="$(arg transport)"/>
    <arg name="diagnostics_aggregator" value="false"/>
    <arg name="composed" value="$(arg composed)"/>
  </include>
  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="variant" value="compensated"/>
    <arg name="proxy_control_config" value="$(arg proxy_control_config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="start_delay_s" value="$(arg start_delay_s)"/>
    <arg name="logged" value="true"/>
    <arg name="transport" value="$(arg transport)"/>
    <arg name="diagnostics_aggregator" value="false"/>
    <arg name="composed" value="$(arg composed)"/>
  </include>
  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="variant" value="consistent"/>
    <arg name="mode" value="consistent"/>
    <arg name="proxy_control_config" value="$(arg proxy_control_config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="start_delay_s" value="$(arg start_delay_s)"/>
    <arg name="logged" value="true"/>
    <arg name="transport" value="$(arg transport)"/>
    <arg name="diagnostics_aggregator" value="false"/>
    <arg name="composed" value="$(arg composed)"/>
  </include>

  <node pkg="ncs_compensation" type="run_logger_node" name="run_logger" output="screen" required="true">
    <rosparam file="$(find ncs_compensation)/config/run_logger.yaml" command="load"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="exit_when_done" value="$(arg logger_exit)"/>
  </node>

  <node if="$(arg diagnostics_aggregator)" pkg="diagnostic_aggregator" type="aggregator_node"
        name="diagnostic_aggregator">
    <rosparam file="$(find ncs_launch)/config/diagnostics_aggregator.yaml" command="load"/>
  </node>

  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-a -O $(arg output_dir)/ncs.bag --tcpnodelay"/>
</launch>
