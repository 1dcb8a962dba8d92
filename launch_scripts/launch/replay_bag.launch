<!-- Plays a recorded run (ncs.bag) into the run logger, which writes the results contract again:
     the same files as the live run, byte for byte. Give the scenario and period the run used. -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="bag"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="output_dir"/>
  <!-- the loops in the bag (default: paper.launch's four; a bag of an older three-loop run needs
       variants:="[delay_free, uncompensated, compensated]") -->
  <arg name="variants" default="[delay_free, uncompensated, compensated, consistent]"/>
  <!-- Write what arrived after this long when the bag lacks instants (they are counted). -->
  <arg name="timeout_s" default="120"/>

  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <node pkg="ncs_compensation" type="run_logger_node" name="run_logger" output="screen" required="true">
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="timeout_s" value="$(arg timeout_s)" type="double"/>
    <rosparam param="variants" subst_value="true">$(arg variants)</rosparam>
  </node>
  <!-- Give the logger's subscriptions a moment before the first message is played. -->
  <!-- Under sim time the bag's own time drives /clock. -->
  <node pkg="rosbag" type="play" name="play" args="--delay=2 --quiet $(arg bag)" unless="$(arg use_sim_time)"/>
  <node pkg="rosbag" type="play" name="play" args="--delay=2 --quiet --clock $(arg bag)" if="$(arg use_sim_time)"/>
</launch>
