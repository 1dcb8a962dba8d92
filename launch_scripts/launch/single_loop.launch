<!-- One configurable loop with its run logger: pick the scenario, the actuator mode and a delay
     proxy configuration per channel (see ncs_compensation/config/delay_proxy.yaml), e.g.
       roslaunch ncs_launch single_loop.launch proxy_control_config:=/path/markov_loss.yaml
     Results go to $(arg output_dir) (the results contract, one variant). -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="variant" default="compensated"/>           <!-- namespace and results name -->
  <arg name="mode" default="compensated"/>              <!-- compensated | uncompensated -->
  <arg name="proxy_measurement_config" default="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
  <arg name="proxy_control_config" default="$(find ncs_compensation)/config/proxy_paper_age.yaml"/>
  <arg name="output_dir" default="/tmp/ncs_single_loop"/>
  <arg name="logger_exit" default="true"/>
  <arg name="output" default="log"/>

  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="variant" value="$(arg variant)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="proxy_measurement_config" value="$(arg proxy_measurement_config)"/>
    <arg name="proxy_control_config" value="$(arg proxy_control_config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="logged" value="true"/>
  </include>
  <node pkg="ncs_compensation" type="run_logger_node" name="run_logger" output="screen" required="true">
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="exit_when_done" value="$(arg logger_exit)"/>
    <rosparam param="variants" subst_value="true">[$(arg variant)]</rosparam>
  </node>
</launch>
