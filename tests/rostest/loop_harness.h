/**
 * @file loop_harness.h
 * @brief The fault tests drive the loop's nodes themselves: each node is a child process started
 *        from its binary with loop.launch's name and remaps, so that a test can choose the start
 *        order, SIGKILL a node by pid and start it again (a new process, a new session). A
 *        recorder subscribed before any node starts keeps everything the loop publishes.
 *
 * Parameters: the rostest loads each node's private parameters under a template namespace
 * (`/params/<node>`, and per case overlays such as `/collapse/proxy_control`); LoopNodes copies
 * them to `/<ns>/<node>` so every test case gets a loop of its own in its own namespace. The
 * scenario is at `/scenario` (the nodes search it upwards).
 */
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ros/network.h>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>
#include <xmlrpcpp/XmlRpc.h>

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Counters.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/ProxyEvent.h"

namespace ncs_test {

/// The five nodes of one loop, as loop.launch starts them: binary and remaps.
struct NodeSpec {
  std::string binary;
  std::vector<std::string> remaps;
};

inline const std::map<std::string, NodeSpec>& loopNodeSpecs() {
  static const std::map<std::string, NodeSpec> specs = {
      {"plant",
       {NCS_PLANT_BIN_DIR "/plant_node",
        {"measurement:=plant/measurement", "applied:=actuator/applied"}}},
      {"controller",
       {NCS_BIN_DIR "/controller_node",
        {"measurement:=controller/measurement", "control:=controller/control"}}},
      {"actuator",
       {NCS_BIN_DIR "/actuator_node",
        {"control:=actuator/control", "measurement:=plant/measurement",
         "applied:=actuator/applied"}}},
      {"proxy_measurement",
       {NCS_BIN_DIR "/delay_proxy_node", {"in:=plant/measurement", "out:=controller/measurement"}}},
      {"proxy_control",
       {NCS_BIN_DIR "/delay_proxy_node", {"in:=controller/control", "out:=actuator/control"}}},
      // The lab loop (lab_loop.launch): a foreign plant, its sensor, the actuator's `command`.
      {"sensor",
       {NCS_BIN_DIR "/sensor_node",
        {"state:=joint_states", "measurement:=plant/measurement", "applied:=actuator/applied"}}},
      {"cartpole", {NCS_PLANT_BIN_DIR "/cartpole_node", {}}},
  };
  return specs;
}

/**
 * @brief The pid of the process registered with the master as @p node, asked over its own
 *        XML-RPC API (getPid); -1 when the node is not registered or does not answer (dead).
 */
inline int registeredPid(const std::string& node) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = node;
  if (!ros::master::execute("lookupNode", request, response, payload, false)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = ros::this_node::getName();
  if (!client.execute("getPid", args, result) || client.isFault()) return -1;
  if (result.getType() != XmlRpc::XmlRpcValue::TypeArray || static_cast<int>(result[0]) != 1)
    return -1;
  return static_cast<int>(result[2]);
}

/// The loop's nodes in namespace @p ns, each a child process of the test.
class LoopNodes {
 public:
  /**
   * Copies `/params/<node>` to `/<ns>/<node>` for every node, then `/<overlay>/<node>` where it
   * exists (replacing that node's parameters); logs go to @p log_dir.
   */
  LoopNodes(std::string ns, const std::string& overlay, std::string log_dir)
      : ns_(std::move(ns)), log_dir_(std::move(log_dir)) {
    for (const auto& spec : loopNodeSpecs()) {
      for (const std::string& from : {std::string("params"), overlay}) {
        XmlRpc::XmlRpcValue params;
        if (ros::param::get("/" + from + "/" + spec.first, params))
          ros::param::set(ns_ + "/" + spec.first, params);
      }
    }
  }
  ~LoopNodes() { stopAll(); }

  /// Starts @p node (fork/exec of its binary); a running one must be killed first.
  pid_t start(const std::string& node) {
    const NodeSpec& spec = loopNodeSpecs().at(node);
    std::vector<std::string> args = {spec.binary, "__name:=" + node, "__ns:=" + ns_};
    args.insert(args.end(), spec.remaps.begin(), spec.remaps.end());
    const std::string log = log_dir_ + "/" + ns_.substr(1) + "_" + node + "_" +
                            std::to_string(++starts_[node]) + ".log";
    // Everything the child needs is built before fork: after it only async-signal-safe calls.
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // no orphaned loop when the test itself dies
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      execv(argv[0], argv.data());
      _exit(127);
    }
    pids_[node] = pid;
    return pid;
  }

  pid_t pid(const std::string& node) const { return pids_.count(node) ? pids_.at(node) : -1; }
  std::string name(const std::string& node) const { return ns_ + "/" + node; }

  /// True while the child runs (not exited, not killed).
  bool running(const std::string& node) {
    const pid_t p = pid(node);
    if (p <= 0) return false;
    int status = 0;
    const pid_t r = waitpid(p, &status, WNOHANG);
    if (r == p) pids_[node] = -1;
    return r == 0;
  }

  /**
   * @brief Waits up to @p timeout_s for @p node to exit and reaps it: its exit code (128 + the
   *        signal when killed), or -1 when it still runs (or was not started).
   */
  int waitExit(const std::string& node, double timeout_s) {
    const pid_t p = pid(node);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    int status = 0;
    while (p > 0 && ros::WallTime::now() < deadline) {
      if (waitpid(p, &status, WNOHANG) == p) {
        pids_[node] = -1;  // reaped: its pid is no longer ours to signal
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      ros::WallDuration(0.02).sleep();
    }
    return -1;
  }

  /// Sends @p sig to the child and reaps it (SIGKILL after 5 s when it does not exit).
  void signal(const std::string& node, int sig) {
    const pid_t p = pid(node);
    if (p <= 0) return;
    ::kill(p, sig);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(5.0);
    int status = 0;
    while (waitpid(p, &status, WNOHANG) == 0) {
      if (ros::WallTime::now() > deadline) {
        ::kill(p, SIGKILL);
        waitpid(p, &status, 0);
        break;
      }
      ros::WallDuration(0.01).sleep();
    }
    pids_[node] = -1;
  }

  /// SIGINT to every node still running, plant first (the others then see the loop stop).
  void stopAll() {
    if (running("plant")) signal("plant", SIGINT);
    for (const auto& p : pids_)
      if (p.second > 0) signal(p.first, SIGINT);
  }

  const std::string& ns() const { return ns_; }
  const std::string& logDir() const { return log_dir_; }

 private:
  std::string ns_;
  std::string log_dir_;
  std::map<std::string, pid_t> pids_;
  std::map<std::string, int> starts_;
};

/// One received message with the test's receipt time.
template <class Msg>
struct Received {
  Msg msg;
  ros::WallTime at;
};

/// Everything the loop in one namespace publishes, as received (per topic in publication order).
class LoopRecorder {
 public:
  explicit LoopRecorder(const std::string& ns) {
    ros::NodeHandle nh(ns);
    subs_.push_back(record<ncs_compensation::AppliedControl>(nh, "actuator/applied", &applied_));
    subs_.push_back(record<ncs_compensation::ControlPacket>(nh, "controller/control", &sent_));
    subs_.push_back(record<ncs_compensation::ControlPacket>(nh, "actuator/control", &delivered_));
    subs_.push_back(record<ncs_compensation::Measurement>(nh, "plant/measurement", &measurements_));
    subs_.push_back(
        record<ncs_compensation::ProxyEvent>(nh, "proxy_control/events", &control_events_));
    subs_.push_back(
        record<ncs_compensation::ProxyEvent>(nh, "proxy_measurement/events", &measurement_events_));
    for (const auto& spec : loopNodeSpecs()) {
      const std::string node = spec.first;
      subs_.push_back(nh.subscribe<ncs_compensation::Counters>(
          node + "/counters", 10, [this, node](const ncs_compensation::Counters::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            counters_[node].push_back({*m, ros::WallTime::now()});
          }));
    }
  }

  std::vector<Received<ncs_compensation::AppliedControl>> applied() const { return copy(applied_); }
  std::vector<Received<ncs_compensation::ControlPacket>> sent() const { return copy(sent_); }
  std::vector<Received<ncs_compensation::ControlPacket>> delivered() const {
    return copy(delivered_);
  }
  std::vector<Received<ncs_compensation::Measurement>> measurements() const {
    return copy(measurements_);
  }
  std::vector<Received<ncs_compensation::ProxyEvent>> controlEvents() const {
    return copy(control_events_);
  }
  std::vector<Received<ncs_compensation::ProxyEvent>> measurementEvents() const {
    return copy(measurement_events_);
  }

  /**
   * @brief Counters of @p node from a message received after @p after, waiting up to
   *        @p timeout_s (they come at 1 Hz); the map is empty when none came.
   */
  std::map<std::string, uint64_t> countersAfter(const std::string& node, const ros::WallTime& after,
                                                double timeout_s,
                                                uint64_t* session = nullptr) const {
    std::map<std::string, uint64_t> out;
    waitFor(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          auto it = counters_.find(node);
          if (it == counters_.end() || it->second.empty() || it->second.back().at < after)
            return false;
          const auto& m = it->second.back().msg;
          for (size_t i = 0; i < m.names.size() && i < m.values.size(); ++i)
            out[m.names[i]] = m.values[i];
          if (session) *session = m.session;
          return true;
        },
        timeout_s);
    return out;
  }

  /// Spins (the caller's AsyncSpinner delivers) until @p done or @p timeout_s; returns done().
  static bool waitFor(const std::function<bool()>& done, double timeout_s) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      if (done()) return true;
      ros::WallDuration(0.01).sleep();
    }
    return done();
  }

 private:
  template <class Msg>
  ros::Subscriber record(ros::NodeHandle& nh, const std::string& topic,
                         std::vector<Received<Msg>>* into) {
    ros::SubscribeOptions o = ros::SubscribeOptions::create<Msg>(
        topic, 10000,
        boost::function<void(const boost::shared_ptr<const Msg>&)>(
            [this, into](const boost::shared_ptr<const Msg>& m) {
              std::lock_guard<std::mutex> lock(mutex_);
              into->push_back({*m, ros::WallTime::now()});
            }),
        ros::VoidPtr(), nullptr);
    o.transport_hints = ros::TransportHints().tcpNoDelay();
    return nh.subscribe(o);
  }
  template <class T>
  T copy(const T& v) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return v;
  }

  mutable std::mutex mutex_;
  std::vector<Received<ncs_compensation::AppliedControl>> applied_;
  std::vector<Received<ncs_compensation::ControlPacket>> sent_, delivered_;
  std::vector<Received<ncs_compensation::Measurement>> measurements_;
  std::vector<Received<ncs_compensation::ProxyEvent>> control_events_, measurement_events_;
  std::map<std::string, std::vector<Received<ncs_compensation::Counters>>> counters_;
  std::vector<ros::Subscriber> subs_;
};

/**
 * @brief Every command the actuator of the loop in @p ns publishes (`<ns>/command`, the lab loop),
 *        as received. Not part of LoopRecorder: this subscription counts as the topic's subscriber.
 */
class CommandRecorder {
 public:
  explicit CommandRecorder(const std::string& ns) {
    ros::SubscribeOptions o = ros::SubscribeOptions::create<std_msgs::Float64MultiArray>(
        ns + "/command", 10000,
        [this](const std_msgs::Float64MultiArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back({*m, ros::WallTime::now()});
        },
        ros::VoidPtr(), nullptr);
    o.transport_hints = ros::TransportHints().tcpNoDelay();
    sub_ = ros::NodeHandle().subscribe(o);
  }
  std::vector<Received<std_msgs::Float64MultiArray>> commands() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Received<std_msgs::Float64MultiArray>> commands_;
  ros::Subscriber sub_;
};

/// U(s..s+H|s) of a packet message as a q×(H+1) matrix (column j = U(s+j|s)).
inline Eigen::MatrixXd packetInputs(const ncs_compensation::ControlPacket& p) {
  const Eigen::Index q = p.inputs, cols = p.horizon + 1;
  return Eigen::Map<const Eigen::MatrixXd>(p.u.data(), q, cols);
}

/// Identifies a packet: (plant session, controller session, s).
using PacketKey = std::tuple<uint64_t, uint64_t, int64_t>;

/**
 * @brief What the actuator's counters must be, from the order it received the packets in
 *        (ActuatorBuffer: newest source index wins, per plant session).
 */
struct BufferReplay {
  uint64_t accepted = 0, older = 0, duplicate = 0, stale_session = 0;
};
inline BufferReplay replayBuffer(
    const std::vector<Received<ncs_compensation::ControlPacket>>& delivered) {
  BufferReplay r;
  bool have = false;
  int64_t newest = 0;
  uint64_t session = 0;
  std::vector<uint64_t> retired;
  for (const auto& d : delivered) {
    const uint64_t s = d.msg.plant_session;
    if (std::find(retired.begin(), retired.end(), s) != retired.end()) {
      ++r.stale_session;
      continue;
    }
    if (have && s != session) {  // a plant restart: the buffer starts over
      retired.push_back(session);
      have = false;
    }
    if (have && d.msg.source_k < newest) {
      ++r.older;
    } else if (have && d.msg.source_k == newest) {
      ++r.duplicate;
    } else {
      ++r.accepted;
      newest = d.msg.source_k;
      session = s;
      have = true;
    }
  }
  return r;
}

}  // namespace ncs_test
