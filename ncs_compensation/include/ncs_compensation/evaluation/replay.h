/**
 * @file replay.h
 * @brief Replays a logged run through the core loop simulator with the logged ages.
 *
 * The proof that the ROS loop is the paper's loop: the trajectory a ROS run logged must equal
 * simulateLoop() fed with the ages the actuator logged, to rounding. A deadline miss (the plant
 * held its previous input because the actuator's value came too late) is a timing event of the
 * machine that the simulator has no input for: the replay compares the run up to the first miss
 * and says where it stopped.
 */
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {

/// One applied record as logged in `<variant>/ages.csv`.
struct AgeRecord {
  int64_t k = 0;
  int64_t age = -1;  ///< −1: no packet yet
  int64_t source_k = 0;
  bool held = false;
  /// The plant held its previous input over [t_k, t_{k+1}): the actuator's tick for k was late,
  /// or its value reached the plant after t_{k+1} (the plant's prev_deadline_miss of sample k+1).
  bool deadline_miss = false;
  bool clipped = false;  ///< some entry of u was clipped to the actuator's [u_min, u_max]
  /// u was the safe command: no packet with age <= H applied for the actuator's hold_timeout_s
  bool safe_state = false;
};

/// Writes `<dir>/<variant>/ages.csv` (k,age,source_k,held,deadline_miss,clipped,safe_state),
/// warm-up included.
void writeAges(const std::string& dir, Variant variant, const std::vector<AgeRecord>& ages);
/// Writes `<dir>/<loop>/ages.csv` for a loop by name (its namespace, e.g. "lab/robot1").
void writeAges(const std::string& dir, const std::string& loop, const std::vector<AgeRecord>& ages);
/// Reads an ages.csv; also the five-column form (without clipped,safe_state: both false) that
/// results written before those columns have. Throws ConfigError naming path:line.
std::vector<AgeRecord> readAges(const std::string& path);

/// The ages a replay feeds simulateLoop(): r_k for k = −W..end−1, where end is the first
/// deadline miss or N.
struct ReplayAges {
  std::vector<int64_t> ages;
  std::optional<int64_t> first_deadline_miss_k;  ///< the first instant the plant held, if any
};

/**
 * @brief The age sequence r_k that simulateLoop() takes, up to the first deadline miss. Start-up
 *        instants without any packet (age −1) become the age of a packet older than the run,
 *        k + W + 1, which the simulator treats like the ROS actuator (rest state, zero input).
 * @throws ConfigError when an instant before the first miss is missing from the log
 */
ReplayAges agesForReplay(const std::vector<AgeRecord>& ages, int64_t warmup_steps, int64_t steps,
                         const std::string& where);

/// Result of comparing one variant.
struct ReplayReport {
  Variant variant = Variant::kCompensated;
  size_t rows = 0;           ///< rows in the logged trajectory
  size_t rows_compared = 0;  ///< rows k = 0.. before the first deadline miss (all without one)
  std::optional<int64_t> first_deadline_miss_k;  ///< where the comparison stopped, if it did
  double max_rel_error_x = 0.0;  ///< max |x_ros − x_sim| / max |x_sim| over the compared rows
  double max_rel_error_u = 0.0;  ///< same for u
  bool ages_equal = true;        ///< the replay applied the same ages, sources and held flags
  std::string first_difference;  ///< empty when ages_equal
};

/// Replays `<dir>/<loop>/` (trajectory.csv + ages.csv) for @p scenario as a loop of role
/// @p variant; @p loop empty: the variant's own directory `<dir>/<variant>/`.
ReplayReport replayVariant(const Scenario& scenario, const std::string& dir, Variant variant,
                           const std::string& loop = "");

}  // namespace ncs
