// The loop's nodes of this package as nodelets (nodelet_plugins.xml); the plant's is in ncs_plant.
#include <pluginlib/class_list_macros.hpp>

#include "ncs_compensation/ros/loop_node/loop_nodelet.h"
#include "ncs_compensation/ros/node/actuator_node.h"
#include "ncs_compensation/ros/node/controller_node.h"
#include "ncs_compensation/ros/node/delay_proxy_node.h"
#include "ncs_compensation/ros/node/run_logger_node.h"
#include "ncs_compensation/ros/node/sensor_node.h"

namespace ncs {
using ActuatorNodelet = LoopNodelet<ActuatorNode>;
using ControllerNodelet = LoopNodelet<ControllerNode>;
using DelayProxyNodelet = LoopNodelet<DelayProxyNode>;
using RunLoggerNodelet = LoopNodelet<RunLoggerNode>;
using SensorNodelet = LoopNodelet<SensorNode>;
}  // namespace ncs

PLUGINLIB_EXPORT_CLASS(ncs::ActuatorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(ncs::ControllerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(ncs::DelayProxyNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(ncs::RunLoggerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(ncs::SensorNodelet, nodelet::Nodelet)
