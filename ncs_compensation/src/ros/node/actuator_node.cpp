#include "ncs_compensation/ros/node/actuator_node.h"

#include <std_msgs/Float64MultiArray.h>

#include <chrono>
#include <cmath>

#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_clock.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

namespace ncs {

namespace {

using AppliedMsg = ncs_compensation::AppliedControl;
static_assert(static_cast<int>(OutputSource::kBuffer) == AppliedMsg::FALLBACK_NONE &&
                  static_cast<int>(OutputSource::kSafeCommand) ==
                      AppliedMsg::FALLBACK_SAFE_COMMAND &&
                  static_cast<int>(OutputSource::kHoldLast) == AppliedMsg::FALLBACK_HOLD_LAST &&
                  static_cast<int>(OutputSource::kLocalFeedback) ==
                      AppliedMsg::FALLBACK_LOCAL_FEEDBACK,
              "AppliedControl.fallback carries OutputSource");

// How often the subscribers of `command` are counted (wall s): a loss is seen within this of
// command_subscriber_timeout_s.
constexpr double kCommandWatchPeriodS = 0.1;
// roscpp writes a published message on its own thread and has no flush: the shutdown command
// gets this long (wall s) before the publisher goes with the node (nodelet unload) or the process.
constexpr double kShutdownFlushS = 0.1;
// local_feedback: a tick waits for x(k) at most this fraction of the rest of the period.
constexpr double kStateWaitFraction = 0.25;

ConsistentModel consistentModel(const Scenario& scenario) {
  const Predictor predictor = scenario.predictor();  // by value: keep it while reading
  const PredictorOptions& p = predictor.options();
  return ConsistentModel{p.A, p.B, p.K};
}

// The output stage of the scenario's loop: H bounds a fresh age, K_fb is the scenario's, a
// local_feedback without x(k) holds for as many instants as a silent plant is waited for.
ActuatorOutputOptions outputOptions(ActuatorOutputOptions o, const Scenario& scenario,
                                    double plant_silence_periods) {
  o.horizon = scenario.horizon;
  o.fallback_K = scenario.fallback_K;
  if (scenario.hasOperatingPoint()) {  // local_feedback: u = u_op − K_fb (X − X_op)
    o.state_op = scenario.modelOperatingPoint();
    o.u_op = scenario.operatingInput();
  }
  o.missing_state_limit = static_cast<int64_t>(std::min(std::ceil(plant_silence_periods), 1e15));
  return o;
}

// kT and t_0 = t_k − kT must fit ros::Duration and ros::Time (an absurd k would throw in the
// callback).
bool gridFits(int64_t k, double period_s, const ros::Time& sample_stamp) {
  const double kT_s = static_cast<double>(k) * period_s;
  if (!(std::abs(kT_s) < static_cast<double>(std::numeric_limits<int32_t>::max()))) return false;
  const double t0_s = sample_stamp.toSec() - kT_s;
  return t0_s > 0.0 && t0_s < static_cast<double>(std::numeric_limits<uint32_t>::max());
}

}  // namespace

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
                                    scenario_.actuator_phase, scenario_.isAugmented(),
                                    scenario_.operatingInput())),
      period_s_(scenario_.sampling_period_s),
      state_wait_s_(kStateWaitFraction * (1.0 - scenario_.actuator_phase) * period_s_),
      // The consistent mode integrates the controller's own nominal model (A, B, K of the
      // scenario's predictor): the correction is zero while both agree on the inputs.
      buffer_(scenario_.plant.inputSize(), scenario_.horizon, options_.mode,
              consistentModel(scenario_)),
      output_(outputOptions(options_.output, scenario_, options_.plant_silence_periods)),
      command_(options_.command_subscriber_timeout_s),
      diagnostics_(parseActuatorDiagnostics(privateParams(private_nh))) {
  // Bumpless start: until the first fresh packet the plant gets u_op (zeros by default).
  buffer_.setRestValue(scenario_.operatingInput());
  applied_pub_ = nh_.advertise<ncs_compensation::AppliedControl>("applied", 100);
  if (options_.command_output)
    command_pub_ = nh_.advertise<std_msgs::Float64MultiArray>("command", 10);
  receipts_pub_ = private_nh_.advertise<ncs_compensation::PacketReceipt>("receipts", 1000);
  for (const char* reason :
       {"malformed", "zero_stamp", "future_stamp", "past_stamp", "bad_index"}) {
    counters_.measurement_rejected[reason] = 0;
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
  if (options_.command_output) {
    command_watch_timer_ =
        nh_.createWallTimer(ros::WallDuration(kCommandWatchPeriodS),
                            [this](const ros::WallTimerEvent&) { watchCommandTopic(); });
  }
}

void ActuatorNode::wakeThreads() {
  state_arrived_.notify_all();  // a tick waiting for x(k) sees stopping() at once
}

void ActuatorNode::onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg) {
  const Eigen::VectorXd x =
      measurementState(*msg, scenario_.measuredStates(), scenario_.plant.inputSize());
  const StampVerdict stamp = checkSampleStamp(msg->sample_stamp);
  const char* refused = x.size() == 0                                     ? "malformed"
                        : stamp != StampVerdict::kPlausible               ? toString(stamp)
                        : !gridFits(msg->k, period_s_, msg->sample_stamp) ? "bad_index"
                                                                          : nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (refused) {
      ++counters_.measurement_rejected[refused];
      ROS_WARN_THROTTLE(1.0, "%s: refused a measurement (session %lu, k = %ld): %s; counted",
                        name().c_str(), static_cast<unsigned long>(msg->plant_session),
                        static_cast<long>(msg->k), refused);
      return;
    }
    const ros::Time now = ros::Time::now();
    grid_.last_receipt = now;
    if (!grid_.anchored || msg->plant_session != grid_.session) anchorGrid(*msg, now);
    grid_.newest_k = std::max(grid_.newest_k, static_cast<int64_t>(msg->k));
    if (msg->k > grid_.state_k) {
      grid_.state_k = msg->k;
      grid_.state = x;
    }
  }
  state_arrived_.notify_all();
}

void ActuatorNode::anchorGrid(const ncs_compensation::Measurement& msg, const ros::Time& now) {
  // A new plant session (first start or restart): anchor the grid on its exact stamps and forget
  // everything computed for the previous run.
  grid_.anchored = true;
  grid_.session = msg.plant_session;
  grid_.t0 = msg.sample_stamp - ros::Duration(static_cast<double>(msg.k) * period_s_);
  grid_.next_k = msg.k;
  grid_.newest_k = msg.k;
  grid_.state_k = std::numeric_limits<int64_t>::min();
  ++grid_.sessions;
  buffer_.resetForPlantSession(grid_.session);
  output_.reset(now.toSec());  // the restarted plant starts at rest, without our last command
  ROS_INFO("%s: plant session %lu, grid anchored at k = %ld", name().c_str(),
           static_cast<unsigned long>(grid_.session), static_cast<long>(msg.k));
}

void ActuatorNode::onControl(const ncs_compensation::ControlPacket::ConstPtr& msg) {
  ControlPacket packet = fromMsg(*msg, scenario_.plant.inputSize(), scenario_.horizon);
  packet.stamp = checkSampleStamp(msg->sample_stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  // The newest instant that has begun: a packet from a later sample cannot be genuine. The
  // plant's own measurement of k proves that k has begun even where this node's clock has not
  // reached t_k yet (under sim time each process sees /clock a little later or earlier).
  const int64_t current_k =
      grid_.anchored
          ? std::max(
                grid_.newest_k,
                static_cast<int64_t>(std::floor((ros::Time::now() - grid_.t0).toSec() / period_s_)))
          : packet.source_k;
  const AcceptResult r = buffer_.accept(packet, current_k);
  if (r.accepted) controller_session_ = packet.controller_session;
  receipts_pub_.publish(receiptMsg("control", msg->controller_session, msg->sequence, msg->source_k,
                                   r.accepted ? "accepted" : toString(r.reason)));
  if (!options_.apply_on_arrival || !r.accepted || !grid_.anchored) return;
  // The co-located delay-free reference: U(s|s) acts from its arrival; the computation and
  // transport time since t_s is its only delay, measured here.
  const ros::Time now = ros::Time::now();
  const double delay_s = (now - msg->sample_stamp).toSec();
  arrivals_.delay_sum_s += delay_s;
  arrivals_.delay_max_s = std::max(arrivals_.delay_max_s, delay_s);
  ++arrivals_.applied;
  arrivals_.last = now;
  AppliedControl a;
  a.k = packet.source_k;
  a.u = packet.u.col(0);
  a.age = 0;
  a.source_k = packet.source_k;
  output(a, now);
}

void ActuatorNode::tickLoop() {
  promoteToRealtime("actuator tick");
  while (!stopping()) {
    const std::optional<Instant> next = nextInstant();
    if (!next) {  // no plant yet, or it stopped: wait for it
      ros::WallDuration(wallSlice(period_s_ / 4, 0.01)).sleep();
      continue;
    }
    if (!sleepUntil(next->at, [this] { return stopping(); })) break;
    awaitState(next->k);
    tick(next->k, ros::Time::now());
  }
}

bool ActuatorNode::plantAlive(const ros::Time& now) const {
  return grid_.anchored &&
         (now - grid_.last_receipt).toSec() < options_.plant_silence_periods * period_s_;
}

std::optional<ActuatorNode::Instant> ActuatorNode::nextInstant() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!plantAlive(ros::Time::now())) {
    onPlantSilent();
    return std::nullopt;
  }
  counters_.silence_command_sent = false;
  return Instant{grid_.next_k,
                 gridInstant(grid_.t0, period_s_, grid_.next_k, scenario_.actuator_phase)};
}

void ActuatorNode::onPlantSilent() {
  // The plant's sensor went silent: no instant to apply, but a real plant must not keep the last
  // command forever either.
  if (!grid_.anchored || !options_.command_output || options_.output.hold_timeout_s == 0 ||
      counters_.silence_command_sent) {
    return;
  }
  publishCommand(options_.output.safe_command);
  counters_.silence_command_sent = true;
  ++counters_.plant_silent_commands;
  ROS_WARN("%s: no sample from the plant for %g periods: safe command output", name().c_str(),
           options_.plant_silence_periods);
}

void ActuatorNode::awaitState(int64_t k) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (options_.output.fallback != FallbackMode::kLocalFeedback) return;
  const ros::Time deadline = ros::Time::now() + ros::Duration(state_wait_s_);
  if (!output_.fallbackDue(ros::Time::now().toSec())) return;
  // Not a callback: the measurement's callback runs on the loop queue's thread (or, composed, on
  // the sensor's sampling thread), which this wait lets take the lock.
  while (grid_.state_k < k && grid_.next_k == k && !stopping()) {
    const double left_s = (deadline - ros::Time::now()).toSec();
    if (left_s <= 0) return;
    state_arrived_.wait_for(lock, std::chrono::duration<double>(wallSlice(left_s, left_s)));
  }
}

void ActuatorNode::tick(int64_t k, const ros::Time& now) {
  // Before the lock, so that it ends after it: the plant's callback for the applied value runs on
  // this thread once the actuator's lock is released (in a nodelet manager: no wake-up).
  LoopQueueGroup::InlineScope inline_callbacks(loopGroup());
  std::lock_guard<std::mutex> lock(mutex_);
  if (!grid_.anchored || k != grid_.next_k) return;  // re-anchored meanwhile (plant restart)
  grid_.next_k = k + 1;
  if (now >= gridInstant(grid_.t0, period_s_, k + 1)) return tickLate(k, now);
  if (options_.apply_on_arrival) return tickOnArrivalWatch(k, now);
  tickBuffer(k, now);
}

void ActuatorNode::tickLate(int64_t k, const ros::Time& now) {
  // The plant has already stepped past instant k: it held its input (a deadline miss it counts).
  // Applying k now would pick from a buffer that may hold a packet newer than k, so the instant
  // is only reported, flagged, with the value the plant kept: the one output last.
  ++counters_.ticks_late;
  AppliedControl missed;
  missed.k = k;
  missed.held = true;
  const bool output_before = output_.lastOutput().size() > 0;
  missed.u = output_before ? output_.lastOutput() : buffer_.lastApplied();
  if (output_before) buffer_.recordOutput(k, output_.lastOutput());
  auto msg = boost::make_shared<ncs_compensation::AppliedControl>(
      toMsg(missed, grid_.session, controller_session_, true, now));
  msg->safe_state = output_before && output_.lastSource() == OutputSource::kSafeCommand;
  msg->fallback =
      static_cast<uint8_t>(output_before ? output_.lastSource() : OutputSource::kBuffer);
  applied_pub_.publish(boost::shared_ptr<const ncs_compensation::AppliedControl>(msg));
}

void ActuatorNode::tickOnArrivalWatch(int64_t k, const ros::Time& now) {
  // Packets act on arrival; the tick only watches for the fallback.
  const double since_s = arrivals_.last.isZero() ? std::numeric_limits<double>::infinity()
                                                 : (now - arrivals_.last).toSec();
  if (options_.output.hold_timeout_s == 0 || since_s < options_.output.hold_timeout_s) return;
  AppliedControl watch;
  watch.k = k;
  watch.u = buffer_.lastApplied();
  watch.held = true;
  output(watch, now);
}

void ActuatorNode::tickBuffer(int64_t k, const ros::Time& now) {
  output(buffer_.apply(k), now);
}

const Eigen::VectorXd* ActuatorNode::fallbackState(int64_t k, Eigen::VectorXd* X) const {
  if (options_.output.fallback != FallbackMode::kLocalFeedback || grid_.state_k != k)
    return nullptr;
  *X = scenario_.modelState(grid_.state, output_.lastOutput());  // [x; u(k−1)] when augmented
  return X;
}

void ActuatorNode::output(AppliedControl applied, const ros::Time& now) {
  Eigen::VectorXd X;
  const OutputDecision d = output_.decide(applied, now.toSec(), fallbackState(applied.k, &X));
  if (d.entered_fallback || d.left_fallback) requestDiagnostics();  // ERROR / OK at once
  if (d.entered_fallback) {
    ROS_WARN("%s: no packet with age <= H applied for %.3f s: fallback %s from k = %ld",
             name().c_str(), options_.output.hold_timeout_s, toString(options_.output.fallback),
             static_cast<long>(applied.k));
  } else if (d.left_fallback) {
    ROS_INFO("%s: fresh packet (age %ld) at k = %ld: fallback ended", name().c_str(),
             static_cast<long>(applied.age), static_cast<long>(applied.k));
  }
  if (d.state_missing) {
    ROS_WARN_THROTTLE(1.0, "%s: local_feedback: no measurement of k = %ld in time: %s",
                      name().c_str(), static_cast<long>(applied.k),
                      d.safe_state ? "safe command" : "the last value held");
  }
  applied.u = d.u;
  buffer_.recordOutput(applied.k, d.u);
  noteApplied(applied);
  // By pointer: in one nodelet manager the plant gets it without serialization.
  auto msg = boost::make_shared<ncs_compensation::AppliedControl>(
      toMsg(applied, grid_.session, controller_session_, false, now));
  msg->clipped = d.clipped;
  msg->safe_state = d.safe_state;
  msg->fallback = static_cast<uint8_t>(d.source);
  if (options_.command_output) publishCommand(d.u);
  applied_pub_.publish(boost::shared_ptr<const ncs_compensation::AppliedControl>(msg));
}

void ActuatorNode::publishCommand(const Eigen::VectorXd& u) {
  if (command_.shut_down) return;  // the shutdown command was the last
  auto command = boost::make_shared<std_msgs::Float64MultiArray>();
  command->data = toStd(u);
  command_pub_.publish(boost::shared_ptr<const std_msgs::Float64MultiArray>(command));
}

void ActuatorNode::watchCommandTopic() {
  const uint32_t subscribers = command_pub_.getNumSubscribers();  // roscpp's lock, not ours
  std::lock_guard<std::mutex> lock(mutex_);
  if (!command_.watch.update(subscribers, ros::WallTime::now().toSec())) return;
  if (command_.watch.lost()) {
    ROS_ERROR("%s: %s has had no subscriber for %.1f s: the plant no longer takes the command",
              name().c_str(), command_pub_.getTopic().c_str(), command_.watch.timeoutS());
  } else {
    ROS_INFO("%s: %s has a subscriber again", name().c_str(), command_pub_.getTopic().c_str());
  }
  requestDiagnostics();
}

void ActuatorNode::publishFinal() {
  command_watch_timer_.stop();
  bool sent = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (options_.command_output && options_.command_on_shutdown && !command_.shut_down) {
      if (ros::ok()) {
        publishCommand(options_.output.safe_command);
        sent = true;
        ROS_INFO("%s: stopping: safe command output (command_on_shutdown)", name().c_str());
      } else {
        ROS_WARN("%s: stopping after ROS shut down: the safe command could not be output",
                 name().c_str());
      }
    }
    command_.shut_down = true;
  }
  if (sent && command_pub_.getNumSubscribers() > 0) ros::WallDuration(kShutdownFlushS).sleep();
}

}  // namespace ncs
