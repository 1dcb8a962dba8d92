#include "ncs_compensation/ros/node/delay_proxy_node.h"

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/ProxyEvent.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/ros/bag/delay_trace_bag.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_channel.h"
#include "ncs_compensation/ros/transport/loop_clock.h"

namespace ncs {
namespace {

/// Sets @p key to @p value when absent; refuses a different value (one source of truth: the
/// plant's).
void completeFromScenario(YAML::Node node, const std::string& key, const std::string& value,
                          const std::string& where, const std::string& what) {
  if (!node[key].IsDefined() || node[key].IsNull()) {
    node[key] = value;
  } else if (node[key].IsScalar() && std::strtod(node[key].Scalar().c_str(), nullptr) !=
                                         std::strtod(value.c_str(), nullptr)) {
    throw ConfigError(where + " " + key, node[key].Scalar(),
                      "must equal the scenario's " + what + " (" + value + ")");
  }
}

uint64_t sessionOf(const ncs_compensation::Measurement& m) {
  return m.plant_session;
}
uint64_t sessionOf(const ncs_compensation::ControlPacket& m) {
  return m.controller_session;
}
int64_t sourceOf(const ncs_compensation::Measurement& m) {
  return m.k;
}
int64_t sourceOf(const ncs_compensation::ControlPacket& m) {
  return m.source_k;
}

}  // namespace

EmulatorOptions proxyOptionsFromParams(const YamlReader& params, const Scenario& scenario) {
  YAML::Node node =
      YAML::Clone(withoutChannelKeys(params).node());  // the channel is not the emulator's
  node.remove("diagnostics");  // nor the node's diagnostics (loop_node_base.h)
  const std::string where = params.location();
  completeFromScenario(node, "sampling_period_s", formatDouble(scenario.sampling_period_s), where,
                       "sampling_period_s");
  completeFromScenario(node, "actuator_phase", formatDouble(scenario.actuator_phase), where,
                       "actuator_phase");
  YAML::Node delay = node["delay"];
  if (delay.IsMap() && delay["model"].IsScalar() && delay["model"].Scalar() == "age") {
    // The paper reproduction: the same chain, seed and start as the offline simulator.
    if (!node["seed"].IsDefined()) node["seed"] = std::to_string(scenario.seed);
    if (!delay["states"].IsDefined() && !delay["transition_matrix"].IsDefined()) {
      YAML::Node states(YAML::NodeType::Sequence), matrix(YAML::NodeType::Sequence);
      for (int s : scenario.age_chain.states()) states.push_back(std::to_string(s));
      const Eigen::MatrixXd& P = scenario.age_chain.transitionMatrix();
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        YAML::Node row(YAML::NodeType::Sequence);
        for (Eigen::Index j = 0; j < P.cols(); ++j) row.push_back(formatDouble(P(i, j)));
        matrix.push_back(row);
      }
      delay["states"] = states;
      delay["transition_matrix"] = matrix;
      if (scenario.initial_age_index >= 0 && !delay["initial_state"].IsDefined()) {
        delay["initial_state"] =
            std::to_string(scenario.age_chain.states()[scenario.initial_age_index]);
      }
    }
    completeFromScenario(delay, "first_k", std::to_string(-scenario.warmup_steps),
                         where + " delay.", "-warmup_steps");
  }
  return parseEmulatorOptions(YamlReader(node, where));
}

DelayProxyNode::DelayProxyNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : LoopNodeBase(nh, private_nh, LoopNodeTraits{},
                   // Emulated losses are the experiment, not faults: only refusals are drops.
                   DiagnosticSpec{{"arrived"},
                                  {"rejected", "rejected_bad_layout", "dds_write_failures",
                                   "dds_samples_lost"},
                                  {"released"},
                                  {"late"}},
                   parseDiagnosticThresholds(privateParams(private_nh))),
      scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))) {
  const YamlReader params = privateParams(private_nh_);
  const ChannelOptions channel = parseChannelOptions(params);
  const EmulatorOptions options = proxyOptionsFromParams(params, scenario_);
  std::vector<TraceRecord> trace;
  if (options.delay.model == DelayModelKind::kTrace) trace = loadDelayTrace(options.delay);
  emulator_ = std::make_unique<NetworkEmulator>(options, std::move(trace));
  events_pub_ = private_nh_.advertise<ncs_compensation::ProxyEvent>("events", 1000);
  if (options.stream == Stream::kMeasurement) {
    using Msg = ncs_compensation::Measurement;
    out_measurement_ = std::make_unique<ChannelSender<Msg>>(nh_, "out", channel);
    in_measurement_ = std::make_unique<ChannelReceiver<Msg>>(
        nh_, "in", loopQueue(), [this](const auto& m) { onMessage<Msg>(m); }, channel);
    publish_out_ = [this](const boost::shared_ptr<const void>& m) {
      out_measurement_->send(boost::static_pointer_cast<const Msg>(m));
    };
    describe_ = in_measurement_->describe() + " -> " + out_measurement_->describe();
  } else {
    using Msg = ncs_compensation::ControlPacket;
    out_control_ = std::make_unique<ChannelSender<Msg>>(nh_, "out", channel);
    in_control_ = std::make_unique<ChannelReceiver<Msg>>(
        nh_, "in", loopQueue(), [this](const auto& m) { onMessage<Msg>(m); }, channel);
    publish_out_ = [this](const boost::shared_ptr<const void>& m) {
      out_control_->send(boost::static_pointer_cast<const Msg>(m));
    };
    describe_ = in_control_->describe() + " -> " + out_control_->describe();
  }
  if (options.delay.switch_chain.size() > 0) {
    // Ground truth of the scheduled change of network, for the monitor's evaluation (issue 16).
    private_nh_.setParam("ground_truth/age_switch_at_k",
                         static_cast<int>(options.delay.switch_at_k));
    ROS_INFO("%s: age chain switches at k = %lld", name().c_str(),
             static_cast<long long>(options.delay.switch_at_k));
  }
  ROS_INFO("%s: %s stream, delay model %s, loss %s, %s", name().c_str(),
           toString(options.stream).c_str(), toString(options.delay.model).c_str(),
           toString(options.loss.model).c_str(), describe_.c_str());
}

DelayProxyNode::~DelayProxyNode() {
  stop();
}

void DelayProxyNode::startThreads() {
  startThread([this] { releaseLoop(); });
}

void DelayProxyNode::wakeThreads() {
  std::lock_guard<std::mutex> lock(mutex_);
  wake_.notify_all();
}

template <class Msg>
void DelayProxyNode::onMessage(const boost::shared_ptr<const Msg>& msg) {
  ArrivingPacket packet;
  packet.session = sessionOf(*msg);
  packet.sequence = msg->sequence;
  packet.source_k = sourceOf(*msg);
  packet.t_in_s = ros::Time::now().toSec();
  packet.sample_stamp_s = msg->sample_stamp.toSec();
  bool due_now = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const EmulatorEvent& e : emulator_->onArrival(packet)) {
      if (e.handle == 0) {
        publishEvent(e, ros::Time());  // dropped: its ground truth is published at once
      } else {
        stored_[e.handle] = msg;
      }
    }
    const std::optional<double> next = emulator_->nextDue();
    due_now = next && *next <= packet.t_in_s;
    if (!due_now) wake_.notify_one();  // it may have scheduled an earlier release
  }
  // A packet due at once (a channel without delay, a pass-through proxy) goes out from this
  // callback: waking the release thread for it would cost a thread switch per packet.
  if (due_now) releaseDue();
}

bool DelayProxyNode::releaseDue() {
  // The release thread and an arrival callback may both find packets due: one at a time, so
  // that they go out in the emulator's order.
  std::lock_guard<std::mutex> order(release_mutex_);
  std::vector<EmulatorEvent> due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    due = emulator_->popDue(ros::Time::now().toSec());
  }
  for (const EmulatorEvent& e : due) {
    boost::shared_ptr<const void> msg;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = stored_.find(e.handle);
      if (it == stored_.end()) continue;
      msg = it->second;  // each copy (original, duplicate) has its own handle
      stored_.erase(it);
    }
    publish_out_(msg);
    publishEvent(e, ros::Time::now());
  }
  return !due.empty();
}

void DelayProxyNode::releaseLoop() {
  promoteToRealtime("proxy release");
  while (!stopping()) {
    bool released = false;
    {
      // The next node's callbacks for what is released run on this thread (no wake-up).
      LoopQueueGroup::InlineScope inline_callbacks(loopGroup());
      released = releaseDue();
    }
    if (released) continue;
    std::unique_lock<std::mutex> lock(mutex_);
    // Sleep to the next planned release, and wake at once when an arrival schedules an earlier
    // one (a packet due at once is released by the arrival itself). Under this lock no arrival
    // can slip in between the look at nextDue and the wait.
    const std::optional<double> next = emulator_->nextDue();
    const double now_s = ros::Time::now().toSec();
    if (next && *next <= now_s) continue;
    // Nothing planned: only an arrival (which notifies) or stop() (wakeThreads) can end the wait.
    const double wait_s = next ? wallSlice(*next - now_s, 0.05) : 0.5;
    wake_.wait_for(lock, std::chrono::duration<double>(wait_s));
  }
}

void DelayProxyNode::publishEvent(const EmulatorEvent& e, const ros::Time& t_out) {
  ncs_compensation::ProxyEvent msg;
  msg.header.stamp = ros::Time::now();
  msg.stream = toString(e.stream);
  msg.session = e.session;
  msg.sequence = e.sequence;
  msg.source_k = e.source_k;
  msg.t_in = ros::Time(e.t_in_s);
  msg.state = e.state;
  msg.decision = e.decision;
  msg.intended_delay_s = e.intended_delay_s;
  msg.t_out = t_out;
  events_pub_.publish(msg);
}

CounterSnapshot DelayProxyNode::snapshot() {
  std::unique_lock<std::mutex> lock(mutex_);
  const EmulatorCounters& c = emulator_->counters();
  // Published (by the base) outside the lock: the normal-priority thread must not hold what the
  // real-time loop threads wait for (priority inversion under load).
  return {0,
          {{"arrived", c.arrived},
           {"forwarded", c.forwarded},
           {"duplicated", c.duplicated},
           {"reordered", c.reordered},
           {"lost_bernoulli", c.lost_bernoulli},
           {"lost_burst", c.lost_burst},
           {"lost_trace", c.lost_trace},
           {"trace_exhausted", c.trace_exhausted},
           {"lost_trace_end", c.lost_trace_end},
           {"trace_wraps", c.trace_wraps},
           {"rejected", c.rejected},
           {"superseded", c.superseded},
           {"late", c.late},
           {"released", c.released},
           {"in_flight", c.inFlight()},
           {"rejected_bad_layout", rejectedBadLayout()},
           {"dds_write_failures",
            out_measurement_ ? out_measurement_->writeFailures() : out_control_->writeFailures()},
           {"dds_samples_lost",
            in_measurement_ ? in_measurement_->samplesLost() : in_control_->samplesLost()}}};
}

}  // namespace ncs
