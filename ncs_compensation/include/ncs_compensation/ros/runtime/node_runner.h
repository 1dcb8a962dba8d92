/**
 * @file node_runner.h
 * @brief The common main of the ncs nodes: configuration errors become a clear fatal message and
 *        exit code 3, and SIGINT/SIGTERM let the node publish its final counters before shutdown.
 */
#pragma once

#include <functional>
#include <string>

namespace ncs {

/// Whether a node's time-critical threads may run with real-time priority (promoteToRealtime()).
enum class Priority { kRealtime, kNormal };

/**
 * @brief ros::init (without roscpp's SIGINT handler); under /use_sim_time a wait until /clock gave
 *        a valid time (so nothing is stamped 0); then @p body. A ConfigError is reported with
 *        ROS_FATAL and on stderr, exit code kExitConfig (3); an IoError kExitIo (4); any other
 *        exception kExitInternal (5), "internal error (please report)" (common/exit_codes.h).
 *        With Priority::kRealtime the whole process (every roscpp thread) runs at SCHED_FIFO
 *        NCS_REALTIME_PRIORITY − 10 (at least 1), below the threads promoteToRealtime() lifts;
 *        with Priority::kNormal neither happens in this process.
 * Every node main is `return ncs::runNode(argc, argv, "name", [] { Node n(...); n.spin(); });`.
 */
int runNode(int argc, char** argv, const std::string& name, const std::function<void()>& body,
            Priority priority = Priority::kRealtime);

/// True once SIGINT or SIGTERM arrived or ROS is shutting down.
bool stopRequested();

/// Wall seconds between looks at stopRequested() while a node's main thread waits for a stop.
constexpr double kStopPollS = 0.1;

/// Blocks until stopRequested() (seen within kStopPollS); the caller then publishes what it must
/// and returns.
void waitForStop();

/**
 * @brief Gives the calling thread SCHED_FIFO priority NCS_REALTIME_PRIORITY (environment, default
 *        50; 0 turns it off) so that a loaded machine does not delay plant steps, actuator ticks,
 *        proxy releases and the loop's callbacks. Without the privilege (not root, no
 *        RLIMIT_RTPRIO) it says so once and the thread keeps its normal priority. The thread is
 *        named @p what (its first 15 characters, as `ps -L` and `top -H` show it).
 * @return true when the thread now runs with real-time priority
 * @throws ConfigError when NCS_REALTIME_PRIORITY is not an integer in 0..99
 */
bool promoteToRealtime(const char* what);

}  // namespace ncs
