#include "ncs_compensation/ros/node/actuator_node.h"
#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(argc, argv, "actuator", [] {
    ncs::ActuatorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.spin();
  });
}
