<!-- Two-machine example, CONTROLLER HOST: the controller only. Point it at the plant host's master:
       export ROS_MASTER_URI=http://<plant-host>:11311 ROS_IP=<controller-host address>
       roslaunch ncs_launch controller_host.launch
     It reads the scenario the plant host loaded (/scenario on the shared master). -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="variant" default="compensated"/>
  <group ns="$(arg variant)">
    <node pkg="ncs_compensation" type="controller_node" name="controller" output="screen" required="true">
      <remap from="measurement" to="controller/measurement"/>
      <remap from="control" to="controller/control"/>
      <remap from="setpoint" to="controller/setpoint"/>  <!-- std_msgs/Float64MultiArray, docs/lab_model.md -->
    </node>
  </group>
</launch>
