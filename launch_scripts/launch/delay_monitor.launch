<!-- The delay monitor (docs/monitor.md) beside a running loop: it watches
     /$(arg variant)/actuator/applied and publishes /$(arg variant)/delay_monitor/estimate and
     /diagnostics. The scenario must be on the parameter server at /scenario (the loop's launch
     files load it), e.g.
       roslaunch ncs_launch single_loop.launch &
       roslaunch ncs_launch delay_monitor.launch variant:=compensated window_s:=60 -->
<launch>
  <arg name="use_sim_time" default="false"/>     <!-- true: the monitor runs on /clock (a replayed bag) -->
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="variant" default="compensated"/>     <!-- namespace of the loop to watch -->
  <arg name="config" default="$(find ncs_compensation)/config/delay_monitor.yaml"/>  <!-- parameter manual -->
  <arg name="window_s" default="600.0"/>          <!-- sliding window, seconds -->
  <arg name="test_period_s" default="10.0"/>      <!-- seconds between change tests -->
  <arg name="false_alarms_per_hour" default="0.1"/> <!-- target false-alarm rate -->
  <arg name="actuator_mode" default="compensated"/> <!-- the loop's actuator mode: compensated | consistent -->
  <arg name="output" default="screen"/>
  <node ns="$(arg variant)" pkg="ncs_compensation" type="delay_monitor_node" name="delay_monitor"
        output="$(arg output)">
    <rosparam file="$(arg config)" command="load"/>
    <param name="window_s" value="$(arg window_s)"/>
    <param name="test_period_s" value="$(arg test_period_s)"/>
    <param name="false_alarms_per_hour" value="$(arg false_alarms_per_hour)"/>
    <param name="actuator_mode" value="$(arg actuator_mode)"/>
  </node>
</launch>
