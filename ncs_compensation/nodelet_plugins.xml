<!-- The loop's nodes as nodelets (docs/ros_loop.md "Nodelets"); the plant's is ncs_plant's. -->
<library path="lib/libncs_nodelets">
  <class name="ncs_compensation/ActuatorNodelet" type="ncs::ActuatorNodelet" base_class_type="nodelet::Nodelet">
    <description>actuator_node as a nodelet (config/actuator.yaml)</description>
  </class>
  <class name="ncs_compensation/ControllerNodelet" type="ncs::ControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>controller_node as a nodelet (config/controller.yaml)</description>
  </class>
  <class name="ncs_compensation/DelayProxyNodelet" type="ncs::DelayProxyNodelet" base_class_type="nodelet::Nodelet">
    <description>delay_proxy_node as a nodelet (config/delay_proxy.yaml)</description>
  </class>
  <class name="ncs_compensation/RunLoggerNodelet" type="ncs::RunLoggerNodelet" base_class_type="nodelet::Nodelet">
    <description>run_logger_node as a nodelet (config/run_logger.yaml)</description>
  </class>
  <class name="ncs_compensation/SensorNodelet" type="ncs::SensorNodelet" base_class_type="nodelet::Nodelet">
    <description>sensor_node as a nodelet (config/sensor.yaml)</description>
  </class>
</library>
