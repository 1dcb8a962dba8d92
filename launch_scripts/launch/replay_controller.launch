<!-- A recorded run's measurements played into a fresh controller on the bag's clock; its new
     control packets are written to $(arg output), to compare with the recorded ones:
       replay_controller.py check - -recorded BAG - -replayed OUTPUT - -ns NS
     (docs/loops_and_replay.md). The player publishes /clock and plays only after the controller's
     subscription is connected, so no packet is lost at the start. Give the scenario and period the
     run used. -->
<launch>
  <arg name="bag"/>                                      <!-- the run's bag (ncs run: ncs.bag) -->
  <arg name="ns" default="compensated"/>                 <!-- the loop's namespace, any depth, e.g. lab/robot1 -->
  <arg name="output"/>                                   <!-- bag of the replayed control packets -->
  <!-- the controller's input inside the loop: controller/measurement behind a measurement proxy,
       plant/measurement for a loop without proxies (delay_free) -->
  <arg name="measurement_topic" default="controller/measurement"/>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.02"/>
  <arg name="rate" default="1.0"/>                       <!-- play at this many times the recorded pace -->
  <arg name="timeout_s" default="10"/>                   <!-- wall s to wait for the last packets -->
  <arg name="output_screen" default="log"/>
  <!-- Always true here: the controller runs on the bag's clock. The argument is taken like in
       every launch file; false is refused by the player. -->
  <arg name="use_sim_time" default="true"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>

  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <group ns="$(arg ns)">
    <node pkg="ncs_compensation" type="controller_node" name="controller" output="$(arg output_screen)">
      <remap from="measurement" to="$(arg measurement_topic)"/>
      <remap from="control" to="controller/control"/>
      <remap from="setpoint" to="controller/setpoint"/>  <!-- std_msgs/Float64MultiArray, docs/lab_model.md -->
    </node>
  </group>
  <node pkg="ncs_launch" type="replay_controller.py" name="replay_controller" output="screen" required="true">
    <param name="bag" value="$(arg bag)"/>
    <param name="ns" value="$(arg ns)"/>
    <param name="measurement_topic" value="$(arg measurement_topic)"/>
    <param name="output" value="$(arg output)"/>
    <param name="rate" value="$(arg rate)" type="double"/>
    <param name="timeout_s" value="$(arg timeout_s)" type="double"/>
  </node>
</launch>
