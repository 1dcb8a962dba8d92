#include "ncs_compensation/ros/node_runner.h"

#include <ros/ros.h>

#include <atomic>
#include <csignal>

#include "ncs_compensation/cli_args.h"
#include "ncs_compensation/config_error.h"

namespace ncs {
namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

}  // namespace

bool stopRequested() { return g_stop || !ros::ok(); }

void waitForStop() {
  while (!stopRequested()) ros::WallDuration(0.02).sleep();
}

int runNode(int argc, char** argv, const std::string& name, const std::function<void()>& body) {
  // roscpp's own handler shuts the node down at once; ours lets the node publish its final
  // counters first, so that a stopped run still accounts for every packet.
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  int code = kExitOk;
  try {
    body();
  } catch (const ConfigError& e) {
    ROS_FATAL("%s: invalid configuration: %s", ros::this_node::getName().c_str(), e.what());
    code = kExitConfig;
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    code = kExitFailure;
  }
  // Give the last messages (final counters) a moment on the wire before the sockets close.
  if (ros::isStarted()) ros::WallDuration(0.2).sleep();
  ros::shutdown();
  return code;
}

}  // namespace ncs
