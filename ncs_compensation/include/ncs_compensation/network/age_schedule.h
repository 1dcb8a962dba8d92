/**
 * @file age_schedule.h
 * @brief The delay proxy's age model: release instants that make the actuator apply a drawn age
 *        chain r_k (paper eq. (6), P^r) exactly.
 *
 * The ages are drawn lazily but identically to the offline simulator's Scenario::sampleAges(seed):
 * Rng(seed), first age from initial_index or the stationary distribution
 * (MarkovChain::sampleIndex), then MarkovChain::sampleNextIndex per step; the age at index i
 * belongs to k = first_k + i.
 *
 * Only packets that exist can be applied: with s0 the source of the first control packet, the
 * realized age is r_eff(k) = min(r_k, k − s0), which still satisfies r_{k+1} ≤ r_k + 1, and the
 * source applied at k is a(k) = k − r_eff(k) (non-decreasing). Packet s is planned for the first
 * tick k_s ≥ max(first_k, s0) with a(k_s) ≥ s and released at t_s + (k_s − s)·T + (θ − 0.5)·T, half
 * a period before the actuator tick t_{k_s} + θT. If a(k_s) = s it is the packet applied there; if
 * a(k_s) > s the chain jumps over s and s is released with the packet that supersedes it (same
 * instant, since t_{a} = t_s + (a − s)T on the sampling grid), so the actuator keeps the newer one.
 */
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/model/markov_chain.h"

namespace ncs {

/// Where and when one control packet is released.
struct AgePlan {
  int64_t target_k = 0;     ///< k_s: first actuator tick that applies s (or that supersedes it)
  int64_t applied_age = 0;  ///< r_eff(k_s): the age the actuator applies at k_s
  bool superseded = false;  ///< s is never applied: a(k_s) > s
  double release_s = 0.0;   ///< t_s + (k_s − s)·T + (θ − 0.5)·T, seconds on the clock of t_s
};

class AgeSchedule {
 public:
  /**
   * @param chain          age chain (validated; respects the age structure)
   * @param initial_index  index of the first age, −1 for a stationary draw
   * @param seed           the scenario's seed (Rng(seed), as Scenario::sampleAges)
   * @param first_k        sample index of the first drawn age (−W)
   * @param period_s       T > 0
   * @param phase          θ in (0, 1)
   */
  AgeSchedule(MarkovChain chain, int initial_index, uint64_t seed, int64_t first_k, double period_s,
              double phase);

  /**
   * @brief From sample @p k on, the ages are drawn from @p after (same states as the chain): the
   *        draw r_k for k ≥ switch_k uses after's row of r_{k−1} (a network that changes mid-run,
   *        issue 16). Call before the first drawnAge()/plan(). @throws std::invalid_argument when
   *        the states differ
   */
  void scheduleSwitch(int64_t switch_k, MarkovChain after);
  /// The scheduled switch sample, if any (ground truth of the change).
  std::optional<int64_t> switchK() const { return switch_k_; }

  /// Plans packet @p source_k whose sample instant is @p sample_stamp_s. The first call fixes s0.
  AgePlan plan(int64_t source_k, double sample_stamp_s);

  /// r_k drawn for k = first_k + i (draws as far as needed).
  int64_t drawnAge(int64_t k);
  /// The ages drawn so far, from k = first_k on: a prefix of Scenario::sampleAges(seed).
  const std::vector<int64_t>& drawnAges() const { return ages_; }
  /// s0, once the first packet was planned.
  std::optional<int64_t> firstSource() const { return first_source_; }

 private:
  /// a(k) for k = start_k_ + index, extended lazily.
  int64_t appliedSourceAt(size_t index);

  MarkovChain chain_;
  std::optional<MarkovChain> after_;
  std::optional<int64_t> switch_k_;
  int initial_index_;
  Rng rng_;
  int64_t first_k_;
  double period_s_;
  double phase_;
  int current_index_ = -1;
  std::vector<int64_t> ages_;
  std::optional<int64_t> first_source_;
  int64_t start_k_ = 0;
  std::vector<int64_t> applied_source_;
};

}  // namespace ncs
