#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_plant/plant_node.h"

int main(int argc, char** argv) {
  return ncs::runNode(argc, argv, "plant", [] {
    ncs::PlantNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.spin();
  });
}
