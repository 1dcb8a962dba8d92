<!-- Benchmark loop (tests/bench/bench_loop.sh): one loop in namespace /bench, no run logger,
     the scenario at /scenario with T, the number of steps and the proxies set by the caller. -->
<launch>
  <arg name="scenario" default="$(find ncs_compensation)/config/paper_scenario.yaml"/>
  <arg name="sampling_period_s" default="0.001"/>
  <arg name="steps" default="1000"/>
  <arg name="tcp_nodelay" default="true"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="proxy_control_config" default="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
  <rosparam file="$(arg scenario)" command="load" ns="scenario"/>
  <param name="scenario/source_file" value="$(arg scenario)"/>
  <param name="scenario/sampling_period_s" value="$(arg sampling_period_s)" type="double"/>
  <param name="scenario/steps" value="$(arg steps)" type="int"/>
  <include file="$(find ncs_launch)/launch/loop.launch">
    <arg name="variant" value="bench"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="tcp_nodelay" value="$(arg tcp_nodelay)"/>
    <arg name="proxy_measurement_config" value="$(find ncs_compensation)/config/proxy_passthrough.yaml"/>
    <arg name="proxy_control_config" value="$(arg proxy_control_config)"/>
  </include>
</launch>
