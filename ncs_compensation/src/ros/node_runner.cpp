#include "ncs_compensation/ros/node_runner.h"

#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <pthread.h>
#include <sched.h>

#include "ncs_compensation/cli_args.h"
#include "ncs_compensation/config_error.h"

namespace ncs {
namespace {

std::atomic<bool> g_stop{false};
int g_realtime_priority = 50;
std::atomic<bool> g_realtime_warned{false};

void onSignal(int) { g_stop = true; }

}  // namespace

bool stopRequested() { return g_stop || !ros::ok(); }

void waitForStop() {
  while (!stopRequested()) ros::WallDuration(0.02).sleep();
}

bool promoteToRealtime(const char* what) {
  if (g_realtime_priority == 0) return false;
  sched_param param{};
  param.sched_priority = g_realtime_priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    if (!g_realtime_warned.exchange(true)) {
      ROS_INFO("%s: no real-time priority for the %s thread (%s); running at normal priority",
               ros::this_node::getName().c_str(), what, std::strerror(error));
    }
    return false;
  }
  return true;
}

int runNode(int argc, char** argv, const std::string& name, const std::function<void()>& body) {
  // roscpp's own handler shuts the node down at once; ours lets the node publish its final
  // counters first, so that a stopped run still accounts for every packet.
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  int code = kExitOk;
  try {
    // One setting for every node of the loop (documented in README, "The ROS loop").
    if (ros::param::get("/ncs/realtime_priority", g_realtime_priority) &&
        (g_realtime_priority < 0 || g_realtime_priority > 99)) {
      throw ConfigError("param /ncs/realtime_priority", std::to_string(g_realtime_priority),
                        "must be 0 (off) or a SCHED_FIFO priority in 1..99");
    }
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
