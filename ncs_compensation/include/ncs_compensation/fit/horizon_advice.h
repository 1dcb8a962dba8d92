/**
 * @file horizon_advice.h
 * @brief Which packet horizon H suits an age chain: the probability that a sample is held.
 *
 * The actuator applies U(k|s) of its newest packet when the age r_k = k − s is at most H and
 * holds the last applied value when r_k > H (the packet U(s..s+H|s) has no entry for k). For an
 * ergodic age chain with stationary distribution π (πP = π, eq. (6)), the long-run fraction of
 * held samples is, by the ergodic theorem,
 *
 *     P(held | H) = Pr_π{r > H} = Σ_{states s > H} π_s,
 *
 * and from an initial distribution μ the probability at sample k is Σ_{s > H} (μ P^k)_s, which
 * tends to the same value geometrically fast. When the chain's top state s_max stands for "age
 * s_max or more" (censored ages, see markov_fit.h), Pr{r > H} for H ≥ s_max is not identified:
 * it lies in [0, π_{s_max}], and the advice reports the upper bound and marks it.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace ncs {

struct HoldProbability {
  int horizon = 0;      ///< H, samples
  double p_held = 0.0;  ///< Pr_π{r > H} (an upper bound when !exact)
  bool exact = true;    ///< false: H ≥ top state of a censored chain, p_held = π_top bounds it
};

struct HorizonAdvice {
  std::vector<HoldProbability> table;  ///< H = min_h..max_h
  double hold_target = 0.0;
  int smallest_h = -1;  ///< smallest H in the table with p_held ≤ hold_target, −1: none
};

/**
 * @brief Pr_π{r > H} for H = @p min_h..@p max_h from the stationary distribution.
 * @param states     age values of the chain's states (increasing or not), ≥ 0
 * @param stationary π, one entry per state, sums to 1
 * @param top_censored true when the top state stands for "that age or more"
 * @param hold_target wanted bound on the held fraction, in [0, 1]
 * @throws std::invalid_argument on sizes that differ or min_h > max_h
 */
HorizonAdvice horizonAdvice(const std::vector<int64_t>& states, const Eigen::VectorXd& stationary,
                            bool top_censored, double hold_target, int min_h = 1, int max_h = 10);

/// A few lines: "H  P(held)" per H and the smallest H under the target.
std::string horizonAdviceText(const HorizonAdvice& advice);

}  // namespace ncs
