/**
 * @file results_writer.h
 * @brief The results contract shared by the offline simulator, the ROS run and the reports.
 *
 *   summary.csv variant,iae,ise,overshoot_pct,settling_steps,max_age,held_steps,deadline_misses
 *   <variant>/trajectory.csv    k,setpoint,x1..xn,y1..yp,u1..uq,age,source_k,held
 *   <variant>/steps.csv         per set-point step metrics
 *   summary.md                  the same numbers as a table, with scenario name and seed
 *
 * Numbers are written with the shortest round-trip representation, so re-writing the same run
 * gives byte-identical files.
 */
#pragma once

#include <string>
#include <vector>

#include "ncs_compensation/evaluation/metrics.h"
#include "ncs_compensation/loop/loop_simulator.h"

namespace ncs {

/// Context written into summary.md.
struct RunInfo {
  std::string scenario_name;
  std::string scenario_file;
  uint64_t seed = 0;
  double sampling_period_s = 0.0;
  std::string source;  ///< how the run was produced, e.g. "offline loop simulator"
};

/// Header line of trajectory.csv for the given sizes (setpoint columns: "setpoint" if p = 1).
std::string trajectoryHeader(int states, int outputs, int inputs);
/// Writes `<dir>/<variant>/trajectory.csv` and `steps.csv`; creates directories.
void writeTrajectory(const std::string& dir, const LoopResult& result, const RunMetrics& metrics);
/// Writes summary.csv and summary.md for a set of variants of one run.
void writeSummary(const std::string& dir, const std::vector<LoopResult>& results,
                  const std::vector<RunMetrics>& metrics, const RunInfo& info);
/// Metrics of one variant in one seeded run, for writeSeedSummary().
struct SeedMetrics {
  uint64_t seed = 0;
  Variant variant = Variant::kCompensated;
  RunMetrics metrics;
};

/**
 * @brief Writes seeds.csv (one row per seed and variant) and seeds_summary.csv / seeds_summary.md
 *        (mean, standard deviation, min and max per variant). Settling statistics are over the
 *        seeds that settled; the count of those that did not is reported.
 */
void writeSeedSummary(const std::string& dir, const std::vector<SeedMetrics>& runs,
                      const RunInfo& info);
/// Reads back a trajectory.csv written by writeTrajectory (used by replay tests and reports).
LoopResult readTrajectory(const std::string& path, Variant variant, int states, int outputs,
                          int inputs);
/// Creates @p dir and its parents; throws std::runtime_error naming it on failure.
void makeDirectories(const std::string& dir);

}  // namespace ncs
