#include "ncs_compensation/ros/node/controller_node.h"
#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(argc, argv, "controller", [] {
    ncs::ControllerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.spin();
  });
}
