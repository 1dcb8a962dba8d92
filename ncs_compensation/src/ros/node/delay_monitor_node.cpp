#include "ncs_compensation/ros/node/delay_monitor_node.h"

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cmath>

#include "ncs_compensation/DelayChainEstimate.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {

namespace {

template <class Vector>
void rowMajor(const Eigen::MatrixXd& m, Vector* out) {
  out->clear();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out->push_back(m(i, j));
  }
}

MarkovChain chainOf(const ChainEstimate& e) {
  return MarkovChain(std::vector<int>(e.states.begin(), e.states.end()), e.P, "live estimate");
}

}  // namespace

DelayMonitorNode::DelayMonitorNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    // No loop queue: the monitor is no part of the loop and runs at normal priority.
    : LoopNodeBase(nh, private_nh, LoopNodeTraits{1, false, true}, DiagnosticSpec{},
                   parseDiagnosticThresholds(privateParams(private_nh))),
      scenario_(parseScenario(paramsAsYaml(nh, "scenario", true))),
      config_(parseMonitorConfig(privateParams(private_nh_), scenario_.age_chain,
                                 scenario_.sampling_period_s)),
      model_(scenario_.plant, scenario_.K, scenario_.m,
             config_.actuator_mode == ActuatorMode::kConsistent ? Formulation::kConsistent
                                                                : Formulation::kDerived,
             "scenario"),
      monitor_(std::make_unique<DelayMonitor>(config_.monitor)) {
  estimate_pub_ = private_nh_.advertise<ncs_compensation::DelayChainEstimate>("estimate", 10, true);
  applied_sub_ = nh_.subscribe("actuator/applied", 1000, &DelayMonitorNode::onApplied, this);
  receipts_sub_ = nh_.subscribe("actuator/receipts", 1000, &DelayMonitorNode::onReceipt, this);
  publish_timer_ = nh_.createWallTimer(ros::WallDuration(config_.publish_period_s),
                                       [this](const ros::WallTimerEvent&) { publish(); });
  const DelayMonitorOptions& o = config_.monitor;
  ROS_INFO(
      "%s: window %lld samples, test every %lld, alpha %.3g per test (%.3g false alarms/h), %d "
      "ages, stability of the %s loop",
      name().c_str(), static_cast<long long>(o.window_samples),
      static_cast<long long>(o.test_every_samples), alphaPerTest(o), o.false_alarms_per_hour,
      o.reference.size(), toString(config_.actuator_mode));
}

DelayMonitorNode::~DelayMonitorNode() {
  stop();
}

void DelayMonitorNode::startThreads() {
  startThread([this] { stabilityLoop(); });
}

void DelayMonitorNode::wakeThreads() {
  std::lock_guard<std::mutex> lock(mutex_);
  wake_.notify_all();
}

CounterSnapshot DelayMonitorNode::snapshot() {
  std::lock_guard<std::mutex> lock(mutex_);
  const AgeWindowCounters& c = monitor_->window().counters();
  return {plant_session_.value_or(0),
          {{"samples", static_cast<uint64_t>(c.samples)},
           {"no_packet", static_cast<uint64_t>(c.no_packet)},
           {"censored", static_cast<uint64_t>(c.censored)},
           {"gaps", static_cast<uint64_t>(c.gaps)},
           {"tests", static_cast<uint64_t>(monitor_->tests())},
           {"alarms", static_cast<uint64_t>(monitor_->alarms())},
           {"plant_sessions", static_cast<uint64_t>(sessions_)},
           {"receipts_accepted", static_cast<uint64_t>(receipts_accepted_)},
           {"receipts_dropped", static_cast<uint64_t>(receipts_dropped_)}}};
}

void DelayMonitorNode::onApplied(const ncs_compensation::AppliedControl::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (plant_session_ && *plant_session_ != msg->plant_session) {
    // Another plant run: its k starts again, and its network may be another one.
    monitor_ = std::make_unique<DelayMonitor>(config_.monitor);
    shown_test_.reset();
  }
  if (!plant_session_ || *plant_session_ != msg->plant_session) ++sessions_;
  plant_session_ = msg->plant_session;
  const auto test = monitor_->add(msg->k, msg->age);
  if (test && test->alarm && !(shown_test_ && shown_test_->alarm)) {
    ROS_WARN(
        "%s: the age chain changed at about k = %lld: G = %.4g on %d dof, p = %.3g < alpha = %.3g",
        name().c_str(), static_cast<long long>(msg->k), test->statistic, test->dof, test->p_value,
        monitor_->alpha());
  }
  if (test) shown_test_ = test;
}

void DelayMonitorNode::onReceipt(const ncs_compensation::PacketReceipt::ConstPtr& msg) {
  if (msg->stream != "control") return;
  std::lock_guard<std::mutex> lock(mutex_);
  ++(msg->verdict == "accepted" ? receipts_accepted_ : receipts_dropped_);
}

void DelayMonitorNode::publish() {
  ncs_compensation::DelayChainEstimate m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const AgeWindow& w = monitor_->window();
    if (w.empty()) return;
    const ChainEstimate e = monitor_->estimate();
    const HorizonAdvice advice = monitor_->advice(e);
    m.header.stamp = ros::Time::now();
    m.k_first = w.firstK();
    m.k_last = w.lastK();
    m.states = e.states;
    rowMajor(e.P, &m.transition_matrix);
    rowMajor(e.ci_lower, &m.ci_lower);
    rowMajor(e.ci_upper, &m.ci_upper);
    rowMajor(w.counts(), &m.counts);
    m.confidence = config_.monitor.confidence;
    m.stationary.assign(e.stationary.data(), e.stationary.data() + e.stationary.size());
    m.transitions = e.transitions;
    m.censored_in_window = w.censoredInWindow();
    m.alpha = monitor_->alpha();
    if (shown_test_) {
      m.tested = true;
      m.statistic = shown_test_->statistic;
      m.dof = shown_test_->dof;
      m.p_value = shown_test_->p_value;
      m.threshold = shown_test_->dof > 0 ? monitor_->threshold(shown_test_->dof) : 0.0;
      m.alarm = shown_test_->alarm;
    }
    m.tests = monitor_->tests();
    m.alarms = monitor_->alarms();
    for (const HoldProbability& row : advice.table) {
      m.p_held.push_back(row.p_held);
      m.p_held_exact.push_back(row.exact);
    }
    m.hold_target = advice.hold_target;
    m.advised_horizon = advice.smallest_h;
    m.stability_known = ms_radius_.has_value();
    m.ms_radius = ms_radius_.value_or(std::nan(""));
    m.ms_margin = 1.0 - m.ms_radius;
    m.horizon_configured = scenario_.horizon;
    const AgeWindowCounters& c = w.counters();
    m.samples = c.samples;
    m.no_packet = c.no_packet;
    m.not_a_state = c.not_a_state;
    m.censored = c.censored;
    m.gaps = c.gaps;
    m.missing = c.missing;
    m.out_of_order = c.out_of_order;
    m.receipts_accepted = receipts_accepted_;
    m.receipts_dropped = receipts_dropped_;
  }
  estimate_pub_.publish(m);
  requestDiagnostics();
}

void DelayMonitorNode::assess(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  using diagnostic_msgs::DiagnosticStatus;
  const double margin = ms_radius_ ? 1.0 - *ms_radius_ : std::nan("");
  if (ms_radius_ && margin <= 0.0) {
    status.mergeSummary(DiagnosticStatus::ERROR,
                        "the live age chain makes the loop mean-square unstable");
  } else if (shown_test_ && shown_test_->alarm) {
    status.mergeSummary(DiagnosticStatus::WARN,
                        "the network is not the configured age chain (change detected)");
  } else if (ms_radius_ && margin < config_.stability_margin_warn) {
    status.mergeSummary(DiagnosticStatus::WARN,
                        "mean-square stability margin of the live chain is small");
  } else if (!shown_test_) {
    status.mergeSummary(DiagnosticStatus::OK, "filling the window");
  } else {
    status.mergeSummary(DiagnosticStatus::OK, "the network matches the configured age chain");
  }
  const AgeWindow& w = monitor_->window();
  status.add("samples", w.counters().samples);
  status.add("transitions in window", static_cast<int64_t>(w.counts().sum()));
  if (shown_test_) {
    status.add("G", shown_test_->statistic);
    status.add("dof", shown_test_->dof);
    status.add("p value", shown_test_->p_value);
  }
  status.add("alpha per test", monitor_->alpha());
  status.add("alarming tests", monitor_->alarms());
  if (!w.empty()) {
    const HorizonAdvice advice = monitor_->advice(monitor_->estimate());
    status.add("advised horizon", advice.smallest_h);
  }
  status.add("configured horizon", scenario_.horizon);
  status.add("ms margin", margin);
  status.add("no packet", w.counters().no_packet);
  status.add("censored", w.counters().censored);
  status.add("gaps", w.counters().gaps);
  status.add("plant sessions", sessions_);
  status.add("receipts dropped", receipts_dropped_);
}

void DelayMonitorNode::stabilityLoop() {
  // Lowest share of the CPU: SCHED_OTHER at nice 10, so the test never delays a loop thread.
  sched_param param{};
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping()) {
    if (!monitor_->window().empty() && monitor_->window().counts().sum() > 0.0) {
      const MarkovChain chain = chainOf(monitor_->estimate());
      lock.unlock();
      const MeanSquareResult r = meanSquareStability(nominalModes(model_, chain), chain);
      lock.lock();
      const bool was_ok = !ms_radius_ || *ms_radius_ < 1.0 - config_.stability_margin_warn;
      ms_radius_ = r.radius;
      if (was_ok && r.radius >= 1.0 - config_.stability_margin_warn) {
        ROS_WARN("%s: mean-square margin of the live chain %.4g is under %.4g", name().c_str(),
                 1.0 - r.radius, config_.stability_margin_warn);
      }
    }
    // Until the first verdict, look again every second: the window fills well before the period.
    const double wait_s =
        ms_radius_ ? config_.stability_period_s : std::min(1.0, config_.stability_period_s);
    wake_.wait_for(lock, std::chrono::duration<double>(wait_s), [this] { return stopping(); });
  }
}

}  // namespace ncs
