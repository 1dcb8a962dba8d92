#include "ncs_compensation/ros/node/actuator_node.h"

#include <std_msgs/Float64MultiArray.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_clock.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

namespace ncs {

namespace {
ConsistentModel consistentModel(const Scenario& scenario) {
  const Predictor predictor = scenario.predictor();  // by value: keep it while reading
  const PredictorOptions& p = predictor.options();
  return ConsistentModel{p.A, p.B, p.K};
}
}  // namespace

ActuatorNodeOptions parseActuatorOptions(const YamlReader& r, int inputs, double actuator_phase,
                                         bool model_has_input_delay) {
  r.rejectUnknownKeys(
      withChannelKeys({"mode", "plant_silence_periods", "output_type", "apply_on_arrival", "u_min",
                       "u_max", "hold_timeout_s", "safe_command", "diagnostics"}));
  ActuatorNodeOptions o;
  const std::string mode = r.getString("mode", "compensated");
  if (mode == "compensated") {
    o.mode = ActuatorMode::kCompensated;
  } else if (mode == "uncompensated") {
    o.mode = ActuatorMode::kUncompensated;
  } else if (mode == "consistent") {
    o.mode = ActuatorMode::kConsistent;
  } else {
    throw ConfigError(r.where("mode"), "'" + mode + "'",
                      "must be compensated, uncompensated or consistent");
  }
  o.plant_silence_periods = r.getDouble("plant_silence_periods", o.plant_silence_periods);
  if (!(o.plant_silence_periods >= 1.0)) {
    throw ConfigError(r.where("plant_silence_periods"), std::to_string(o.plant_silence_periods),
                      "must be >= 1");
  }
  const std::string output_type = r.getString("output_type", "none");
  if (output_type != "none" && output_type != "float64_multi_array") {
    throw ConfigError(r.where("output_type"), "'" + output_type + "'",
                      "must be none or float64_multi_array");
  }
  o.command_output = output_type == "float64_multi_array";
  // On a real plant the value acts from the instant it is output: at θ > 0 the plant sees θT of
  // input delay the discrete model must contain (the augmented [x; u(k-1)] model), else the
  // zero-order-hold prediction is wrong.
  if (o.command_output && actuator_phase != 0.0 && !model_has_input_delay) {
    throw ConfigError(
        r.where("output_type"),
        "float64_multi_array with scenario actuator_phase " + std::to_string(actuator_phase),
        "a real plant needs actuator_phase 0 (U(k|s) applied at t_k), or a model that "
        "contains the θT input delay (plant.continuous: the augmented [x; u(k-1)] model)");
  }
  o.apply_on_arrival = r.getBool("apply_on_arrival", false);
  if (o.apply_on_arrival && o.mode == ActuatorMode::kConsistent) {
    throw ConfigError(r.where("apply_on_arrival"), "true with mode consistent",
                      "apply_on_arrival outputs U(s|s) on arrival (the delay-free reference); the "
                      "consistent correction needs the instant grid: set mode compensated");
  }
  o.output = parseActuatorOutputOptions(r, inputs);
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
      options_(parseActuatorOptions(privateParams(private_nh), scenario_.plant.inputSize(),
                                    scenario_.actuator_phase, scenario_.isAugmented())),
      period_s_(scenario_.sampling_period_s),
      // The consistent mode integrates the controller's own nominal model (A, B, K of the
      // scenario's predictor): the correction is zero while both agree on the inputs.
      buffer_(scenario_.plant.inputSize(), scenario_.horizon, options_.mode,
              consistentModel(scenario_)),
      output_(options_.output),
      diagnostics_(parseActuatorDiagnostics(privateParams(private_nh))) {
  applied_pub_ = nh_.advertise<ncs_compensation::AppliedControl>("applied", 100);
  if (options_.command_output)
    command_pub_ = nh_.advertise<std_msgs::Float64MultiArray>("command", 10);
  receipts_pub_ = private_nh_.advertise<ncs_compensation::PacketReceipt>("receipts", 1000);
  for (const char* reason :
       {"malformed", "zero_stamp", "future_stamp", "past_stamp", "bad_index"}) {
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
  const Eigen::VectorXd x =
      measurementState(*msg, scenario_.measuredStates(), scenario_.plant.inputSize());
  const StampVerdict stamp = checkSampleStamp(msg->sample_stamp);
  // kT and t_0 = t_k - kT must fit ros::Duration and ros::Time (an absurd k would throw in the
  // callback).
  const double kT_s = static_cast<double>(msg->k) * period_s_;
  const double t0_s = std::abs(kT_s) < 2147483647.0 ? msg->sample_stamp.toSec() - kT_s : -1.0;
  const char* refused = x.size() == 0                          ? "malformed"
                        : stamp != StampVerdict::kPlausible    ? toString(stamp)
                        : !(t0_s > 0.0 && t0_s < 4294967295.0) ? "bad_index"
                                                               : nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  if (refused) {
    ++measurement_rejected_[refused];
    ROS_WARN_THROTTLE(1.0, "%s: refused a measurement (session %lu, k = %ld): %s; counted",
                      ros::this_node::getName().c_str(),
                      static_cast<unsigned long>(msg->plant_session), static_cast<long>(msg->k),
                      refused);
    return;
  }
  last_measurement_receipt_ = ros::Time::now();
  if (have_grid_ && msg->plant_session == plant_session_) {
    newest_measurement_k_ = std::max(newest_measurement_k_, static_cast<int64_t>(msg->k));
    return;
  }
  // A new plant session (first start or restart): anchor the grid on its exact stamps and forget
  // everything computed for the previous run.
  plant_session_ = msg->plant_session;
  t0_ = msg->sample_stamp - ros::Duration(static_cast<double>(msg->k) * period_s_);
  next_k_ = msg->k;
  newest_measurement_k_ = msg->k;
  have_grid_ = true;
  ++plant_sessions_;
  buffer_.resetForPlantSession(plant_session_);
  last_output_.resize(0);  // the restarted plant starts at rest, without our last command
  output_.reset(last_measurement_receipt_.toSec());
  ROS_INFO("%s: plant session %lu, grid anchored at k = %ld", ros::this_node::getName().c_str(),
           static_cast<unsigned long>(plant_session_), static_cast<long>(msg->k));
}

void ActuatorNode::onControl(const ncs_compensation::ControlPacket::ConstPtr& msg) {
  ControlPacket packet = fromMsg(*msg, scenario_.plant.inputSize(), scenario_.horizon);
  packet.stamp = checkSampleStamp(msg->sample_stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  // The newest instant that has begun: a packet from a later sample cannot be genuine. The
  // plant's own measurement of k proves that k has begun even where this node's clock has not
  // reached t_k yet (under sim time each process sees /clock a little later or earlier).
  const int64_t clock_k =
      have_grid_ ? static_cast<int64_t>(std::floor((ros::Time::now() - t0_).toSec() / period_s_))
                 : packet.source_k;
  const int64_t current_k = have_grid_ ? std::max(newest_measurement_k_, clock_k) : clock_k;
  const AcceptResult r = buffer_.accept(packet, current_k);
  if (r.accepted) controller_session_ = packet.controller_session;
  receipts_pub_.publish(receiptMsg("control", msg->controller_session, msg->sequence, msg->source_k,
                                   r.accepted ? "accepted" : toString(r.reason)));
  if (options_.apply_on_arrival && r.accepted && have_grid_) {
    // The co-located delay-free reference: U(s|s) acts from its arrival; the computation and
    // transport time since t_s is its only delay, measured here.
    const ros::Time now = ros::Time::now();
    const double delay_s = (now - msg->sample_stamp).toSec();
    arrival_delay_sum_s_ += delay_s;
    arrival_delay_max_s_ = std::max(arrival_delay_max_s_, delay_s);
    ++arrivals_applied_;
    last_arrival_ = now;
    AppliedControl a;
    a.k = packet.source_k;
    a.u = packet.u.col(0);
    a.age = 0;
    a.source_k = packet.source_k;
    output(a, false, now);
  }
}

void ActuatorNode::output(AppliedControl applied, bool deadline_miss, const ros::Time& now) {
  const OutputDecision d = output_.decide(applied, now.toSec());
  if (d.safe_state != safe_state_) {
    safe_state_ = d.safe_state;
    requestDiagnostics();  // ERROR on entering the safe state, OK on leaving it: at once
  }
  if (d.entered_safe_state) {
    ROS_WARN("%s: no packet with age <= H applied for %.3f s: safe command from k = %ld",
             ros::this_node::getName().c_str(), options_.output.hold_timeout_s,
             static_cast<long>(applied.k));
  }
  applied.u = d.u;
  buffer_.recordOutput(applied.k, d.u);
  last_output_ = d.u;
  noteApplied(applied);
  // By pointer: in one nodelet manager the plant gets it without serialization.
  auto msg = boost::make_shared<ncs_compensation::AppliedControl>(
      toMsg(applied, plant_session_, controller_session_, deadline_miss, now));
  msg->clipped = d.clipped;
  msg->safe_state = d.safe_state;
  if (options_.command_output) {
    auto command = boost::make_shared<std_msgs::Float64MultiArray>();
    command->data = msg->u;
    command_pub_.publish(boost::shared_ptr<const std_msgs::Float64MultiArray>(command));
  }
  applied_pub_.publish(boost::shared_ptr<const ncs_compensation::AppliedControl>(msg));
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
        // The plant's sensor went silent: no instant to apply, but a real plant must not keep the
        // last command forever either.
        if (have_grid_ && options_.command_output && options_.output.hold_timeout_s > 0 &&
            !silence_safe_sent_) {
          std_msgs::Float64MultiArray command;
          command.data = toStd(options_.output.safe_command);
          command_pub_.publish(command);
          silence_safe_sent_ = true;
          ++silence_safe_commands_;
          ROS_WARN("%s: no sample from the plant for %g periods: safe command output",
                   ros::this_node::getName().c_str(), options_.plant_silence_periods);
        }
      } else {
        silence_safe_sent_ = false;
        k = next_k_;
        target = gridInstant(t0_, period_s_, k, scenario_.actuator_phase);
      }
      if (!plant_alive) target = ros::Time();
    }
    if (target.isZero()) {  // no plant yet, or it stopped: wait for it
      ros::WallDuration(wallSlice(period_s_ / 4, 0.01)).sleep();
      continue;
    }
    if (!sleepUntil(target, [this] { return stopping(); })) break;
    // Before the lock, so that it ends after it: the plant's callback for the applied value runs
    // on this thread once the actuator's lock is released (in a nodelet manager: no wake-up).
    LoopQueueGroup::InlineScope inline_callbacks(loopGroup());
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
      if (last_output_.size() > 0) buffer_.recordOutput(k, last_output_);
      applied_pub_.publish(boost::make_shared<const ncs_compensation::AppliedControl>(
          toMsg(missed, plant_session_, controller_session_, true, now)));
      continue;
    }
    if (options_.apply_on_arrival) {
      // Packets act on arrival; the tick only watches for the safe state.
      AppliedControl watch;
      watch.k = k;
      watch.u = buffer_.lastApplied();
      watch.held = true;
      const double since_s = last_arrival_.isZero() ? 1e9 : (now - last_arrival_).toSec();
      if (options_.output.hold_timeout_s > 0 && since_s >= options_.output.hold_timeout_s) {
        output(watch, false, now);
      }
      continue;
    }
    output(buffer_.apply(k), false, now);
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
  out.emplace_back("unknown_inputs", c.unknown_inputs);
  out.emplace_back("ticks_late", ticks_late_);
  out.emplace_back("plant_sessions", plant_sessions_);
  out.emplace_back("dds_samples_lost", control_in_->samplesLost());
  for (const auto& m : measurement_rejected_)
    out.emplace_back("measurement_rejected_" + m.first, m.second);
  out.emplace_back("rejected_bad_layout", rejectedBadLayout());
  out.emplace_back("clipped", output_.clipped());
  out.emplace_back("safe_state_entries", output_.safeStateEntries());
  out.emplace_back("safe_state_instants", output_.safeStateInstants());
  out.emplace_back("safe_state_plant_silent", silence_safe_commands_);
  if (options_.apply_on_arrival) {
    out.emplace_back("arrivals_applied", arrivals_applied_);
    const double mean_s =
        arrivals_applied_ ? arrival_delay_sum_s_ / static_cast<double>(arrivals_applied_) : 0;
    out.emplace_back("arrival_delay_mean_us", static_cast<uint64_t>(std::max(0.0, mean_s) * 1e6));
    out.emplace_back("arrival_delay_max_us",
                     static_cast<uint64_t>(std::max(0.0, arrival_delay_max_s_) * 1e6));
  }
  // Published (by the base) outside the lock: the normal-priority thread must not hold what the
  // real-time loop threads wait for (priority inversion under load).
  return {plant_session_, out};
}

}  // namespace ncs
