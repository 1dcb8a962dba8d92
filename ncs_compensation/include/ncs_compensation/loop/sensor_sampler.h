/**
 * @file sensor_sampler.h
 * @brief The sensor node's ROS-free core: the state map from a foreign plant's message to X(k),
 *        the staleness rule of the sample taken at t_k, and u(k−1) from the actuator's values.
 *
 * The paper's sensor (§3.1) samples X(k) at t_k = t_0 + kT and stamps it with k. A lab plant
 * publishes its state on its own schedule (sensor_msgs/JointState or std_msgs/Float64MultiArray);
 * at t_k the sensor takes the newest input received, refuses it when it is older than
 * `max_input_age_s` (no measurement for k: never a made-up state) and sends X(k) with
 * u_prev = the value the actuator output for k − 1. Parameters: config/sensor.yaml.
 */
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ncs {

class YamlReader;

enum class SensorInputType { kJointState, kFloat64MultiArray };

/// One entry of X in the model's order, read from a JointState: `joint/field`.
struct JointField {
  enum Field { kPosition = 0, kVelocity, kEffort };
  std::string joint;
  Field field = kPosition;
};

/// Private parameters of the sensor node (config/sensor.yaml).
struct SensorOptions {
  SensorInputType input_type = SensorInputType::kJointState;
  std::vector<JointField> state;       ///< joint_state: the n entries of X, model order
  std::vector<int64_t> indices;        ///< float64_multi_array: the n indices into `data`
  double max_input_age_s = 0.02;       ///< an input older than this at t_k is refused, s (> 0)
  double start_delay_s = 1.0;          ///< wait after the connections are up, s (>= 0)
  double connection_timeout_s = 30.0;  ///< give up waiting for subscribers after this long, s
  int expected_subscribers = 2;        ///< subscribers of `measurement` to wait for (>= 0)
};

/**
 * @brief Reads and validates the options for a model with @p states entries in X, or, with
 *        @p measured_entries (the scenario has an estimator), for its p measured entries.
 * @throws ConfigError naming the parameter, the value and the rule (unknown input_type, a `state`
 *         entry not `joint/position|velocity|effort`, a count other than n (p), a negative index)
 */
SensorOptions parseSensorOptions(const YamlReader& r, int states, bool measured_entries = false);

/// Why an input message was dropped (counted as `input_dropped_<reason>`).
enum class InputDrop { kUnknownJoint = 0, kWrongCount, kNonFinite, kCount };
const char* toString(InputDrop reason);

/// Why an actuator value was not taken as u(k) (counted as `applied_<reason>`).
enum class AppliedDrop { kStale = 0, kDuplicate, kMalformed, kFuture, kCount };
const char* toString(AppliedDrop reason);

/// A JointState without ROS: name[i] goes with position[i], velocity[i], effort[i].
struct JointStateView {
  const std::vector<std::string>* name = nullptr;
  std::array<const std::vector<double>*, 3> fields{};  ///< position, velocity, effort
};

/// What the sensor takes at t_k.
struct SensorTake {
  std::optional<Eigen::VectorXd> x;    ///< empty: no fresh input (stale or none yet)
  bool stale_episode_started = false;  ///< first refused sample after a fresh one (warn once)
  double input_age_s = -1;             ///< age of the newest input at t_k (−1: none yet)
};

/// The input u(k−1) the sensor reports with X(k).
struct PrevInput {
  Eigen::VectorXd u;
  bool deadline_miss =
      false;  ///< the actuator's value for k−1 is missing: the last one is reported
};

class SensorSampler {
 public:
  SensorSampler(SensorOptions options, int states, int inputs);

  /// X from a JointState, or empty with the drop counted (and @p reason set).
  std::optional<Eigen::VectorXd> fromJointState(const JointStateView& msg,
                                                InputDrop* reason = nullptr);
  /// X from a Float64MultiArray's data, or empty with the drop counted.
  std::optional<Eigen::VectorXd> fromArray(const std::vector<double>& data,
                                           InputDrop* reason = nullptr);
  /// Keeps @p x received at @p receipt_s (seconds, the sensor's clock) as the newest input.
  void offer(const Eigen::VectorXd& x, double receipt_s);
  /// The sample for instant t_k = @p t_k_s: the newest input when at most max_input_age_s old.
  SensorTake take(double t_k_s);

  /// The actuator's value for @p k; @p current_k is the newest instant sampled so far.
  bool recordApplied(int64_t k, const Eigen::VectorXd& u, int64_t current_k);
  /// u(k−1) for the sample of @p k, then forgets values up to k − 1.
  PrevInput prevInput(int64_t k);

  /// Every counter: inputs, input_dropped_<reason>, samples, stale_input, applied_<reason>, ...
  std::vector<std::pair<std::string, uint64_t>> counters() const;
  uint64_t staleInputs() const { return stale_input_; }
  const SensorOptions& options() const { return options_; }

 private:
  SensorOptions options_;
  int states_;
  std::optional<Eigen::VectorXd> newest_;
  double newest_receipt_s_ = 0;
  bool in_stale_episode_ = false;
  std::map<int64_t, Eigen::VectorXd> applied_;
  Eigen::VectorXd last_u_;
  uint64_t inputs_ = 0, samples_ = 0, stale_input_ = 0, applied_received_ = 0, prev_missing_ = 0;
  std::array<uint64_t, static_cast<size_t>(InputDrop::kCount)> input_dropped_{};
  std::array<uint64_t, static_cast<size_t>(AppliedDrop::kCount)> applied_dropped_{};
};

}  // namespace ncs
