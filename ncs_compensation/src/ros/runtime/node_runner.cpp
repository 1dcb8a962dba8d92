#include "ncs_compensation/ros/runtime/node_runner.h"

#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>

#include <pthread.h>
#include <sched.h>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/common/config_error.h"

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

void onSignal(int) {
  g_stop = true;
}

// `rosnode kill` (and the master, when another node takes this name) calls the node's XML-RPC
// `shutdown`, whose roscpp handler shuts ROS down at once: the node could publish nothing after
// it (the actuator's shutdown command, the final counters). Answered here like SIGTERM: the node
// stops through its own stop path, then runNode shuts ROS down.
void routeShutdownRequests() {
  ros::XMLRPCManager::instance()->unbind("shutdown");
  ros::XMLRPCManager::instance()->bind(
      "shutdown", [](XmlRpc::XmlRpcValue& params, XmlRpc::XmlRpcValue& result) {
        if (params.getType() == XmlRpc::XmlRpcValue::TypeArray && params.size() > 1) {
          const std::string reason = params[1];
          ROS_WARN("%s: shutdown requested (%s): stopping", ros::this_node::getName().c_str(),
                   reason.c_str());
          g_stop = true;
        }
        result = ros::xmlrpc::responseInt(1, "", 0);
      });
}

// roscpp's own threads (the network poll thread that reads every loop message, XML-RPC, the
// publication queues) carry the loop's traffic; time-shared, they wait behind any other work on
// the machine: under load 6 the loop's p99 latency was 5.4 ms and 9 % of the 1 kHz steps missed,
// with every thread at SCHED_FIFO 0.69 ms and none (docs/benchmarks.md). So the whole process
// runs at SCHED_FIFO ten levels below the loop threads, which promoteToRealtime() lifts above it.
// Set before ros::start() so that every thread roscpp creates inherits it.
void promoteProcess() {
  const int priority = realtimePriority();
  if (priority == 0) return;
  sched_param param{};
  param.sched_priority = std::max(1, priority - 10);
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    g_realtime_warned = true;
    g_realtime_note = std::string("no real-time priority for this node's threads (") +
                      std::strerror(errno) + "); running at normal priority";
    return;
  }
  // Cyclone's receive and delivery threads carry the channel's samples over DDS: at the loop
  // threads' priority, not below them (launch_scripts/cyclonedds/unicast.xml reads these when the
  // first participant is made). A class or priority the user set is kept, and then the other
  // is not invented (Cyclone refuses a priority with the default class).
  if (!std::getenv("NCS_DDS_THREAD_CLASS") && !std::getenv("NCS_DDS_THREAD_PRIORITY")) {
    setenv("NCS_DDS_THREAD_CLASS", "realtime", 1);
    setenv("NCS_DDS_THREAD_PRIORITY", std::to_string(priority).c_str(), 1);
  }
}

// Debian's log4cxx rosconsole backend prints nothing without a config file: a refusal must reach
// the person who started the node, so it also goes to stderr.
void reportFatal(const std::string& text) {
  ROS_FATAL("%s", text.c_str());
  std::fprintf(stderr, "[FATAL] %s\n", text.c_str());
}

// With /use_sim_time and no /clock yet, ros::Time::now() is 0: wait, so that nothing the node
// publishes is stamped 0 and no grid is anchored at t0 = 0.
void waitForValidTime() {
  ros::start();  // subscribes /clock; started explicitly, so no NodeHandle lifetime ends the node
  routeShutdownRequests();
  if (!ros::Time::isSimTime()) return;
  bool said = false;
  while (!ros::Time::isValid() && !stopRequested()) {
    if (!said)
      ROS_INFO("%s: /use_sim_time is set, waiting for /clock", ros::this_node::getName().c_str());
    said = true;
    ros::Time::waitForValid(ros::WallDuration(0.1));
  }
}

}  // namespace

bool stopRequested() {
  return g_stop || !ros::ok();
}

void waitForStop() {
  // A signal handler can only set a flag: it is looked at every kStopPollS (a wake-up of the
  // main thread; at 20 ms polls five node processes per loop cost 2.5 a 100 Hz sample).
  while (!stopRequested()) ros::WallDuration(kStopPollS).sleep();
}

bool promoteToRealtime(const char* what) {
  // Named for ps -L and top -H: in a nodelet manager hundreds of threads are otherwise one name.
  // The kernel keeps 15 characters; a longer name is cut, not refused.
  char name[16];
  std::snprintf(name, sizeof name, "%s", what);
  pthread_setname_np(pthread_self(), name);
  const int priority = realtimePriority();
  if (priority == 0) return false;
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    if (!g_realtime_warned.exchange(true)) {
      g_realtime_note = std::string("no real-time priority for the ") + what + " thread (" +
                        std::strerror(error) + "); running at normal priority";
      if (ros::isInitialized())
        ROS_INFO("%s: %s", ros::this_node::getName().c_str(), g_realtime_note.c_str());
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
    // The run logger only writes files: it must not take CPU from the loop.
    if (priority == Priority::kNormal) setenv("NCS_REALTIME_PRIORITY", "0", 1);
    promoteProcess();  // before ros::start() creates roscpp's threads
    waitForValidTime();
    if (!g_realtime_note.empty())
      ROS_INFO("%s: %s", ros::this_node::getName().c_str(), g_realtime_note.c_str());
    if (!stopRequested()) body();
  } catch (const ConfigError& e) {
    reportFatal(ros::this_node::getName() + ": invalid configuration: " + e.what());
    code = kExitConfig;
  } catch (const IoError& e) {
    reportFatal(ros::this_node::getName() + ": " + e.what());
    code = kExitIo;
  } catch (const std::exception& e) {
    reportFatal(ros::this_node::getName() + ": internal error (please report): " + e.what());
    code = kExitInternal;
  }
  // Give the last messages (final counters) a moment on the wire before the sockets close.
  if (ros::isStarted()) ros::WallDuration(0.2).sleep();
  ros::shutdown();
  return code;
}

}  // namespace ncs
