#include "ncs_compensation/ros/node/sensor_node.h"

#include <ros/master.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_clock.h"

namespace ncs {

namespace {

// The entries the sensor reads: the model's n, or the estimator's p measured entries.
int readEntries(const Scenario& s) {
  return s.hasEstimator() ? static_cast<int>(s.estimator.C.rows()) : s.measuredStates();
}

SensorOptions sensorOptions(const YamlReader& params, const Scenario& s) {
  params.rejectUnknownKeys(withChannelKeys({"input_type", "state", "indices", "max_input_age_s",
                                            "start_delay_s", "connection_timeout_s",
                                            "expected_subscribers", "diagnostics", "nis_window"}));
  return parseSensorOptions(params, readEntries(s), s.hasEstimator());
}

// ~nis_window: only with the scenario's estimator (default 100 samples).
int64_t nisWindow(const YamlReader& params, const Scenario& s) {
  if (!s.hasEstimator() && params.has("nis_window")) {
    throw ConfigError(params.where("nis_window"), "(set)",
                      "only with the scenario's estimator block (there is no filter to test)");
  }
  return params.getInt("nis_window", 100);
}

}  // namespace

SensorNode::SensorNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : LoopNodeBase(nh, private_nh, LoopNodeTraits{},
                   DiagnosticSpec{
                       {"inputs", "applied_received"},
                       {"input_dropped_", "applied_stale", "applied_duplicate", "applied_malformed",
                        "applied_future", "rejected_bad_layout", "dds_write_failures"},
                       {"samples", "stale_input"},
                       {"stale_input", "prev_input_missing"}},
                   parseDiagnosticThresholds(privateParams(private_nh))),
      scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))),
      session_(newSessionId()),
      sampler_(sensorOptions(privateParams(private_nh), scenario_), readEntries(scenario_),
               scenario_.plant.inputSize()),
      current_k_(-scenario_.warmup_steps - 1) {
  const int64_t nis_window = nisWindow(privateParams(private_nh), scenario_);
  if (scenario_.hasEstimator()) {
    estimator_.emplace(scenario_.kalmanModel(), nis_window, "scenario/estimator",
                       "param " + private_nh.resolveName("nis_window"));
    // The model is linearized at the operating point: the filter runs on the deviations.
    if (scenario_.hasOperatingPoint())
      estimator_->setOperatingPoint(scenario_.x_op, scenario_.u_op);
    innovation_pub_ = private_nh.advertise<std_msgs::Float64MultiArray>("innovation", 10);
    ROS_INFO(
        "%s: estimator on %d measured entries, rho((I - L C) A) = %g, NIS band [%g, %g] "
        "over %ld samples",
        name().c_str(), estimator_->filter().measured(), estimator_->filter().errorRadius(),
        estimator_->nis().lower(), estimator_->nis().upper(), static_cast<long>(nis_window));
  }
  if (!scenario_.disturbances.empty()) {
    throw ConfigError("scenario/disturbances",
                      std::to_string(scenario_.disturbances.size()) + " entries",
                      "must be empty with a real plant's sensor: only the simulators (the offline "
                      "one and ncs_plant's plant_node) can add them to the state");
  }
  measurement_out_ = std::make_unique<ChannelSender<ncs_compensation::Measurement>>(
      nh_, "measurement", parseChannelOptions(privateParams(private_nh)));
  if (sampler_.options().input_type == SensorInputType::kJointState) {
    state_sub_ = subscribeLoop<sensor_msgs::JointState>(
        nh_, "state", loopQueue(), [this](const auto& m) { onJointState(m); }, 10);
  } else {
    state_sub_ = subscribeLoop<std_msgs::Float64MultiArray>(
        nh_, "state", loopQueue(), [this](const auto& m) { onArray(m); }, 10);
  }
  applied_sub_ = subscribeLoop<ncs_compensation::AppliedControl>(
      nh_, "applied", loopQueue(), [this](const auto& m) { onApplied(m); });
  checkStateTopicType();
}

SensorNode::~SensorNode() {
  stop();
}

void SensorNode::startThreads() {
  startThread([this] { run(); });
}

void SensorNode::checkStateTopicType() const {
  const bool joint = sampler_.options().input_type == SensorInputType::kJointState;
  const std::string expected = joint ? "sensor_msgs/JointState" : "std_msgs/Float64MultiArray";
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return;
  for (const auto& t : topics) {
    if (t.name == state_sub_.getTopic() && t.datatype != expected) {
      throw ConfigError("param " + private_nh_.resolveName("input_type"),
                        std::string(joint ? "joint_state" : "float64_multi_array") + " for topic " +
                            t.name + " of type " + t.datatype,
                        "the state topic must be of type " + expected);
    }
  }
}

void SensorNode::onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
  const double now_s = ros::Time::now().toSec();
  std::lock_guard<std::mutex> lock(mutex_);
  InputDrop why;
  const auto x =
      sampler_.fromJointState({&msg->name, {&msg->position, &msg->velocity, &msg->effort}}, &why);
  if (!x) {
    ROS_WARN_THROTTLE(1.0, "%s: dropped a JointState on %s: %s (see ~state); counted",
                      name().c_str(), state_sub_.getTopic().c_str(), toString(why));
    return;
  }
  sampler_.offer(*x, now_s);
}

void SensorNode::onArray(const std_msgs::Float64MultiArray::ConstPtr& msg) {
  const double now_s = ros::Time::now().toSec();
  std::lock_guard<std::mutex> lock(mutex_);
  InputDrop why;
  const auto x = sampler_.fromArray(msg->data, &why);
  if (!x) {
    ROS_WARN_THROTTLE(1.0, "%s: dropped a Float64MultiArray on %s: %s (see ~indices); counted",
                      name().c_str(), state_sub_.getTopic().c_str(), toString(why));
    return;
  }
  sampler_.offer(*x, now_s);
}

void SensorNode::onApplied(const ncs_compensation::AppliedControl::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->plant_session != session_) {
    ++applied_other_session_;
    return;
  }
  Eigen::VectorXd u = toVector(msg->u, scenario_.plant.inputSize());
  sampler_.recordApplied(msg->k, u, current_k_);
}

bool SensorNode::waitForConnections() {
  const SensorOptions& o = sampler_.options();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(o.connection_timeout_s);
  while (!stopping()) {
    checkStateTopicType();
    const bool ready =
        measurement_out_->subscribers() >= static_cast<uint32_t>(o.expected_subscribers) &&
        state_sub_.getNumPublishers() >= 1;
    if (ready) return true;
    if (ros::WallTime::now() > deadline) {
      ROS_WARN(
          "%s: after %.1f s only %u of %d subscribers of %s and %u publishers of %s; starting "
          "anyway",
          name().c_str(), o.connection_timeout_s, measurement_out_->subscribers(),
          o.expected_subscribers, measurement_out_->describe().c_str(),
          state_sub_.getNumPublishers(), state_sub_.getTopic().c_str());
      return true;
    }
    ros::WallDuration(0.05).sleep();
  }
  return false;
}

void SensorNode::run() {
  if (!waitForConnections()) return;
  promoteToRealtime("sensor sampling");
  const double T = scenario_.sampling_period_s;
  const int64_t first_k = -scenario_.warmup_steps;
  // As the simulator: t_0 such that the first sample, k = -W, is start_delay_s from now.
  const ros::Time t0 = ros::Time::now() + ros::Duration(sampler_.options().start_delay_s -
                                                        static_cast<double>(first_k) * T);
  ROS_INFO("%s: session %lu, T = %g s, k = %ld..%ld, state from %s", name().c_str(),
           static_cast<unsigned long>(session_), T, static_cast<long>(first_k),
           static_cast<long>(scenario_.steps), state_sub_.getTopic().c_str());
  for (int64_t k = first_k; k <= scenario_.steps; ++k) {
    const ros::Time t_k = gridInstant(t0, T, k);
    if (!sleepUntil(t_k, [this] { return stopping(); })) return;
    ncs_compensation::Measurement msg;
    std_msgs::Float64MultiArray innovation;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_k_ = k;
      const PrevInput prev = sampler_.prevInput(k);
      SensorTake take = sampler_.take(t_k.toSec());
      if (estimator_) {
        // Predict with the input applied for k - 1 (none before the first sample), update with
        // the measured entries when fresh: Measurement.x is x^(k|k).
        const EstimatorSample e =
            estimator_->sample(k > first_k ? &prev.u : nullptr, take.x ? &*take.x : nullptr);
        take.x = e.estimate;
        if (e.estimate) {
          innovation.data = toStd(e.innovation.nu);
          innovation.data.push_back(e.innovation.nis);
        }
      }
      if (!take.x) {
        if (take.stale_episode_started) {
          ROS_WARN(
              "%s: no fresh input on %s at k = %ld (newest %s, limit max_input_age_s = %g s): no "
              "measurement until one arrives; counted as stale_input",
              name().c_str(), state_sub_.getTopic().c_str(), static_cast<long>(k),
              take.input_age_s < 0 ? "none yet"
                                   : (std::to_string(take.input_age_s) + " s old").c_str(),
              sampler_.options().max_input_age_s);
        }
        continue;
      }
      if (k > first_k) {
        msg.u_prev = toStd(prev.u);
        msg.prev_deadline_miss = prev.deadline_miss;
      }
      msg.plant_session = session_;
      msg.sequence = sequence_++;
      msg.k = k;
      msg.x = toStd(*take.x);
      for (const auto& c : sampler_.counters()) {
        if (c.first == "prev_input_missing") msg.deadline_misses = c.second;
      }
    }
    msg.sample_stamp = t_k;
    msg.header.stamp = t_k;
    msg.send_stamp = ros::Time::now();
    // In a nodelet manager the sample's path to the actuator runs on this thread: no wake-up.
    LoopQueueGroup::InlineScope inline_callbacks(loopGroup());
    measurement_out_->send(msg);
    if (!innovation.data.empty()) innovation_pub_.publish(innovation);
  }
  ROS_INFO("%s: run complete (k = %ld), %lu stale inputs", name().c_str(),
           static_cast<long>(scenario_.steps), static_cast<unsigned long>(sampler_.staleInputs()));
  publishCounters();
}

void SensorNode::assess(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!estimator_) return;
  const NisMonitor& nis = estimator_->nis();
  status.add("nis_mean", nis.mean());
  status.add("nis_band", "[" + std::to_string(nis.lower()) + ", " + std::to_string(nis.upper()) +
                             "] over " + std::to_string(nis.window()) + " samples");
  if (!nis.inBand()) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                        std::string("estimator NIS mean ") + std::to_string(nis.mean()) +
                            (nis.mean() > nis.upper() ? " above" : " below") +
                            " its 99 % band: wrong model or wrong noise levels (scenario "
                            "estimator)");
  }
}

CounterSnapshot SensorNode::snapshot() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, uint64_t>> out = sampler_.counters();
  out.emplace_back("applied_other_session", applied_other_session_);
  out.emplace_back("rejected_bad_layout", rejectedBadLayout());
  out.emplace_back("dds_write_failures", measurement_out_->writeFailures());
  // Published (by the base) outside the lock: the real-time sampling thread must not wait.
  return {session_, out};
}

}  // namespace ncs
