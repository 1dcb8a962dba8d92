/**
 * @file markov_chain.h
 * @brief A finite Markov chain over named integer states, eq. (6).
 *
 * In ncs the states are ages r_k in sampling periods (the paper's P^r over {1, 2, 3}) or
 * per-packet delay states of the proxy. P(i, j) = Pr{r_{k+1} = states[j] | r_k = states[i]}.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "ncs_compensation/common/rng.h"

namespace ncs {

class MarkovChain {
 public:
  MarkovChain() = default;
  /**
   * @param states distinct state values (e.g. ages 1, 2, 3), in the order of P's rows
   * @param P      row-stochastic: entries finite in [0, 1], each row sums to 1 within @p tolerance
   * @param where  prefix for errors, e.g. "scenario.yaml: delay"
   * @throws ConfigError naming "<where>.transition_matrix" (or ".states"), the value and the rule
   */
  MarkovChain(std::vector<int> states, Eigen::MatrixXd P, const std::string& where,
              double tolerance = 1e-9);

  int size() const { return static_cast<int>(states_.size()); }
  const std::vector<int>& states() const { return states_; }
  const Eigen::MatrixXd& transitionMatrix() const { return P_; }
  /// Index of state value @p state, or −1 if it is not a state of the chain.
  int indexOf(int state) const;

  /**
   * @brief A stationary distribution π (πP = π, Σπ = 1). Unique for an irreducible chain; for a
   *        reducible one, the least-squares solution is returned (still stationary).
   */
  Eigen::VectorXd stationary() const;

  /// Draws the next state index from row @p current_index.
  int sampleNextIndex(int current_index, Rng& rng) const;
  /// Draws a state index from the distribution @p probabilities.
  static int sampleIndex(const Eigen::VectorXd& probabilities, Rng& rng);

  /**
   * @brief A path of @p length state values. The first is @p initial_state if given (≥ 0 index
   *        into states()), otherwise drawn from the stationary distribution.
   */
  std::vector<int> samplePath(int64_t length, Rng& rng, int initial_index = -1) const;

  /// True when no transition can raise the state value by more than 1 (ages: r_{k+1} ≤ r_k + 1).
  bool respectsAgeStructure(std::string* violation = nullptr) const;

 private:
  std::vector<int> states_;
  Eigen::MatrixXd P_;
};

}  // namespace ncs
