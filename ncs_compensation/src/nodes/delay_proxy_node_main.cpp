#include "ncs_compensation/ros/node/delay_proxy_node.h"
#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(argc, argv, "delay_proxy", [] {
    ncs::DelayProxyNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.spin();
  });
}
