// plant_node as a nodelet (nodelet_plugins.xml; docs/ros_loop.md "Nodelets").
#include <pluginlib/class_list_macros.hpp>

#include "ncs_compensation/ros/loop_node/loop_nodelet.h"
#include "ncs_plant/plant_node.h"

namespace ncs {
using PlantNodelet = LoopNodelet<PlantNode>;
}  // namespace ncs

PLUGINLIB_EXPORT_CLASS(ncs::PlantNodelet, nodelet::Nodelet)
