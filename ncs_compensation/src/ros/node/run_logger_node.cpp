#include "ncs_compensation/ros/node/run_logger_node.h"

#include <std_msgs/String.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

namespace ncs {

RunLoggerOptions parseRunLoggerOptions(const YamlReader& r) {
  r.rejectUnknownKeys(
      {"variants", "loops", "output_dir", "timeout_s", "exit_when_done", "diagnostics"});
  RunLoggerOptions o;
  if (r.has("variants") && r.has("loops")) {
    throw ConfigError(r.where("loops"), "(given with variants)",
                      "give either loops or variants, not both");
  }
  if (r.has("variants")) {
    o.loops.clear();
    const YAML::Node list = r.node()["variants"];
    if (!list.IsSequence() || list.size() == 0) {
      throw ConfigError(r.where("variants"), "(not a list)",
                        "must list variants, e.g. [delay_free, compensated]");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = r.where("variants") + "[" + std::to_string(i) + "]";
      const Variant v = parseVariant(list[i].as<std::string>(), where);
      o.loops.push_back(makeLoopSpec("/" + toString(v), toString(v), where));
    }
  }
  if (r.has("loops")) {
    o.loops.clear();
    const YAML::Node list = r.node()["loops"];
    if (!list.IsSequence() || list.size() == 0) {
      throw ConfigError(r.where("loops"), "(not a list)",
                        "must list loops, e.g. [{namespace: lab/robot1, role: compensated}]");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const YamlReader item(list[i], r.where("loops") + "[" + std::to_string(i) + "]");
      if (!list[i].IsMap())
        throw ConfigError(item.location(), "(not a map)", "must be {namespace: NS, role: ROLE}");
      item.rejectUnknownKeys({"namespace", "role"});
      o.loops.push_back(makeLoopSpec(item.getString("namespace"), item.getString("role"),
                                     item.where("namespace")));
    }
  }
  checkLoops(o.loops, r.where("loops"));
  o.output_dir = r.getString("output_dir");
  o.timeout_s = r.getDouble("timeout_s", o.timeout_s);
  if (o.timeout_s < 0)
    throw ConfigError(r.where("timeout_s"), std::to_string(o.timeout_s),
                      "must be >= 0 s (0: no timeout)");
  o.exit_when_done = r.getBool("exit_when_done", o.exit_when_done);
  return o;
}

RunLoggerNode::RunLoggerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : LoopNodeBase(nh, private_nh, LoopNodeTraits{2, false, false}, DiagnosticSpec{},
                   parseDiagnosticThresholds(privateParams(private_nh))),
      options_(parseRunLoggerOptions(privateParams(private_nh))),
      recorder_(parseScenario(paramsAsYaml(nh, "scenario", true)), options_.loops) {
  done_pub_ = private_nh.advertise<std_msgs::String>("done", 1, true);
  for (size_t v = 0; v < options_.loops.size(); ++v) {
    const std::string ns = options_.loops[v].ns + "/";
    const ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    subscribers_.push_back(subscribeBounded<ncs_compensation::Measurement>(
        nh, ns + "plant/measurement", 1000,
        [this, v](const ncs_compensation::Measurement::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          recorder_.addMeasurement(v, *m);
        },
        nullptr, fast));
    subscribers_.push_back(subscribeBounded<ncs_compensation::AppliedControl>(
        nh, ns + "actuator/applied", 1000,
        [this, v](const ncs_compensation::AppliedControl::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          recorder_.addApplied(v, *m);
        },
        nullptr, fast));
    subscribers_.push_back(subscribeBounded<ncs_compensation::SetpointChange>(
        nh, ns + "controller/setpoint_used", 100,
        [this, v](const ncs_compensation::SetpointChange::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          recorder_.addSetpointChange(v, *m);
        },
        nullptr, ros::TransportHints()));
    for (const std::string& node : counterNodes()) {
      subscribers_.push_back(subscribeBounded<ncs_compensation::Counters>(
          nh, ns + node + "/counters", 10,
          [this, v, node](const ncs_compensation::Counters::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            recorder_.addCounters(v, node, *m);
          },
          nullptr, ros::TransportHints()));
    }
    for (const std::string& proxy : proxyNodes()) {
      subscribers_.push_back(subscribeBounded<ncs_compensation::ProxyEvent>(
          nh, ns + proxy + "/events", 10000,
          [this, v](const ncs_compensation::ProxyEvent::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            recorder_.addEvent(v, *m);
          },
          nullptr, ros::TransportHints()));
    }
    for (const std::string& node : receiptNodes()) {
      subscribers_.push_back(subscribeBounded<ncs_compensation::PacketReceipt>(
          nh, ns + node + "/receipts", 10000,
          [this, v](const ncs_compensation::PacketReceipt::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            recorder_.addReceipt(v, *m);
          },
          nullptr, ros::TransportHints()));
    }
  }
}

RunLoggerNode::~RunLoggerNode() {
  stop();
}

void RunLoggerNode::startThreads() {
  startThread([this] { waitAndWrite(); });
}

void RunLoggerNode::assess(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.add("output_dir", options_.output_dir);
  if (!written_) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   complete() ? "run complete, writing" : "logging");
  } else if (missing_ > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   "wrote the results with " + std::to_string(missing_) + " instants missing");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "results written");
  }
}

bool RunLoggerNode::complete() {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorder_.complete();
}

size_t RunLoggerNode::write() {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorder_.writeResults(options_.output_dir, "ROS loop (run_logger_node)");
}

void RunLoggerNode::waitAndWrite() {
  const ros::WallTime start = ros::WallTime::now();
  bool done = false;
  while (!stopping()) {
    done = complete();
    if (done) break;
    if (options_.timeout_s > 0 && (ros::WallTime::now() - start).toSec() > options_.timeout_s)
      break;
    ros::WallDuration(0.05).sleep();
  }
  // Counters are published once a second: wait for a fresh set after the run has ended.
  if (done) ros::WallDuration(1.2).sleep();
  const size_t missing = write();
  missing_ = missing;
  written_ = true;
  std_msgs::String msg;
  msg.data = options_.output_dir;
  done_pub_.publish(msg);
  if (missing > 0) {
    ROS_ERROR("%s: wrote %s with %zu logged instants missing (run incomplete)", name().c_str(),
              options_.output_dir.c_str(), missing);
  } else {
    ROS_INFO("%s: wrote %s", name().c_str(), options_.output_dir.c_str());
  }
  if (options_.exit_when_done) finish();  // else the node stays up until it is stopped
}

}  // namespace ncs
