#include "ncs_compensation/ros/loop_node/loop_node_base.h"

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <chrono>
#include <cstdio>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_queue_group.h"

namespace ncs {
namespace {

using diagnostic_msgs::DiagnosticStatus;

bool matches(const std::string& name, const std::vector<std::string>& patterns) {
  for (const std::string& p : patterns) {
    if (name == p) return true;
    if (!p.empty() && p.back() == '_' && name.compare(0, p.size(), p) == 0) return true;
  }
  return false;
}

double fractionIn(const YamlReader& r, const std::string& key, double fallback, double low) {
  const double v = r.getDouble(key, fallback);
  if (!(v >= low && v <= 1.0)) {
    throw ConfigError(r.where(key), std::to_string(v),
                      "must be in [" + std::to_string(low) + ", 1]");
  }
  return v;
}

std::string formatRate(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

}  // namespace

const std::vector<std::string>& diagnosticThresholdKeys() {
  static const std::vector<std::string> keys = {"period_s", "drop_warn_fraction",
                                                "drop_error_fraction", "miss_warn_fraction",
                                                "miss_error_fraction"};
  return keys;
}

YamlReader diagnosticsBlock(const YamlReader& params) {
  if (!params.has("diagnostics"))
    return YamlReader(YAML::Node(YAML::NodeType::Map), params.where("diagnostics"));
  return params.child("diagnostics");
}

DiagnosticThresholds parseDiagnosticThresholds(const YamlReader& params,
                                               const std::vector<std::string>& node_keys) {
  const YamlReader r = diagnosticsBlock(params);
  std::vector<std::string> known = diagnosticThresholdKeys();
  known.insert(known.end(), node_keys.begin(), node_keys.end());
  r.rejectUnknownKeys(known);
  DiagnosticThresholds t;
  t.period_s = r.getDouble("period_s", t.period_s);
  if (!(t.period_s >= 0.05 && t.period_s <= 60.0)) {
    throw ConfigError(r.where("period_s"), std::to_string(t.period_s), "must be in [0.05, 60] s");
  }
  t.drop_warn_fraction = fractionIn(r, "drop_warn_fraction", t.drop_warn_fraction, 0.0);
  t.drop_error_fraction =
      fractionIn(r, "drop_error_fraction", t.drop_error_fraction, t.drop_warn_fraction);
  t.miss_warn_fraction = fractionIn(r, "miss_warn_fraction", t.miss_warn_fraction, 0.0);
  t.miss_error_fraction =
      fractionIn(r, "miss_error_fraction", t.miss_error_fraction, t.miss_warn_fraction);
  return t;
}

LoopNodeBase::LoopNodeBase(ros::NodeHandle nh, ros::NodeHandle private_nh,
                           const LoopNodeTraits& traits, const DiagnosticSpec& spec,
                           const DiagnosticThresholds& thresholds)
    : nh_(nh),
      private_nh_(private_nh),
      traits_(traits),
      spec_(spec),
      thresholds_(thresholds),
      name_(private_nh.getNamespace()),
      updater_(nh, private_nh, name_) {
  if (traits_.loop_queue) {
    // One thread per loop namespace and process: in a nodelet manager the loop's nodes share it.
    queue_group_ = LoopQueueGroup::of(nh_.getNamespace());
    loop_queue_ = queue_group_->makeQueue();
  }
  if (traits_.counters)
    counters_pub_ = private_nh_.advertise<ncs_compensation::Counters>("counters", 1, true);
  updater_.setHardwareID("none");  // a software node: no device to name
  updater_.add("loop", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { diagnose(s); });
}

LoopNodeBase::~LoopNodeBase() {
  stop();
}

ros::CallbackQueue* LoopNodeBase::loopQueue() {
  return loop_queue_.get();
}

bool LoopNodeBase::stopping() const {
  return stop_ || stopRequested();
}

void LoopNodeBase::startThread(std::function<void()> body) {
  // An exception must not terminate the process from a thread: it ends the node, spin() rethrows
  // it to runNode (exit code and message as before), a nodelet logs it.
  threads_.emplace_back([this, body = std::move(body)] {
    try {
      body();
    } catch (const std::exception& e) {
      {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
      if (!own_spinner_) ROS_ERROR("%s: %s; the node stops", name_.c_str(), e.what());
      finished_ = true;
    }
  });
}

void LoopNodeBase::start(bool own_spinner) {
  if (started_.exchange(true)) return;
  if (queue_group_) queue_group_->serve(loop_queue_);
  own_spinner_ = own_spinner;
  if (own_spinner) {
    spinner_ = std::make_unique<ros::AsyncSpinner>(traits_.spinner_threads);
    spinner_->start();
  }
  startThreads();
  if (traits_.counters) {
    counters_timer_ = nh_.createWallTimer(
        ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishCounters(); });
  }
  last_time_ = ros::WallTime::now();
  diag_thread_ = std::thread([this] { diagnosticsLoop(); });
}

void LoopNodeBase::spin() {
  start(true);
  while (!stopping() && !finished_) ros::WallDuration(kStopPollS).sleep();
  stop();
  std::lock_guard<std::mutex> lock(error_mutex_);
  if (error_) std::rethrow_exception(error_);
}

void LoopNodeBase::stop() {
  std::lock_guard<std::mutex> lock(stop_mutex_);
  if (!started_ || stop_.exchange(true)) return;
  wakeThreads();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  if (queue_group_) queue_group_->leave(loop_queue_.get());
  publishFinal();  // nothing of the node's threads or loop callbacks can follow it
  counters_timer_.stop();
  {
    std::lock_guard<std::mutex> diag_lock(diag_mutex_);
    diag_wake_.notify_all();
  }
  if (diag_thread_.joinable()) diag_thread_.join();
  if (traits_.counters) publishCounters();
  spinner_.reset();
}

void LoopNodeBase::publishCounters() {
  if (!traits_.counters) return;
  const CounterSnapshot s = snapshot();  // the node's lock is released here
  counters_pub_.publish(countersMsg(name_, s.session, s.values));
}

void LoopNodeBase::requestDiagnostics() {
  {
    std::lock_guard<std::mutex> lock(diag_mutex_);
    diag_requested_ = true;
  }
  diag_wake_.notify_one();
}

void LoopNodeBase::diagnosticsLoop() {
  std::unique_lock<std::mutex> lock(diag_mutex_);
  while (!stopping()) {
    diag_wake_.wait_for(lock, std::chrono::duration<double>(thresholds_.period_s),
                        [this] { return diag_requested_ || stopping(); });
    if (stopping()) break;
    diag_requested_ = false;
    lock.unlock();
    updater_.force_update();  // the status callback takes the node's lock: not under ours
    lock.lock();
  }
}

void LoopNodeBase::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const CounterSnapshot s = snapshot();
  const ros::WallTime now = ros::WallTime::now();
  const double dt = std::max(1e-9, (now - last_time_).toSec());
  uint64_t traffic = 0, drops = 0, instants = 0, misses = 0;
  std::string drop_names;
  status.summary(DiagnosticStatus::OK, "running");
  for (const auto& c : s.values) {
    const auto it = last_values_.find(c.first);
    const uint64_t delta =
        it == last_values_.end() || c.second < it->second ? c.second : c.second - it->second;
    status.add(c.first, c.second);
    if (delta > 0) status.add(c.first + " /s", formatRate(static_cast<double>(delta) / dt));
    if (matches(c.first, spec_.traffic)) traffic += delta;
    if (matches(c.first, spec_.instants)) instants += delta;
    if (matches(c.first, spec_.misses)) misses += delta;
    if (matches(c.first, spec_.drops)) {
      drops += delta;
      if (delta > 0) drop_names += (drop_names.empty() ? "" : ", ") + c.first;
    }
    last_values_[c.first] = c.second;
  }
  last_time_ = now;
  status.add("window s", formatRate(dt));
  if (traffic > 0) {
    const double f = static_cast<double>(drops) / static_cast<double>(traffic);
    status.add("drop fraction", formatRate(f));
    if (f > thresholds_.drop_error_fraction) {
      status.mergeSummary(DiagnosticStatus::ERROR,
                          "drops " + formatRate(f) + " (" + drop_names + ")");
    } else if (f > thresholds_.drop_warn_fraction) {
      status.mergeSummary(DiagnosticStatus::WARN,
                          "drops " + formatRate(f) + " (" + drop_names + ")");
    }
  }
  if (instants > 0) {
    const double f = static_cast<double>(misses) / static_cast<double>(instants);
    status.add("deadline miss fraction", formatRate(f));
    if (f > thresholds_.miss_error_fraction) {
      status.mergeSummary(DiagnosticStatus::ERROR, "deadline misses " + formatRate(f));
    } else if (f > thresholds_.miss_warn_fraction) {
      status.mergeSummary(DiagnosticStatus::WARN, "deadline misses " + formatRate(f));
    }
  }
  assess(status);
}

}  // namespace ncs
