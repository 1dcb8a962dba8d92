#include "ncs_compensation/ros/node/actuator_node.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/transport/loop_clock.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/convert/param_yaml.h"

namespace ncs {

ActuatorNodeOptions parseActuatorOptions(const YamlReader& r) {
  r.rejectUnknownKeys(withChannelKeys({"mode", "plant_silence_periods", "diagnostics"}));
  ActuatorNodeOptions o;
  const std::string mode = r.getString("mode", "compensated");
  if (mode == "compensated") {
    o.mode = ActuatorMode::kCompensated;
  } else if (mode == "uncompensated") {
    o.mode = ActuatorMode::kUncompensated;
  } else {
    throw ConfigError(r.where("mode"), "'" + mode + "'", "must be compensated or uncompensated");
  }
  o.plant_silence_periods = r.getDouble("plant_silence_periods", o.plant_silence_periods);
  if (!(o.plant_silence_periods >= 1.0)) {
    throw ConfigError(r.where("plant_silence_periods"), std::to_string(o.plant_silence_periods), "must be >= 1");
  }
  return o;
}

ActuatorNode::ActuatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : LoopNodeBase(nh, private_nh, LoopNodeTraits{},
                   DiagnosticSpec{{"accepted", "dropped_"},
                                  {"dropped_", "measurement_rejected_", "rejected_bad_layout",
                                   "dds_samples_lost"},
                                  {"applied", "ticks_late"},
                                  {"ticks_late"}},
                   parseDiagnosticThresholds(privateParams(private_nh),
                                             {"hold_error_s", "hold_warn_fraction"})),
      scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))),
      options_(parseActuatorOptions(privateParams(private_nh))),
      period_s_(scenario_.sampling_period_s),
      buffer_(scenario_.plant.inputSize(), scenario_.horizon, options_.mode),
      diagnostics_(parseActuatorDiagnostics(privateParams(private_nh))) {
  applied_pub_ = nh_.advertise<ncs_compensation::AppliedControl>("applied", 100);
  receipts_pub_ = private_nh_.advertise<ncs_compensation::PacketReceipt>("receipts", 1000);
  for (const char* reason : {"malformed", "zero_stamp", "future_stamp", "past_stamp", "bad_index"}) {
    measurement_rejected_[reason] = 0;
  }
  control_in_ = std::make_unique<ChannelReceiver<ncs_compensation::ControlPacket>>(
      nh_, "control", loopQueue(), [this](const auto& m) { onControl(m); },
      parseChannelOptions(privateParams(private_nh)));
  measurement_sub_ = subscribeLoop<ncs_compensation::Measurement>(
      nh_, "measurement", loopQueue(), [this](const auto& m) { onMeasurement(m); });
}

ActuatorNode::~ActuatorNode() {
  stop();
}

void ActuatorNode::startThreads() {
  startThread([this] { tickLoop(); });
}

void ActuatorNode::onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg) {
  const Eigen::VectorXd x = measurementState(*msg, scenario_.plant.stateSize(), scenario_.plant.inputSize());
  const StampVerdict stamp = checkSampleStamp(msg->sample_stamp);
  // kT and t_0 = t_k - kT must fit ros::Duration and ros::Time (an absurd k would throw in the
  // callback).
  const double kT_s = static_cast<double>(msg->k) * period_s_;
  const double t0_s = std::abs(kT_s) < 2147483647.0 ? msg->sample_stamp.toSec() - kT_s : -1.0;
  const char* refused = x.size() == 0 ? "malformed"
                        : stamp != StampVerdict::kPlausible ? toString(stamp)
                        : !(t0_s > 0.0 && t0_s < 4294967295.0) ? "bad_index" : nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  if (refused) {
    ++measurement_rejected_[refused];
    ROS_WARN_THROTTLE(1.0, "%s: refused a measurement (session %lu, k = %ld): %s; counted",
                      ros::this_node::getName().c_str(), static_cast<unsigned long>(msg->plant_session),
                      static_cast<long>(msg->k), refused);
    return;
  }
  last_measurement_receipt_ = ros::Time::now();
  if (have_grid_ && msg->plant_session == plant_session_) return;
  // A new plant session (first start or restart): anchor the grid on its exact stamps and forget
  // everything computed for the previous run.
  plant_session_ = msg->plant_session;
  t0_ = msg->sample_stamp - ros::Duration(static_cast<double>(msg->k) * period_s_);
  next_k_ = msg->k;
  have_grid_ = true;
  ++plant_sessions_;
  buffer_.resetForPlantSession(plant_session_);
  ROS_INFO("%s: plant session %lu, grid anchored at k = %ld", ros::this_node::getName().c_str(),
           static_cast<unsigned long>(plant_session_), static_cast<long>(msg->k));
}

void ActuatorNode::onControl(const ncs_compensation::ControlPacket::ConstPtr& msg) {
  ControlPacket packet = fromMsg(*msg, scenario_.plant.inputSize(), scenario_.horizon);
  packet.stamp = checkSampleStamp(msg->sample_stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  // The newest instant that has begun: a packet from a later sample cannot be genuine.
  const int64_t current_k =
      have_grid_ ? static_cast<int64_t>(std::floor((ros::Time::now() - t0_).toSec() / period_s_))
                 : packet.source_k;
  const AcceptResult r = buffer_.accept(packet, current_k);
  if (r.accepted) controller_session_ = packet.controller_session;
  receipts_pub_.publish(receiptMsg("control", msg->controller_session, msg->sequence, msg->source_k,
                                   r.accepted ? "accepted" : toString(r.reason)));
}

void ActuatorNode::tickLoop() {
  promoteToRealtime("actuator tick");
  while (!stopping()) {
    int64_t k;
    ros::Time target;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const bool plant_alive =
          have_grid_ && (ros::Time::now() - last_measurement_receipt_).toSec() <
                            options_.plant_silence_periods * period_s_;
      if (!plant_alive) {
        k = 0;
      } else {
        k = next_k_;
        target = gridInstant(t0_, period_s_, k, scenario_.actuator_phase);
      }
      if (!plant_alive) target = ros::Time();
    }
    if (target.isZero()) {  // no plant yet, or it stopped: wait for it
      ros::WallDuration(std::min(0.01, period_s_ / 4)).sleep();
      continue;
    }
    if (!sleepUntil(target, [this] { return stopping(); })) break;
    std::lock_guard<std::mutex> lock(mutex_);
    if (k != next_k_) continue;  // the grid was re-anchored meanwhile (plant restart)
    const ros::Time now = ros::Time::now();
    next_k_ = k + 1;
    // Too late when the plant has already stepped past instant k: it held its input (a deadline
    // miss it counts). Applying k now would pick from a buffer that may hold a packet newer than
    // k, so the instant is only reported, flagged, with the value the plant kept.
    if (now >= gridInstant(t0_, period_s_, k + 1)) {
      ++ticks_late_;
      AppliedControl missed;
      missed.k = k;
      missed.u = buffer_.lastApplied();
      missed.held = true;
      applied_pub_.publish(boost::make_shared<const ncs_compensation::AppliedControl>(
          toMsg(missed, plant_session_, controller_session_, true, now)));
      continue;
    }
    const AppliedControl applied = buffer_.apply(k);
    noteApplied(applied);
    // By pointer: in one nodelet manager the plant gets it without serialization.
    applied_pub_.publish(boost::make_shared<const ncs_compensation::AppliedControl>(
        toMsg(applied, plant_session_, controller_session_, false, now)));
  }
}

CounterSnapshot ActuatorNode::snapshot() {
  std::unique_lock<std::mutex> lock(mutex_);
  const ActuatorCounters& c = buffer_.counters();
  std::vector<std::pair<std::string, uint64_t>> out = {{"accepted", c.accepted}};
  for (int r = 0; r < static_cast<int>(DropReason::kCount); ++r) {
    out.emplace_back(std::string("dropped_") + toString(static_cast<DropReason>(r)), c.dropped[r]);
  }
  out.emplace_back("applied", c.applied);
  out.emplace_back("held", c.held);
  out.emplace_back("ticks_late", ticks_late_);
  out.emplace_back("plant_sessions", plant_sessions_);
  out.emplace_back("dds_samples_lost", control_in_->samplesLost());
  for (const auto& m : measurement_rejected_) out.emplace_back("measurement_rejected_" + m.first, m.second);
  out.emplace_back("rejected_bad_layout", rejectedBadLayout());
  // Published (by the base) outside the lock: the normal-priority thread must not hold what the
  // real-time loop threads wait for (priority inversion under load).
  return {plant_session_, out};
}

}  // namespace ncs
