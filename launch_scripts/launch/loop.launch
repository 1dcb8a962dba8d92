<!-- One closed loop in namespace $(arg ns) (default $(arg variant)): plant + sensor, controller,
     actuator, and a delay proxy on each channel. The scenario must be loaded at /scenario (or /<variant>/scenario)
     by the including launch file. Topics inside the namespace:
       plant/measurement -> [proxy_measurement] -> controller/measurement
       controller/control -> [proxy_control] -> actuator/control ; actuator/applied -> plant
       controller/setpoint (set-point topic) ; controller/setpoint_used (what the controller used) -->
<launch>
  <!-- true: every node runs on ROS time from /clock (rosbag play publishing its clock, or sim_clock);
       the loop's nodes wait for the first /clock message before they start. -->
  <arg name="use_sim_time" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="variant" default="compensated"/>            <!-- delay_free | uncompensated | compensated | consistent -->
  <!-- the loop's namespace (relative to the including group; any depth, e.g. lab/robot1) -->
  <arg name="ns" default="$(arg variant)"/>
  <arg name="mode" default="compensated"/>               <!-- actuator mode: compensated | uncompensated | consistent (config/actuator.yaml) -->
  <arg name="proxy" default="true"/>                     <!-- false: direct links (delay-free) -->
  <arg name="proxy_measurement_config" default="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
  <arg name="proxy_control_config" default="$(find ncs_compensation)/config/proxy_paper_age.yaml"/>
  <arg name="output" default="log"/>
  <arg name="start_delay_s" default="1.0"/>                <!-- plant: wait before the first sample -->
  <!-- true: a run logger in a process of its own subscribes to plant/measurement; the plant waits
       for it as well, so that a slow start (a loaded or sanitized host) does not lose the first
       instants from the results -->
  <arg name="logged" default="false"/>
  <arg name="transport" default="ros"/>                    <!-- channel: ros (TCPROS) | dds (Cyclone DDS) -->
  <arg name="dds_domain_id" default="0"/>                  <!-- DDS domain of the channel, 0..230 -->
  <arg name="plant_side" default="true"/>                  <!-- false: no plant, no actuator (they run on another host) -->

  <arg name="tcp_nodelay" default="true"/>                 <!-- false only for the benchmark -->
  <!-- true: diagnostic_aggregator's aggregator_node with launch_scripts/config/diagnostics_aggregator.yaml
       (one per ROS graph: paper.launch starts it once for its four loops) -->
  <arg name="diagnostics_aggregator" default="false"/>
  <!-- true: this host's loop nodes as nodelets in one manager (loop_manager: the node processes'
       real-time setup), with intra-process zero-copy publishing; docs/ros_loop.md "Nodelets" -->
  <arg name="composed" default="false"/>
  <!-- composed: the manager the nodelets load into (a name relative to the loop's namespace, or
       absolute) and whether this file starts it (as `loop_manager` in the namespace); false
       with e.g. manager:=/loop_manager shares one manager among many loops on a host -->
  <arg name="manager" default="loop_manager"/>
  <arg name="start_manager" default="true"/>
  <!-- each node below: its binary, or `nodelet load <plugin> $(arg manager)` when composed -->
  <node if="$(arg diagnostics_aggregator)" pkg="diagnostic_aggregator" type="aggregator_node"
        name="diagnostic_aggregator">
    <rosparam file="$(find ncs_launch)/config/diagnostics_aggregator.yaml" command="load"/>
  </node>

  <group ns="$(arg ns)">
    <param name="tcp_nodelay" value="$(arg tcp_nodelay)" type="bool"/>
    <node if="$(eval composed and start_manager)" pkg="ncs_compensation" type="loop_manager"
          name="loop_manager" output="$(arg output)"/>
    <node if="$(arg plant_side)" pkg="$(eval 'nodelet' if composed else 'ncs_plant')"
          type="$(eval 'nodelet' if composed else 'plant_node')"
          args="$(eval 'load ncs_plant/PlantNodelet ' + manager + ' --no-bond' if composed else '')"
          name="plant" output="$(arg output)">
      <rosparam file="$(find ncs_plant)/config/plant.yaml" command="load"/>
      <param name="transport" value="$(arg transport)"/>
      <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
      <param name="start_delay_s" value="$(arg start_delay_s)" type="double"/>
      <!-- the actuator and the measurement proxy (or the controller), which in one manager count
           once (one link per process), and the run logger when logged; the plant also waits for
           the actuator's `applied`, and start_delay_s for the rest -->
      <param name="expected_subscribers" value="$(eval (1 if composed else 2) + (1 if logged else 0))"/>
      <remap from="measurement" to="plant/measurement"/>
      <remap from="applied" to="actuator/applied"/>
    </node>

    <node pkg="$(eval 'nodelet' if composed else 'ncs_compensation')"
          type="$(eval 'nodelet' if composed else 'controller_node')"
          args="$(eval 'load ncs_compensation/ControllerNodelet ' + manager + ' --no-bond' if composed else '')"
          name="controller" output="$(arg output)">
      <param name="transport" value="$(arg transport)"/>
      <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
      <remap from="measurement" to="controller/measurement" if="$(arg proxy)"/>
      <remap from="measurement" to="plant/measurement" unless="$(arg proxy)"/>
      <remap from="control" to="controller/control"/>
      <remap from="setpoint" to="controller/setpoint"/>  <!-- std_msgs/Float64MultiArray, docs/lab_model.md -->
    </node>

    <node if="$(arg plant_side)" pkg="$(eval 'nodelet' if composed else 'ncs_compensation')"
          type="$(eval 'nodelet' if composed else 'actuator_node')"
          args="$(eval 'load ncs_compensation/ActuatorNodelet ' + manager + ' --no-bond' if composed else '')"
          name="actuator" output="$(arg output)">
      <rosparam file="$(find ncs_compensation)/config/actuator.yaml" command="load"/>
      <param name="transport" value="$(arg transport)"/>
      <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
      <param name="mode" value="$(arg mode)"/>
      <remap from="control" to="actuator/control" if="$(arg proxy)"/>
      <remap from="control" to="controller/control" unless="$(arg proxy)"/>
      <remap from="measurement" to="plant/measurement"/>
      <remap from="applied" to="actuator/applied"/>
    </node>

    <group if="$(arg proxy)">
      <node pkg="$(eval 'nodelet' if composed else 'ncs_compensation')"
            type="$(eval 'nodelet' if composed else 'delay_proxy_node')"
            args="$(eval 'load ncs_compensation/DelayProxyNodelet ' + manager + ' --no-bond' if composed else '')"
            name="proxy_measurement" output="$(arg output)">
        <rosparam file="$(arg proxy_measurement_config)" command="load"/>
        <param name="transport" value="$(arg transport)"/>
        <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
        <param name="stream" value="measurement"/>
        <remap from="in" to="plant/measurement"/>
        <remap from="out" to="controller/measurement"/>
      </node>
      <node pkg="$(eval 'nodelet' if composed else 'ncs_compensation')"
            type="$(eval 'nodelet' if composed else 'delay_proxy_node')"
            args="$(eval 'load ncs_compensation/DelayProxyNodelet ' + manager + ' --no-bond' if composed else '')"
            name="proxy_control" output="$(arg output)">
        <rosparam file="$(arg proxy_control_config)" command="load"/>
        <param name="transport" value="$(arg transport)"/>
        <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
        <param name="stream" value="control"/>
        <remap from="in" to="controller/control"/>
        <remap from="out" to="actuator/control"/>
      </node>
    </group>
  </group>
</launch>
