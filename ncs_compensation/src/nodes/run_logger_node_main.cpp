#include "ncs_compensation/ros/node/run_logger_node.h"
#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(
      argc, argv, "run_logger",
      [] {
        ncs::RunLoggerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
        node.spin();
      },
      ncs::Priority::kNormal);
}
