/**
 * @file age_window.h
 * @brief A sliding window of the actuator's applied ages r_k and its one-step transition counts,
 *        the sufficient statistics of the age chain P^r (eq. (6)) over the window.
 *
 * The window holds the observations with k in (k_last − W, k_last], W = window_samples. Ages are
 * mapped to the states of the configured chain as the fit does (markov_fit.h): an age above the
 * top state s_max is censored into the top state ("s_max or more", counted); an age that is no
 * state and below s_max, or −1 ("no packet yet"), is counted and breaks the chain (no pair to or
 * from it). A pair (r_k, r_{k+1}) is counted when both samples are in the window and both are
 * states; a missing k (a gap) is counted and, unlike the offline fit, not scored with P^g: on a
 * window without gaps the counts are exactly the fit's C_1 and C_g = 0 for g > 1.
 *
 * Adding a sample costs O(1) (one pair in, at most one pair out per evicted sample).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <deque>
#include <vector>

namespace ncs {

/// Why an observation did not enter the statistics, or what else was seen, since construction.
struct AgeWindowCounters {
  int64_t samples = 0;       ///< add() calls accepted (k increasing)
  int64_t no_packet = 0;     ///< age −1: the actuator had no packet yet
  int64_t not_a_state = 0;   ///< age ≥ 0 below the top state that is no state of the chain
  int64_t censored = 0;      ///< age above the top state, counted as the top state
  int64_t gaps = 0;          ///< times k jumped by more than 1
  int64_t missing = 0;       ///< samples inside those gaps, Σ (jump − 1)
  int64_t out_of_order = 0;  ///< k not above the last k: refused
};

class AgeWindow {
 public:
  /**
   * @param states         the chain's age values, distinct (e.g. 1, 2, 3)
   * @param window_samples W ≥ 2, in samples (the node's ~window_s / T)
   * @throws std::invalid_argument for empty or repeated states or W < 2
   */
  AgeWindow(std::vector<int64_t> states, int64_t window_samples);

  /// Adds the age applied at sample @p k (−1: no packet). Returns false (counted) when k ≤ last k.
  bool add(int64_t k, int64_t age);

  const std::vector<int64_t>& states() const { return states_; }
  int64_t windowSamples() const { return window_; }
  /// counts(i, j): pairs (state i at k, state j at k + 1) with both k, k + 1 in the window.
  const Eigen::MatrixXd& counts() const { return counts_; }
  /// Samples currently in the window that are states (censored ones included).
  int64_t statesInWindow() const { return in_window_states_; }
  /// Censored samples currently in the window.
  int64_t censoredInWindow() const { return in_window_censored_; }
  /// The window's (k, age) as given to add(), oldest first (ages as observed, not mapped).
  std::vector<std::pair<int64_t, int64_t>> observations() const;
  bool empty() const { return window_obs_.empty(); }
  int64_t firstK() const { return window_obs_.front().k; }
  int64_t lastK() const { return window_obs_.back().k; }
  const AgeWindowCounters& counters() const { return counters_; }
  /// Index of @p age's state (top for censored ages), −1 when it is none.
  int stateIndex(int64_t age, bool* censored = nullptr) const;

 private:
  struct Observation {
    int64_t k;
    int64_t age;
    int index;  ///< state index, −1 when none
    bool censored;
  };
  std::vector<int64_t> states_;
  int top_ = 0;
  int64_t window_;
  std::deque<Observation> window_obs_;
  Eigen::MatrixXd counts_;
  int64_t in_window_states_ = 0, in_window_censored_ = 0;
  AgeWindowCounters counters_;
};

}  // namespace ncs
