/**
 * @file scenario.h
 * @brief A complete experiment description, loaded and validated from YAML.
 *
 * config/paper_scenario.yaml is the documented example and the parameter manual; every key is
 * described there with meaning, unit, range and default.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "ncs_compensation/estimation/steady_state_kalman.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/model/plant_model.h"
#include "ncs_compensation/model/predictor.h"
#include "ncs_compensation/model/setpoint_schedule.h"

namespace ncs {

class YamlReader;

/// The scenario's `estimator:` block (issue 26; config/paper_scenario.yaml is its manual): p
/// measured entries y = C x + v of the physical state x, and the filter's noise levels.
struct EstimatorOptions {
  Eigen::MatrixXd C;  ///< p×n on the physical state x (n = Scenario::measuredStates())
  Eigen::MatrixXd W;  ///< n×n process covariance per sample, the state's units squared
  Eigen::MatrixXd V;  ///< p×p measurement covariance, the measured units squared
  bool enabled() const { return C.size() > 0; }
};

struct Scenario {
  std::string name;    ///< free text, written into summary.md
  std::string source;  ///< file it was read from
  /// The scenario's file, against whose folder a relative `controller.K: {file: ...}` resolves:
  /// the key `source_file` when given (the launch files set it, `scenario/source_file`, when they
  /// load the scenario onto the parameter server), else the file read (YamlReader::file()); empty
  /// when read from the parameter server without it, or from text.
  std::string source_file;
  double sampling_period_s = 0.5;  ///< T > 0
  double actuator_phase = 0.5;     ///< θ in (0, 1): the actuator applies U(k) at t_k + θT
  int64_t steps = 200;             ///< N > 0 logged samples k = 0..N−1
  int64_t warmup_steps = 4;        ///< W ≥ H + 1
  uint64_t seed = 1;               ///< seed of the age sequence
  /// The discrete model of eq. (1) the controller, the simulators and the stability test use.
  /// For `plant.continuous` it is derived for T and θ (docs/lab_model.md): ZOH for θ = 0, else
  /// the augmented pair on X = [x; U(k−1)] with C = [C 0], D = [D; 0], E1 = [E1 0], E2 = E2.
  PlantMatrices plant;
  /// The plant as written when it is given as `plant.continuous` (A, B continuous; C, D, E1, E2 on
  /// the physical state x); A is empty for a discrete scenario.
  PlantMatrices continuous;
  UncertaintyOptions uncertainty;
  Eigen::MatrixXd K;        ///< q×n state feedback on the model state (resolved)
  Eigen::MatrixXd K_given;  ///< K as written: q×n, or q×(n+q) on the augmented state
  /// K_fb of the actuator's local_feedback fallback, u = −K_fb X(k) on the plant host without the
  /// network (config/actuator.yaml `fallback`), on the model state like K (resolved).
  Eigen::MatrixXd fallback_K;
  Eigen::MatrixXd fallback_K_given;  ///< controller.fallback_K as written (absent: K_given)
  bool fallback_K_is_K = true;       ///< controller.fallback_K absent: K_fb = K
  bool feedforward_auto = true;      ///< N = unit DC gain (computeFeedforward)
  Eigen::MatrixXd N;                 ///< q×p feed-forward gain (resolved when auto)
  int m = 3;                         ///< largest age under normal network conditions
  int horizon = 3;                   ///< H ≥ m: packet length − 1
  MarkovChain age_chain;             ///< P^r over ages, eq. (6)
  int initial_age_index = -1;        ///< index into age_chain.states(); −1 = stationary draw
  SetpointSchedule setpoint;
  /// State impulses (key `disturbances`, default none) on the model state: a measured-state
  /// impulse is padded with zeros on an augmented model. Applied by the offline simulator and
  /// ncs_plant's PlantSimulator alike; sensor_node (a real plant) refuses them.
  std::vector<Disturbance> disturbances;
  /// The steady-state Kalman filter on the plant host (key `estimator`, default none: the whole
  /// state x is measured, as in the paper).
  EstimatorOptions estimator;
  /// Operating point (key `operating_point`, default zeros), physical units: the linearization
  /// the model (A, B, C, K, N) is about. x_op on the measured state (n entries), u_op q entries.
  /// Topics, set-points, limits and results are physical; the prediction works on deviations.
  Eigen::VectorXd x_op;
  Eigen::VectorXd u_op;  ///< q entries; the actuator's default safe_command and bumpless start

  bool isContinuous() const { return continuous.A.size() > 0; }
  /// True when the model state is the augmented X = [x; U(k−1)] (continuous plant, θ > 0).
  bool isAugmented() const { return isContinuous() && plant.stateSize() != continuous.stateSize(); }
  /// Size of the measured state x (the Measurement's x): n, also when the model is augmented.
  int measuredStates() const { return isContinuous() ? continuous.stateSize() : plant.stateSize(); }
  /// The model state from a measurement: x, or [x; u_prev] when augmented (u_prev empty: at rest,
  /// u_op).
  Eigen::VectorXd modelState(const Eigen::VectorXd& x, const Eigen::VectorXd& u_prev) const;
  /// True when operating_point has a non-zero entry.
  bool hasOperatingPoint() const;
  /// X_op on the model state: x_op, or [x_op; u_op] when augmented (zeros when not given).
  Eigen::VectorXd modelOperatingPoint() const;
  /// u_op (zeros when not given), q entries.
  Eigen::VectorXd operatingInput() const;
  /**
   * @brief Sets T; a continuous plant is discretized again for it (and N = auto recomputed).
   * @throws ConfigError naming @p where when T ≤ 0 or the model cannot be derived.
   */
  void setSamplingPeriod(double period_s, const std::string& where);
  /**
   * @brief Derives the model the loop uses from what was given, for the current T and θ: a
   *        continuous plant is discretized (ZOH, or the augmented pair for θ > 0), K_given and
   *        fallback_K_given become K and fallback_K on the model state, and N = auto follows K
   *        (@p where names it in an error).
   */
  void resolveModel(const std::string& where);

  bool hasEstimator() const { return estimator.enabled(); }
  /**
   * @brief The filter's model for the current T and θ: the model (A, B) for a discrete plant or
   *        θ = 0; for the augmented model X = [x; U(k−1)] its x rows, A = Φ, B = Γ0 and
   *        B_delayed = Γ1 (u(k−1) is known, only x is estimated); C, W, V from `estimator`.
   *        Empty matrices without an estimator.
   */
  KalmanModel kalmanModel() const;

  PlantModel plantModel() const;
  Predictor predictor() const;
  LoopOptions loopOptions() const { return LoopOptions{steps, warmup_steps, disturbances}; }
  /// Seeded age sequence r_k for k = −W..N−1 drawn from the age chain.
  std::vector<int64_t> sampleAges(uint64_t seed) const;
};

/// Loads and validates a scenario; throws ConfigError naming file, key, value and rule.
Scenario loadScenario(const std::string& path);
/// Same, from an already parsed document (used by tests and by the nodes' parameter adapters).
Scenario parseScenario(const YamlReader& root);

}  // namespace ncs
