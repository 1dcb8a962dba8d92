/**
 * @file replay.h
 * @brief Replays a logged run through the core loop simulator with the logged ages.
 *
 * The proof that the ROS loop is the paper's loop: the trajectory a ROS run logged must equal
 * simulateLoop() fed with the ages the actuator logged, to rounding.
 */
#pragma once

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

/**
 * @brief The age sequence r_k for k = −W..N−1 that simulateLoop() takes. Start-up instants
 *        without any packet (age −1) become the age of a packet older than the run, k + W + 1,
 *        which the simulator treats like the ROS actuator (rest state, zero input).
 * @throws ConfigError when an instant is missing from the log or was a deadline miss
 */
std::vector<int64_t> agesForReplay(const std::vector<AgeRecord>& ages, int64_t warmup_steps,
                                   int64_t steps, const std::string& where);

/// Result of comparing one variant.
struct ReplayReport {
  Variant variant = Variant::kCompensated;
  size_t rows = 0;
  double max_rel_error_x = 0.0;  ///< max |x_ros − x_sim| / max |x_sim| over the run
  double max_rel_error_u = 0.0;  ///< same for u
  bool ages_equal = true;        ///< the replay applied the same ages, sources and held flags
  std::string first_difference;  ///< empty when ages_equal
};

/// Replays `<dir>/<loop>/` (trajectory.csv + ages.csv) for @p scenario as a loop of role
/// @p variant; @p loop empty: the variant's own directory `<dir>/<variant>/`.
ReplayReport replayVariant(const Scenario& scenario, const std::string& dir, Variant variant,
                           const std::string& loop = "");

}  // namespace ncs
