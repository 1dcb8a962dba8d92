#include "ncs_compensation/ros/node/sensor_node.h"
#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(argc, argv, "sensor", [] {
    ncs::SensorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.spin();
  });
}
