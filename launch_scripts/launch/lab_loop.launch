<!-- A lab loop around a plant that is not ours (docs/lab.md "Your own plant"): its state topic
     (sensor_msgs/JointState or std_msgs/Float64MultiArray) -> sensor_node (t_k, k, u_prev) ->
     [proxy_measurement] -> controller -> [proxy_control] -> actuator -> its command topic
     (std_msgs/Float64MultiArray). Inside namespace /$(arg variant):
       sensor -> plant/measurement -> proxy_measurement -> controller/measurement
       controller/control -> proxy_control -> actuator/control ; actuator/applied -> sensor
     The plant side (side:=plant) runs sensor, actuator and both proxies; the controller side
     (side:=controller) the controller; side:=both everything on one host. With record:=true
     (plant side) the run logger writes the results contract to output_dir. Example:
       roslaunch ncs_launch lab_loop.launch state_topic:=/joint_states command_topic:=/command -->
<launch>
  <arg name="use_sim_time" default="false"/>                 <!-- true: the nodes run on /clock (a replayed bag, a simulator) -->
  <param name="/use_sim_time" value="$(arg use_sim_time)" type="bool"/>
  <arg name="state_topic" default="/joint_states"/>          <!-- the plant's state -->
  <arg name="input_type" default="joint_state"/>             <!-- joint_state | float64_multi_array -->
  <arg name="state" default="[slider/position, hinge/position, slider/velocity, hinge/velocity]"/>  <!-- joint_state: x as joint/field, model order -->
  <arg name="indices" default="[0]"/>                        <!-- float64_multi_array: x as indices into data -->
  <arg name="max_input_age_s" default="0.02"/>               <!-- sensor: an older input is refused -->
  <arg name="command_topic" default="/command"/>             <!-- the plant's command input -->
  <arg name="output_type" default="float64_multi_array"/>    <!-- float64_multi_array | none -->
  <arg name="scenario" default="$(find ncs_compensation)/config/cartpole_scenario.yaml"/>
  <arg name="mode" default="compensated"/>                   <!-- compensated | uncompensated | consistent (U(k|s) corrected for the inputs really applied; docs/consistent.md) -->
  <arg name="variant" default="$(arg mode)"/>                <!-- namespace and results name: any ROS name, e.g. lab/arm1 -->
  <arg name="apply_on_arrival" default="false"/>             <!-- true: the delay-free reference -->
  <arg name="hold_timeout_s" default="0.5"/>                 <!-- actuator: the fallback after this long without a fresh packet; 0 = never -->
  <arg name="fallback" default="safe_command"/>              <!-- safe_command | hold_last | local_feedback (u = -K_fb x(k) on the plant host; docs/lab.md "When things fail") -->
  <arg name="safe_command" default=""/>                      <!-- a YAML list, one entry per input, e.g. "[0.0]"; empty = zeros -->
  <arg name="plant_silence_periods" default="5"/>            <!-- actuator: the plant's samples missing this many periods: safe command once, ticks stop -->
  <arg name="command_on_shutdown" default="safe_command"/>   <!-- safe_command | none: the last command when the actuator stops -->
  <arg name="u_min" default=""/>                             <!-- actuator limits, e.g. [-20], empty = none -->
  <arg name="u_max" default=""/>
  <arg name="proxy_measurement_config" default=""/>          <!-- delay proxy yaml; empty = passthrough -->
  <arg name="proxy_control_config" default=""/>              <!-- e.g. $(find ncs_compensation)/config/proxy_paper_age.yaml -->
  <arg name="transport" default="ros"/>                      <!-- ros (TCPROS) | dds (Cyclone DDS) -->
  <arg name="dds_domain_id" default="0"/>                    <!-- DDS domain of the channel, 0..230 -->
  <arg name="side" default="both"/>                          <!-- plant | controller | both -->
  <arg name="record" default="true"/>                        <!-- plant side: run logger -> output_dir -->
  <arg name="output_dir" default="/tmp/ncs_lab"/>
  <arg name="logger_timeout_s" default="60"/>                <!-- write what arrived after this long; 0 = wait for every instant -->
  <arg name="start_delay_s" default="1.0"/>                  <!-- sensor: wait before the first sample -->
  <arg name="output" default="log"/>

  <arg name="plant_side" value="$(eval side in ('plant', 'both'))"/>
  <arg name="controller_side" value="$(eval side in ('controller', 'both'))"/>
  <arg name="passthrough" value="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
  <arg name="pm_config" value="$(eval proxy_measurement_config if proxy_measurement_config else passthrough)"/>
  <arg name="pc_config" value="$(eval proxy_control_config if proxy_control_config else passthrough)"/>

  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>  <!-- a relative K: {file: ...} resolves beside it -->
  <group ns="$(arg variant)">
    <group if="$(arg plant_side)">
      <node pkg="ncs_compensation" type="sensor_node" name="sensor" output="$(arg output)" required="true">
        <rosparam file="$(find ncs_compensation)/config/sensor.yaml" command="load"/>
        <param name="input_type" value="$(arg input_type)"/>
        <rosparam param="state" subst_value="true" if="$(eval input_type == 'joint_state')">$(arg state)</rosparam>
        <rosparam param="indices" subst_value="true" unless="$(eval input_type == 'joint_state')">$(arg indices)</rosparam>
        <param name="max_input_age_s" value="$(arg max_input_age_s)" type="double"/>
        <param name="start_delay_s" value="$(arg start_delay_s)" type="double"/>
        <param name="transport" value="$(arg transport)"/>
        <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
        <remap from="state" to="$(arg state_topic)"/>
        <remap from="measurement" to="plant/measurement"/>
        <remap from="applied" to="actuator/applied"/>
      </node>
      <node pkg="ncs_compensation" type="actuator_node" name="actuator" output="$(arg output)">
        <rosparam file="$(find ncs_compensation)/config/actuator.yaml" command="load"/>
        <param name="transport" value="$(arg transport)"/>
        <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
        <param name="mode" value="$(arg mode)"/>
        <param name="output_type" value="$(arg output_type)"/>
        <param name="apply_on_arrival" value="$(arg apply_on_arrival)" type="bool"/>
        <param name="hold_timeout_s" value="$(arg hold_timeout_s)" type="double"/>
        <param name="fallback" value="$(arg fallback)"/>
        <rosparam param="safe_command" subst_value="true" if="$(eval safe_command != '')">$(arg safe_command)</rosparam>
        <param name="plant_silence_periods" value="$(arg plant_silence_periods)" type="double"/>
        <param name="command_on_shutdown" value="$(arg command_on_shutdown)"/>
        <rosparam param="u_min" subst_value="true" if="$(eval u_min != '')">$(arg u_min)</rosparam>
        <rosparam param="u_max" subst_value="true" if="$(eval u_max != '')">$(arg u_max)</rosparam>
        <remap from="control" to="actuator/control"/>
        <remap from="measurement" to="plant/measurement"/>
        <remap from="applied" to="actuator/applied"/>
        <remap from="command" to="$(arg command_topic)"/>
      </node>
      <node pkg="ncs_compensation" type="delay_proxy_node" name="proxy_measurement" output="$(arg output)">
        <rosparam file="$(arg pm_config)" command="load"/>
        <param name="transport" value="$(arg transport)"/>
        <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
        <param name="stream" value="measurement"/>
        <remap from="in" to="plant/measurement"/>
        <remap from="out" to="controller/measurement"/>
      </node>
      <node pkg="ncs_compensation" type="delay_proxy_node" name="proxy_control" output="$(arg output)">
        <rosparam file="$(arg pc_config)" command="load"/>
        <param name="transport" value="$(arg transport)"/>
        <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
        <param name="stream" value="control"/>
        <remap from="in" to="controller/control"/>
        <remap from="out" to="actuator/control"/>
      </node>
    </group>
    <node if="$(arg controller_side)" pkg="ncs_compensation" type="controller_node" name="controller"
          output="$(arg output)" respawn="false">
      <param name="transport" value="$(arg transport)"/>
      <param name="dds/domain_id" value="$(arg dds_domain_id)" type="int"/>
      <remap from="measurement" to="controller/measurement"/>
      <remap from="control" to="controller/control"/>
      <remap from="setpoint" to="controller/setpoint"/>  <!-- std_msgs/Float64MultiArray, docs/lab_model.md -->
    </node>
  </group>
  <arg name="logger_role" value="$(eval 'delay_free' if apply_on_arrival else mode)"/>
  <!-- required: the logger exits when it has written the results, and the launch ends with it -->
  <node if="$(eval record and plant_side)" pkg="ncs_compensation" type="run_logger_node" name="run_logger"
        output="screen" required="true">
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="exit_when_done" value="true"/>
    <param name="timeout_s" value="$(arg logger_timeout_s)" type="double"/>
    <!-- the loop at /$(arg variant), any ROS name, in the role its actuator runs -->
    <rosparam param="loops" subst_value="true">[{namespace: /$(arg variant), role: $(arg logger_role)}]</rosparam>
  </node>
</launch>
