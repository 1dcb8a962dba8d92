#include "ncs_compensation/ros/node/controller_node.h"

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/SetpointChange.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_channel.h"

namespace ncs {

ControllerNode::ControllerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : LoopNodeBase(
          nh, private_nh, LoopNodeTraits{},
          DiagnosticSpec{{"measurement_"},
                         {"measurement_older", "measurement_duplicate", "measurement_malformed",
                          "measurement_stale_session", "measurement_zero_stamp",
                          "measurement_future_stamp", "measurement_past_stamp",
                          "rejected_bad_layout", "dds_samples_lost", "dds_write_failures"},
                         {},
                         {}},
          parseDiagnosticThresholds(privateParams(private_nh))),
      scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))),
      predictor_(scenario_.predictor()),
      filter_(scenario_.plant.stateSize()),
      session_(newSessionId()),
      setpoint_(scenario_.setpoint) {
  const YamlReader params = privateParams(private_nh_);
  params.rejectUnknownKeys(withChannelKeys({"diagnostics"}));
  const ChannelOptions channel = parseChannelOptions(params);
  control_out_ =
      std::make_unique<ChannelSender<ncs_compensation::ControlPacket>>(nh_, "control", channel);
  receipts_pub_ = private_nh_.advertise<ncs_compensation::PacketReceipt>("receipts", 1000);
  setpoint_used_pub_ =
      private_nh_.advertise<ncs_compensation::SetpointChange>("setpoint_used", 100, true);
  // On the main queue: a set-point is not time-critical, the loop thread only reads it.
  setpoint_sub_ = nh_.subscribe<std_msgs::Float64MultiArray>(
      "setpoint", 10, [this](const std_msgs::Float64MultiArray::ConstPtr& m) { onSetpoint(m); });
  measurement_in_ = std::make_unique<ChannelReceiver<ncs_compensation::Measurement>>(
      nh_, "measurement", loopQueue(), [this](const auto& m) { onMeasurement(m); }, channel);
  ROS_INFO("%s: session %lu, H = %d, predicting from %s to %s", name().c_str(),
           static_cast<unsigned long>(session_), predictor_.horizon(),
           measurement_in_->describe().c_str(), control_out_->describe().c_str());
}

ControllerNode::~ControllerNode() {
  stop();
}

void ControllerNode::onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg) {
  // A continuous plant discretized with θ > 0 predicts on [x; u(k-1)]: u_prev completes the state.
  const Eigen::VectorXd measured =
      measurementState(*msg, scenario_.measuredStates(), scenario_.plant.inputSize());
  const Eigen::VectorXd x =
      measured.size() == 0
          ? measured
          : scenario_.modelState(measured, toVector(msg->u_prev, scenario_.plant.inputSize()));
  const StampVerdict stamp = checkSampleStamp(msg->sample_stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  const MeasurementVerdict verdict = filter_.offer(msg->plant_session, msg->k, x, stamp);
  receipts_pub_.publish(
      receiptMsg("measurement", msg->plant_session, msg->sequence, msg->k, toString(verdict)));
  if (!isAccepted(verdict)) {
    ROS_DEBUG("dropped measurement k=%ld: %s", static_cast<long>(msg->k), toString(verdict));
    return;
  }
  if (verdict == MeasurementVerdict::kNewSession) {
    ROS_INFO("%s: plant session %lu starts at k = %ld", name().c_str(),
             static_cast<unsigned long>(msg->plant_session), static_cast<long>(msg->k));
  }
  if (pending_setpoint_) {
    // Held from this prediction on: h(t) = value for t >= s (earlier holds are never needed again).
    setpoint_.holdFrom(msg->k, *pending_setpoint_, "setpoint", false);
    ncs_compensation::SetpointChange change;
    change.header.stamp = ros::Time::now();
    change.controller_session = session_;
    change.from_k = msg->k;
    change.value = toStd(*pending_setpoint_);
    setpoint_used_pub_.publish(change);
    pending_setpoint_.reset();
  }
  ControlPacket packet;
  packet.source_k = msg->k;
  packet.plant_session = msg->plant_session;
  packet.controller_session = session_;
  packet.sequence = sequence_++;
  packet.u = predictor_.predict(msg->k, x, setpoint_).u;
  // Sent by pointer: in one nodelet manager the proxy or actuator gets it without a copy.
  auto out = boost::make_shared<ncs_compensation::ControlPacket>();
  toMsg(packet, out.get());
  out->sample_stamp = msg->sample_stamp;  // carried, never rewritten
  out->send_stamp = ros::Time::now();
  out->header.stamp = out->send_stamp;
  control_out_->send(boost::shared_ptr<const ncs_compensation::ControlPacket>(out));
  ++published_;
}

void ControllerNode::onSetpoint(const std_msgs::Float64MultiArray::ConstPtr& msg) {
  const Eigen::VectorXd value = Eigen::Map<const Eigen::VectorXd>(
      msg->data.data(), static_cast<Eigen::Index>(msg->data.size()));
  std::lock_guard<std::mutex> lock(mutex_);
  switch (setpoint_.check(value)) {
    case SetpointSchedule::ValueCheck::kWrongLength:
      ++setpoint_wrong_length_;
      ROS_WARN_THROTTLE(1.0, "%s: setpoint dropped: %zu entries, need %d (one per output)",
                        name().c_str(), msg->data.size(), setpoint_.outputs());
      return;
    case SetpointSchedule::ValueCheck::kNonFinite:
      ++setpoint_non_finite_;
      ROS_WARN_THROTTLE(1.0, "%s: setpoint dropped: non-finite entry", name().c_str());
      return;
    case SetpointSchedule::ValueCheck::kOk:
      break;
  }
  ++setpoint_accepted_;
  pending_setpoint_ = value;
}

CounterSnapshot ControllerNode::snapshot() {
  std::unique_lock<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, uint64_t>> c;
  for (int v = 0; v < static_cast<int>(MeasurementVerdict::kCount); ++v) {
    const auto verdict = static_cast<MeasurementVerdict>(v);
    c.emplace_back(std::string("measurement_") + toString(verdict), filter_.count(verdict));
  }
  c.emplace_back("packets_published", published_);
  c.emplace_back("setpoint_accepted", setpoint_accepted_);
  c.emplace_back("setpoint_wrong_length", setpoint_wrong_length_);
  c.emplace_back("setpoint_non_finite", setpoint_non_finite_);
  c.emplace_back("dds_write_failures", control_out_->writeFailures());
  c.emplace_back("dds_samples_lost", measurement_in_->samplesLost());
  c.emplace_back("rejected_bad_layout", rejectedBadLayout());
  // Published (by the base) outside the lock: the normal-priority thread must not hold what the
  // real-time loop threads wait for (priority inversion under load).
  return {session_, c};
}

}  // namespace ncs
