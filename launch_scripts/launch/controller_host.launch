<!-- Two-machine example, CONTROLLER HOST: the controller only. Point it at the plant host's master:
       export ROS_MASTER_URI=http://<plant-host>:11311 ROS_IP=<controller-host address>
       roslaunch ncs_launch controller_host.launch
     It reads the scenario the plant host loaded (/scenario on the shared master). -->
<launch>
  <arg name="variant" default="compensated"/>
  <group ns="$(arg variant)">
    <node pkg="ncs_compensation" type="controller_node" name="controller" output="screen" required="true">
      <remap from="measurement" to="controller/measurement"/>
      <remap from="control" to="controller/control"/>
    </node>
  </group>
</launch>
