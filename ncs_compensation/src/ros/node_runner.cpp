#include "ncs_compensation/ros/node_runner.h"

#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <pthread.h>
#include <sched.h>

#include "ncs_compensation/cli_args.h"
#include "ncs_compensation/config_error.h"

namespace ncs {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_realtime_warned{false};
std::string g_realtime_note;  // said once ROS logging works

int realtimePriority() {
  const char* text = std::getenv("NCS_REALTIME_PRIORITY");
  if (!text) return 50;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*text == '\0' || *end != '\0' || value < 0 || value > 99) {
    throw ConfigError("environment NCS_REALTIME_PRIORITY", std::string("'") + text + "'",
                      "must be 0 (off) or a SCHED_FIFO priority in 1..99");
  }
  return static_cast<int>(value);
}

void onSignal(int) { g_stop = true; }

}  // namespace

bool stopRequested() { return g_stop || !ros::ok(); }

void waitForStop() {
  while (!stopRequested()) ros::WallDuration(0.02).sleep();
}

bool promoteToRealtime(const char* what) {
  const int priority = realtimePriority();
  if (priority == 0) return false;
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    if (!g_realtime_warned.exchange(true)) {
      g_realtime_note = std::string("no real-time priority for the ") + what + " thread (" +
                        std::strerror(error) + "); running at normal priority";
      if (ros::isInitialized()) ROS_INFO("%s: %s", ros::this_node::getName().c_str(), g_realtime_note.c_str());
    }
    return false;
  }
  return true;
}

int runNode(int argc, char** argv, const std::string& name, const std::function<void()>& body,
            Priority priority) {
  // roscpp's own handler shuts the node down at once; ours lets the node publish its final
  // counters first, so that a stopped run still accounts for every packet.
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  int code = kExitOk;
  try {
    // Before the first NodeHandle starts roscpp's threads, so that they inherit the priority.
    if (priority == Priority::kRealtime) promoteToRealtime("main");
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
