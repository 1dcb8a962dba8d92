#include "ncs_compensation/ros/run_logger_node.h"

#include <std_msgs/String.h>

#include <fstream>

#include "ncs_compensation/config_error.h"
#include "ncs_compensation/matrix_format.h"
#include "ncs_compensation/metrics.h"
#include "ncs_compensation/replay.h"
#include "ncs_compensation/results_writer.h"
#include "ncs_compensation/ros/msg_conversions.h"
#include "ncs_compensation/ros/node_runner.h"
#include "ncs_compensation/ros/param_yaml.h"

namespace ncs {
namespace {

const char* kCounterNodes[] = {"plant", "controller", "actuator", "proxy_measurement", "proxy_control"};
const char* kProxies[] = {"proxy_measurement", "proxy_control"};

std::string stampString(const ros::Time& t) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%u.%09u", t.sec, t.nsec);
  return buffer;
}

}  // namespace

RunLoggerOptions parseRunLoggerOptions(const YamlReader& r) {
  r.rejectUnknownKeys({"variants", "output_dir", "timeout_s", "exit_when_done"});
  RunLoggerOptions o;
  if (r.has("variants")) {
    o.variants.clear();
    const YAML::Node list = r.node()["variants"];
    if (!list.IsSequence() || list.size() == 0) {
      throw ConfigError(r.where("variants"), "(not a list)", "must list variants, e.g. [delay_free, compensated]");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      o.variants.push_back(parseVariant(list[i].as<std::string>(), r.where("variants") + "[" + std::to_string(i) + "]"));
    }
  }
  o.output_dir = r.getString("output_dir");
  o.timeout_s = r.getDouble("timeout_s", o.timeout_s);
  if (o.timeout_s < 0) throw ConfigError(r.where("timeout_s"), std::to_string(o.timeout_s), "must be >= 0 s (0: no timeout)");
  o.exit_when_done = r.getBool("exit_when_done", o.exit_when_done);
  return o;
}

RunLoggerNode::RunLoggerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))),
      options_(parseRunLoggerOptions(privateParams(private_nh))) {
  done_pub_ = private_nh.advertise<std_msgs::String>("done", 1, true);
  for (Variant v : options_.variants) {
    const std::string ns = "/" + toString(v) + "/";
    logs_[v];
    subscribers_.push_back(nh.subscribe<ncs_compensation::Measurement>(
        ns + "plant/measurement", 1000, [this, v](const auto& m) { onMeasurement(v, m); },
        ros::VoidPtr(), ros::TransportHints().tcpNoDelay()));
    subscribers_.push_back(nh.subscribe<ncs_compensation::AppliedControl>(
        ns + "actuator/applied", 1000, [this, v](const auto& m) { onApplied(v, m); }, ros::VoidPtr(),
        ros::TransportHints().tcpNoDelay()));
    for (const char* node : kCounterNodes) {
      subscribers_.push_back(nh.subscribe<ncs_compensation::Counters>(
          ns + node + "/counters", 10, [this, v, node](const ncs_compensation::Counters::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            logs_[v].counters[node] = *m;
          }));
    }
    for (const char* proxy : kProxies) {
      subscribers_.push_back(nh.subscribe<ncs_compensation::ProxyEvent>(
          ns + proxy + "/events", 10000, [this, v](const ncs_compensation::ProxyEvent::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            logs_[v].events.push_back(*m);
          }));
    }
  }
}

void RunLoggerNode::onMeasurement(Variant v, const ncs_compensation::Measurement::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  VariantLog& log = logs_[v];
  if (log.plant_session == 0) log.plant_session = msg->plant_session;
  if (msg->plant_session != log.plant_session) {
    ++log.other_session_messages;
    return;
  }
  log.measurements[msg->k] = *msg;
}

void RunLoggerNode::onApplied(Variant v, const ncs_compensation::AppliedControl::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  VariantLog& log = logs_[v];
  if (log.plant_session == 0) log.plant_session = msg->plant_session;
  if (msg->plant_session != log.plant_session) {
    ++log.other_session_messages;
    return;
  }
  log.applied[msg->k] = *msg;
}

bool RunLoggerNode::complete() const {
  const int64_t W = scenario_.warmup_steps, N = scenario_.steps;
  for (const auto& entry : logs_) {
    const VariantLog& log = entry.second;
    for (int64_t k = -W; k <= N; ++k) {
      if (!log.measurements.count(k)) return false;
      if (k < N && !log.applied.count(k)) return false;
    }
  }
  return true;
}

size_t RunLoggerNode::write() {
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t W = scenario_.warmup_steps, N = scenario_.steps;
  const std::string& dir = options_.output_dir;
  std::vector<LoopResult> results;
  std::vector<RunMetrics> metrics;
  size_t missing_total = 0;
  for (const auto& entry : logs_) {
    const VariantLog& log = entry.second;
    LoopResult result;
    result.variant = entry.first;
    std::vector<AgeRecord> ages;
    for (int64_t k = -W; k < N; ++k) {
      const auto m = log.measurements.find(k), next = log.measurements.find(k + 1);
      const auto a = log.applied.find(k);
      if (a != log.applied.end()) {
        ages.push_back({k, a->second.age, a->second.source_k, static_cast<bool>(a->second.held),
                        static_cast<bool>(a->second.deadline_miss)});
      }
      if (k < 0) continue;
      if (m == log.measurements.end() || next == log.measurements.end() || a == log.applied.end()) {
        ++missing_total;
        continue;
      }
      StepRecord row;
      row.k = k;
      row.setpoint = scenario_.setpoint.at(k);
      row.x = toVector(m->second.x, scenario_.plant.stateSize());
      row.y = scenario_.plant.C * row.x;
      // What the plant actually used over [t_k, t_k+1): the actuator's value unless it missed.
      row.u = toVector(next->second.u_prev, scenario_.plant.inputSize());
      row.age = a->second.age;
      row.source_k = a->second.source_k;
      row.held = a->second.held;
      result.rows.push_back(row);
    }
    const auto last = log.measurements.find(N);
    if (last != log.measurements.end()) result.deadline_misses = last->second.deadline_misses;
    metrics.push_back(computeMetrics(result));
    writeTrajectory(dir, result, metrics.back());
    writeAges(dir, result.variant, ages);
    const std::string vdir = dir + "/" + toString(result.variant);
    std::ofstream counters(vdir + "/counters.csv", std::ios::trunc);
    counters << "node,name,value\n";
    for (const auto& c : log.counters) {
      for (size_t i = 0; i < c.second.names.size() && i < c.second.values.size(); ++i) {
        counters << c.first << "," << c.second.names[i] << "," << c.second.values[i] << "\n";
      }
    }
    counters << "run_logger,other_session_messages," << log.other_session_messages << "\n";
    std::ofstream events(vdir + "/proxy_events.csv", std::ios::trunc);
    events << "stream,session,sequence,source_k,t_in,state,decision,intended_delay_s,t_out\n";
    for (const auto& e : log.events) {
      events << e.stream << "," << e.session << "," << e.sequence << "," << e.source_k << ","
             << stampString(e.t_in) << "," << e.state << "," << e.decision << ","
             << formatDouble(e.intended_delay_s) << "," << stampString(e.t_out) << "\n";
    }
    results.push_back(std::move(result));
  }
  writeSummary(dir, results, metrics,
               RunInfo{scenario_.name, scenario_.source, scenario_.seed, scenario_.sampling_period_s,
                       "ROS loop (run_logger_node)"});
  return missing_total;
}

void RunLoggerNode::spin() {
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime start = ros::WallTime::now();
  bool done = false;
  while (!stopRequested()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done = complete();
    }
    if (done) break;
    if (options_.timeout_s > 0 && (ros::WallTime::now() - start).toSec() > options_.timeout_s) break;
    ros::WallDuration(0.05).sleep();
  }
  // Counters are published once a second: wait for a fresh set after the run has ended.
  if (done) ros::WallDuration(1.2).sleep();
  const size_t missing = write();
  std_msgs::String msg;
  msg.data = options_.output_dir;
  done_pub_.publish(msg);
  if (missing > 0) {
    ROS_ERROR("%s: wrote %s with %zu logged instants missing (run incomplete)",
              ros::this_node::getName().c_str(), options_.output_dir.c_str(), missing);
  } else {
    ROS_INFO("%s: wrote %s", ros::this_node::getName().c_str(), options_.output_dir.c_str());
  }
  if (!options_.exit_when_done) waitForStop();
}

}  // namespace ncs
