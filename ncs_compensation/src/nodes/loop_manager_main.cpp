// A nodelet manager with the node processes' real-time setup (runNode: SCHED_FIFO for the whole
// process, signals that let every nodelet publish its final counters): loop.launch composed:=true
// loads a host's loop nodelets into it (docs/ros_loop.md "Nodelets").
#include <nodelet/loader.h>
#include <ros/ros.h>

#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  return ncs::runNode(argc, argv, "loop_manager", [] {
    nodelet::Loader loader(
        true);  // the load_nodelet / unload_nodelet services, as `nodelet manager`
    ros::AsyncSpinner spinner(1);  // those services; the nodelets' queues have the loader's workers
    spinner.start();
    ncs::waitForStop();
    // The loader's destructor unloads every nodelet: each stops, joins and publishes its counters.
  });
}
