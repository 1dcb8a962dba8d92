/**
 * @file loop_simulator.h
 * @brief The whole discrete loop of docs/design.md §1 for a given age sequence, without ROS.
 *
 * It is built from the same components as the nodes (Predictor, ActuatorBuffer, PlantModel), so a
 * ROS run replayed here with its logged ages must give the same trajectory to rounding.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/model/plant_model.h"
#include "ncs_compensation/model/predictor.h"
#include "ncs_compensation/model/process_noise.h"
#include "ncs_compensation/model/setpoint_schedule.h"

namespace ncs {

/// The three loops the paper compares, and the input-consistent actuator (beyond the paper).
enum class Variant {
  kDelayFree,      ///< r_k = 0: U(k) = N h(k) − K X(k)
  kUncompensated,  ///< eq. (5): U(s|s) applied with s = k − r_k
  kCompensated,    ///< eq. (9): U(k|k − r_k) from the actuator buffer
  kConsistent      ///< U(k|s) corrected for the inputs really applied (input_consistent.h)
};
/// "delay_free", "uncompensated", "compensated", "consistent".
std::string toString(Variant variant);
/// Inverse of toString(); throws ConfigError naming @p where.
Variant parseVariant(const std::string& text, const std::string& where);
/// All four, in the order results are written.
std::vector<Variant> allVariants();

struct LoopResult;
/// The results name of @p result: its name, or toString(variant) when the name is empty.
std::string loopName(const LoopResult& result);

/// One row of `<variant>/trajectory.csv`.
struct StepRecord {
  int64_t k = 0;
  Eigen::VectorXd setpoint;  ///< h(k)
  Eigen::VectorXd x;         ///< X(k), before the step
  Eigen::VectorXd y;         ///< Y(k) = C X(k)
  Eigen::VectorXd u;         ///< value applied at k
  int64_t age = 0;           ///< r_k (0 for delay_free)
  int64_t source_k = 0;      ///< s = k − r_k
  bool held = false;         ///< hold-last was used
};

/// A run: rows for k = 0..N−1 plus the actuator's counters over the whole run (warm-up included).
struct LoopResult {
  Variant variant = Variant::kCompensated;
  /// Results subdirectory and summary row name (a loop's namespace, e.g. "lab/robot1"); empty:
  /// toString(variant), the layout of the paper's three loops.
  std::string name;
  std::vector<StepRecord> rows;
  ActuatorCounters actuator;
  uint64_t deadline_misses = 0;  ///< always 0 offline; the ROS loop fills it in
  /// h during the warm-up, the first segment's predecessor in the metrics: C x_op with an
  /// operating point (SetpointSchedule::restValue()); empty: zero.
  Eigen::VectorXd rest_setpoint = {};
};

/// A state impulse (scenario key `disturbances`): X(k) += x at instant k, before the sensor
/// measures X(k); beyond the paper, to show what a disturbance does to each variant.
struct Disturbance {
  int64_t k = 0;      ///< instant, 0 ≤ k < N
  Eigen::VectorXd x;  ///< added to the model state X(k), n entries (model units)
};

/// Run length, start-up, the disturbances and the process noise.
struct LoopOptions {
  int64_t steps = 200;       ///< N: logged rows k = 0..N−1
  int64_t warmup_steps = 4;  ///< W ≥ H + 1 steps before k = 0 at rest with h = 0
  std::vector<Disturbance> disturbances = {};  ///< none by default (the paper's runs)
  /// w(k) added to X(k+1) for k = 0..N−1 (the warm-up stays at rest); none by default.
  ProcessNoise process_noise = {};
};

/**
 * @brief Checks an age sequence: every r ≥ 0 and r_{k+1} ≤ r_k + 1 (the buffer keeps the newest
 *        packet, so the applied packet's age grows by at most one per step).
 * @throws ConfigError naming @p where with the first offending index.
 */
void validateAgeSequence(const std::vector<int64_t>& ages, const std::string& where);

/**
 * @brief Simulates one variant.
 * @param ages r_k for k = −W .. N−1 (size W + N); ignored for kDelayFree
 * @throws ConfigError for a bad age sequence or options (W < H + 1, N ≤ 0, a disturbance
 *         outside 0 ≤ k < N or not of n entries, process noise whose factor has not n rows)
 */
LoopResult simulateLoop(Variant variant, const PlantModel& plant, const Predictor& predictor,
                        const SetpointSchedule& setpoint, const std::vector<int64_t>& ages,
                        const LoopOptions& options);

}  // namespace ncs
