/**
 * @file node_runner.h
 * @brief The common main of the ncs nodes: configuration errors become a clear fatal message and
 *        exit code 3, and SIGINT/SIGTERM let the node publish its final counters before shutdown.
 */
#pragma once

#include <functional>
#include <string>

namespace ncs {

/**
 * @brief ros::init (without roscpp's SIGINT handler); under /use_sim_time a wait until /clock gave
 *        a valid time (so nothing is stamped 0); then @p body. A ConfigError is reported with
 *        ROS_FATAL and on stderr, exit code kExitConfig (3); any other exception: kExitFailure (1).
 * Every node main is `return ncs::runNode(argc, argv, "name", [] { Node n(...); n.spin(); });`.
 */
int runNode(int argc, char** argv, const std::string& name, const std::function<void()>& body);

/// True once SIGINT or SIGTERM arrived or ROS is shutting down.
bool stopRequested();

/// Blocks until stopRequested(); the caller then publishes what it must and returns.
void waitForStop();

}  // namespace ncs
