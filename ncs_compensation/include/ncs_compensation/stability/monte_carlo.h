/**
 * @file monte_carlo.h
 * @brief Monte Carlo estimate of E‖Z_k‖² of the extended model over seeded delay paths.
 *
 * Evidence, not proof: a finite set of finite paths cannot show mean-square stability (a rare,
 * long excursion can dominate the mean), which is what ms_stability.h and the LMI (18) are for.
 * Each path draws ages from the chain (rngFor(seed, path)) and propagates Z(k+1) = Π(r_k) Z(k)
 * with the scenario's F(k) (the same Uncertainty the plant simulator uses), from
 * Z_0 = (1, …, 1)/√N, ‖Z_0‖ = 1.
 */
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/model/plant_model.h"
#include "ncs_compensation/stability/extended_model.h"

namespace ncs {

struct MonteCarloOptions {
  int64_t paths = 1000;    ///< number of seeded age paths, ≥ 1
  int64_t steps = 200;     ///< steps per path, ≥ 1
  uint64_t seed = 1;       ///< path p uses rngFor(seed, p)
  int initial_index = -1;  ///< first mode (index into the chain's states); −1 = stationary draw
};

struct MonteCarloResult {
  int64_t paths = 0;
  int64_t steps = 0;
  uint64_t seed = 0;
  /// (k, mean over paths of ‖Z_k‖²) at k = steps/4, steps/2, 3·steps/4 and steps.
  std::vector<std::pair<int64_t, double>> checkpoints;
  double final_mean_sq = 0.0;  ///< mean ‖Z_steps‖²
  double final_max_sq = 0.0;   ///< largest ‖Z_steps‖² over the paths
};

/// @throws ConfigError for paths or steps < 1 or a chain state the model has no mode for
MonteCarloResult monteCarloMeanSquare(const ExtendedModel& model, const Uncertainty& uncertainty,
                                      const MarkovChain& chain, const MonteCarloOptions& options);

}  // namespace ncs
