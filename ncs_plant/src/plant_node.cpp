#include "ncs_plant/plant_node.h"

#include <cmath>

#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_channel.h"
#include "ncs_compensation/ros/transport/loop_clock.h"

namespace ncs {

PlantNodeOptions parsePlantOptions(const YamlReader& r) {
  r.rejectUnknownKeys(withChannelKeys(
      {"start_delay_s", "connection_timeout_s", "expected_subscribers", "diagnostics"}));
  PlantNodeOptions o;
  o.start_delay_s = r.getDouble("start_delay_s", o.start_delay_s);
  if (!(o.start_delay_s >= 0))
    throw ConfigError(r.where("start_delay_s"), std::to_string(o.start_delay_s), "must be >= 0 s");
  o.connection_timeout_s = r.getDouble("connection_timeout_s", o.connection_timeout_s);
  if (!(o.connection_timeout_s > 0)) {
    throw ConfigError(r.where("connection_timeout_s"), std::to_string(o.connection_timeout_s),
                      "must be > 0 s");
  }
  o.expected_subscribers =
      static_cast<int>(r.getInt("expected_subscribers", o.expected_subscribers));
  if (o.expected_subscribers < 0) {
    throw ConfigError(r.where("expected_subscribers"), std::to_string(o.expected_subscribers),
                      "must be >= 0");
  }
  return o;
}

PlantNode::PlantNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : LoopNodeBase(nh, private_nh, ncs::LoopNodeTraits{},
                   DiagnosticSpec{{"applied_received"},
                                  {"applied_stale", "applied_duplicate", "applied_malformed",
                                   "applied_future", "rejected_bad_layout", "dds_write_failures"},
                                  {"samples"},
                                  {"deadline_misses", "rejected_inputs"}},
                   parseDiagnosticThresholds(privateParams(private_nh))),
      scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))),
      options_(parsePlantOptions(privateParams(private_nh))),
      session_(newSessionId()),
      sim_(std::make_unique<PlantSimulator>(scenario_.plantModel(), -scenario_.warmup_steps,
                                            scenario_.disturbances)),
      last_stepped_k_(-scenario_.warmup_steps - 1) {
  measurement_out_ = std::make_unique<ChannelSender<ncs_compensation::Measurement>>(
      nh_, "measurement", parseChannelOptions(privateParams(private_nh)));
  applied_sub_ = subscribeLoop<ncs_compensation::AppliedControl>(
      nh_, "applied", loopQueue(), [this](const auto& m) { onApplied(m); });
}

PlantNode::~PlantNode() {
  stop();
}

void PlantNode::startThreads() {
  startThread([this] { run(); });
}

void PlantNode::onApplied(const ncs_compensation::AppliedControl::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++applied_received_;
  if (msg->plant_session != session_ || msg->k <= last_stepped_k_) {
    ++applied_stale_;
    return;
  }
  // The actuator's value for k comes at t_k + θT: an instant whose t_k is more than a period
  // ahead of the plant's clock is not its (measured against the clock, not the last sample
  // published, since the sampling thread may wake late under load while the actuator is on time).
  const double periods =
      t0_.isZero() ? -1e18 : (ros::Time::now() - t0_).toSec() / scenario_.sampling_period_s;
  if (static_cast<double>(msg->k) > std::floor(periods) + 1.0) {
    ++applied_future_;
    return;
  }
  const Eigen::VectorXd u = appliedInput(*msg, scenario_.plant.inputSize());
  if (u.size() == 0) {
    ++applied_malformed_;
    return;
  }
  if (applied_.count(msg->k)) {
    ++applied_duplicate_;
    return;
  }
  // PlantSimulator::step checks again (and counts) for callers of the core.
  applied_[msg->k] = u;
}

bool PlantNode::waitForConnections() {
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(options_.connection_timeout_s);
  while (!stopping()) {
    const bool ready =
        measurement_out_->subscribers() >= static_cast<uint32_t>(options_.expected_subscribers) &&
        applied_sub_.getNumPublishers() >= 1;
    if (ready) return true;
    if (ros::WallTime::now() > deadline) {
      ROS_WARN(
          "%s: after %.1f s only %u of %d subscribers of %s and %u publishers of %s; starting "
          "anyway",
          name().c_str(), options_.connection_timeout_s, measurement_out_->subscribers(),
          options_.expected_subscribers, measurement_out_->describe().c_str(),
          applied_sub_.getNumPublishers(), applied_sub_.getTopic().c_str());
      return true;
    }
    ros::WallDuration(0.05).sleep();
  }
  return false;
}

void PlantNode::run() {
  if (!waitForConnections()) return;
  promoteToRealtime("plant step");
  const double T = scenario_.sampling_period_s;
  const int64_t first_k = -scenario_.warmup_steps;
  // t_0 is chosen so that the first sample, k = -W, is start_delay_s from now.
  const ros::Time t0 =
      ros::Time::now() + ros::Duration(options_.start_delay_s - static_cast<double>(first_k) * T);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    t0_ = t0;
  }
  ROS_INFO("%s: session %lu, T = %g s, k = %ld..%ld", name().c_str(),
           static_cast<unsigned long>(session_), T, static_cast<long>(first_k),
           static_cast<long>(scenario_.steps));
  for (int64_t k = first_k; k <= scenario_.steps; ++k) {
    const ros::Time t_k = gridInstant(t0, T, k);
    if (!sleepUntil(t_k, [this] { return stopping(); })) return;
    // Sent by pointer: in one nodelet manager the actuator and proxy get it without a copy.
    const auto out = boost::make_shared<ncs_compensation::Measurement>();
    ncs_compensation::Measurement& msg = *out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (k > first_k) {
        const auto it = applied_.find(k - 1);
        std::optional<Eigen::VectorXd> u;
        if (it != applied_.end()) u = it->second;
        const PlantStep step = sim_->step(u);
        last_stepped_k_ = k - 1;
        applied_.erase(applied_.begin(), applied_.upper_bound(k - 1));
        if (step.deadline_miss) {
          ROS_WARN_THROTTLE(1.0, "%s: deadline miss at k = %ld (%s): holding the previous input",
                            name().c_str(), static_cast<long>(k - 1),
                            u ? "invalid value" : "no value from the actuator");
        }
        msg.u_prev = toStd(step.u);
        msg.prev_deadline_miss = step.deadline_miss;
      }
      const Sample s = sim_->sample();
      msg.plant_session = session_;
      msg.sequence = s.sequence;
      msg.k = s.k;
      msg.x = toStd(s.x.head(scenario_.measuredStates()));  // augmented model: x without u(k-1)
      msg.deadline_misses = sim_->deadlineMisses() + sim_->rejectedInputs();
    }
    msg.sample_stamp = t_k;
    msg.header.stamp = t_k;
    msg.send_stamp = ros::Time::now();
    {
      // In a nodelet manager the sample's path to the actuator runs on this thread: no wake-up.
      LoopQueueGroup::InlineScope inline_callbacks(loopGroup());
      measurement_out_->send(boost::shared_ptr<const ncs_compensation::Measurement>(out));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++samples_published_;
  }
  ROS_INFO("%s: run complete (k = %ld), %lu deadline misses", name().c_str(),
           static_cast<long>(scenario_.steps),
           static_cast<unsigned long>(sim_->deadlineMisses() + sim_->rejectedInputs()));
  publishCounters();
}

CounterSnapshot PlantNode::snapshot() {
  std::unique_lock<std::mutex> lock(mutex_);
  // Published (by the base) outside the lock: the normal-priority thread must not hold what the
  // real-time loop threads wait for (priority inversion under load).
  return {session_,
          {{"samples", samples_published_},
           {"deadline_misses", sim_->deadlineMisses()},
           {"rejected_inputs", sim_->rejectedInputs()},
           {"applied_received", applied_received_},
           {"applied_stale", applied_stale_},
           {"applied_duplicate", applied_duplicate_},
           {"applied_malformed", applied_malformed_},
           {"applied_future", applied_future_},
           {"rejected_bad_layout", rejectedBadLayout()},
           {"dds_write_failures", measurement_out_->writeFailures()}}};
}

}  // namespace ncs
