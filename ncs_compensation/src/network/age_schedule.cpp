#include "ncs_compensation/network/age_schedule.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ncs {

AgeSchedule::AgeSchedule(MarkovChain chain, int initial_index, uint64_t seed, int64_t first_k,
                         double period_s, double phase)
    : chain_(std::move(chain)),
      initial_index_(initial_index),
      rng_(seed),
      first_k_(first_k),
      period_s_(period_s),
      phase_(phase) {}

void AgeSchedule::scheduleSwitch(int64_t switch_k, MarkovChain after) {
  if (after.states() != chain_.states()) {
    throw std::invalid_argument("age model: the chain after the switch has other states");
  }
  after_ = std::move(after);
  switch_k_ = switch_k;
}

int64_t AgeSchedule::drawnAge(int64_t k) {
  if (k < first_k_) {
    throw std::out_of_range("age model: k = " + std::to_string(k) +
                            " is before first_k = " + std::to_string(first_k_));
  }
  const auto index = static_cast<size_t>(k - first_k_);
  // Exactly the call sequence of MarkovChain::samplePath, one step at a time, so the lazily drawn
  // ages equal the offline simulator's for the same seed.
  while (ages_.size() <= index) {
    const bool switched = switch_k_ && first_k_ + static_cast<int64_t>(ages_.size()) >= *switch_k_;
    current_index_ =
        ages_.empty() ? (initial_index_ >= 0 ? initial_index_
                                             : MarkovChain::sampleIndex(chain_.stationary(), rng_))
                      : (switched ? *after_ : chain_).sampleNextIndex(current_index_, rng_);
    ages_.push_back(chain_.states()[static_cast<size_t>(current_index_)]);
  }
  return ages_[index];
}

int64_t AgeSchedule::appliedSourceAt(size_t index) {
  while (applied_source_.size() <= index) {
    const int64_t k = start_k_ + static_cast<int64_t>(applied_source_.size());
    // max(k − r_k, s0) = k − min(r_k, k − s0): the age is clipped while packets older than s0
    // would be needed, because they do not exist.
    applied_source_.push_back(std::max(k - drawnAge(k), *first_source_));
  }
  return applied_source_[index];
}

AgePlan AgeSchedule::plan(int64_t source_k, double sample_stamp_s) {
  if (!first_source_) {
    first_source_ = source_k;
    start_k_ = std::max(first_k_, source_k);
  }
  // a(k) is non-decreasing and a(k) ≥ k − max age, so the first tick with a(k) ≥ s is found by
  // binary search in what is known, or by extending the table.
  size_t index = 0;
  if (!applied_source_.empty() && applied_source_.back() >= source_k) {
    index = static_cast<size_t>(
        std::lower_bound(applied_source_.begin(), applied_source_.end(), source_k) -
        applied_source_.begin());
  } else {
    index = applied_source_.size();
    while (appliedSourceAt(index) < source_k) ++index;
  }
  AgePlan plan;
  plan.target_k = start_k_ + static_cast<int64_t>(index);
  const int64_t applied = applied_source_[index];
  plan.applied_age = plan.target_k - applied;
  plan.superseded = applied > source_k;
  plan.release_s = sample_stamp_s + static_cast<double>(plan.target_k - source_k) * period_s_ +
                   (phase_ - 0.5) * period_s_;
  return plan;
}

}  // namespace ncs
