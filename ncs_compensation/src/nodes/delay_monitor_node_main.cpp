#include "ncs_compensation/ros/node/delay_monitor_node.h"
#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(
      argc, argv, "delay_monitor",
      [] {
        ncs::DelayMonitorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
        node.spin();
      },
      ncs::Priority::kNormal);
}
