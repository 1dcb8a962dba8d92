/**
 * @file markov_fit.h
 * @brief Maximum-likelihood fit of the age chain P^r of eq. (6) from logged ages, with Ceres.
 *
 * The data are ages r_k observed at sample indices k (gaps allowed). The likelihood is built from
 * sufficient statistics: for every gap length g (k difference between consecutive observations)
 * the count matrix C_g(i, j) of observed pairs (state i at k, state j at k + g), scored with
 * (P^g)(i, j):
 *
 *     log L(P) = sum_g sum_ij C_g(i, j) log (P^g)(i, j)
 *
 * so a log of 10^7 samples costs one pass of reading plus a tiny optimization problem.
 *
 * Censoring: an age above the largest state s_max is known only to be ">= s_max"; the top state
 * of the fitted chain stands for "age s_max or more" and such an observation is scored as the top
 * state (the event it certainly belongs to). Such observations are counted in n_censored.
 *
 * Prior: --prior alpha adds alpha pseudo-transitions to every allowed entry, i.e. the penalty
 * -alpha sum log P(i, j); this is the log density of a symmetric Dirichlet(alpha + 1) on each row,
 * so the estimate is the posterior mode (on complete data (C + alpha) / (n_i + a_i alpha), with a_i
 * the allowed entries of row i). alpha = 0 is plain maximum likelihood.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "ncs_compensation/common/chi_square.h"  // normalQuantileTwoSided, of the intervals

namespace ncs {

/// Which entries of P may be non-zero.
enum class ChainStructure {
  kFree,  ///< every entry
  kAge,   ///< ages grow by at most one per step: P(i, j) = 0 for states[j] > states[i] + 1
};

/// Parses "free" / "age"; throws UsageError naming @p where otherwise.
ChainStructure parseChainStructure(const std::string& text, const std::string& where);
const char* chainStructureName(ChainStructure structure);

struct MarkovFitOptions {
  std::vector<int64_t> states;  ///< ages modelled; empty = observed min..max
  ChainStructure structure = ChainStructure::kFree;
  double prior_alpha = 0.0;   ///< pseudo-count per allowed entry, >= 0
  double confidence = 0.95;   ///< two-sided level of the intervals, in (0, 1)
  int max_iterations = 2000;  ///< Ceres iterations before NO_CONVERGENCE
};

/// Where a record came from, for messages: "file.csv:17" or "file.bag: /topic message #17".
struct RecordLocation {
  std::string source;
  bool numbered_lines = true;  ///< true: "source:N"; false: "source message #N"
  std::string format(int64_t record) const;
};

/**
 * @brief The raw tally of an age log: counts of each age and of each (gap, age, next age) triple,
 *        with the first record where each occurred. Readers feed it one observation at a time.
 */
/// The sample indices to fit, inclusive (e.g. the logged rows k = 0..N−1 of a run, without the
/// warm-up and start-up transient). Samples outside are skipped and counted.
struct KRange {
  int64_t min_k = std::numeric_limits<int64_t>::min();
  int64_t max_k = std::numeric_limits<int64_t>::max();
  bool all() const {
    return min_k == std::numeric_limits<int64_t>::min() &&
           max_k == std::numeric_limits<int64_t>::max();
  }
};

class AgeTally {
 public:
  struct Entry {
    int64_t count = 0;
    int64_t first_record = 0;
  };
  /// (gap g, age at k, age at k + g)
  using TransitionKey = std::tuple<int64_t, int64_t, int64_t>;

  explicit AgeTally(RecordLocation location = {});

  /// The next observation has no predecessor (new file segment or new plant session).
  void startSegment() { has_previous_ = false; }
  /**
   * @brief Adds the age observed at sample @p k.
   * @throws AgeInputError (kNegativeAge) for age < 0, (kMalformed) when k does not increase
   */
  void add(int64_t k, int64_t age, int64_t record) {
    if (k < range_.min_k || k > range_.max_k) {
      ++outside_k_range;
      return;
    }
    // Inline fast path (10^7 calls for a large log): small ages, a short gap, k increasing.
    const int64_t gap = k - previous_k_;
    if (has_previous_ && age >= 0 && age < kDenseAges && previous_age_ < kDenseAges && gap > 0 &&
        gap <= kDenseGaps) {
      Entry& entry =
          dense_[static_cast<size_t>(((gap - 1) * kDenseAges + previous_age_) * kDenseAges + age)];
      if (entry.count++ == 0) entry.first_record = record;
      Entry& seen = dense_ages_[static_cast<size_t>(age)];
      if (seen.count++ == 0) seen.first_record = record;
      previous_k_ = k;
      previous_age_ = age;
      ++samples_;
      return;
    }
    addSlow(k, age, record);
  }

  const RecordLocation& location() const { return location_; }
  int64_t samples() const { return samples_; }
  /// Every age seen, with its count and first record.
  std::map<int64_t, Entry> ages() const;
  /// All transitions; call after the last add().
  std::map<TransitionKey, Entry> transitions() const;

  /// Only samples with k in @p range are tallied from now on.
  void setKRange(const KRange& range) { range_ = range; }
  const KRange& kRange() const { return range_; }
  /// Observations skipped by the reader and counted (bags: age -1, "no packet yet").
  int64_t no_packet = 0;
  /// Observations outside the k range (setKRange), skipped and counted.
  int64_t outside_k_range = 0;
  /// Plant sessions / segments seen (transitions never cross a segment boundary).
  int64_t segments = 0;
  /// True when k came from the data (bag, CSV k column); false: consecutive records.
  bool k_marks_gaps = false;

 private:
  void addSlow(int64_t k, int64_t age, int64_t record);
  RecordLocation location_;
  KRange range_;
  bool has_previous_ = false;
  int64_t previous_k_ = 0, previous_age_ = 0;
  int64_t samples_ = 0;
  // Dense fast path for the common case (small ages, short gaps); the rest goes to the maps.
  static constexpr int kDenseAges = 16, kDenseGaps = 4;
  std::vector<Entry> dense_ages_;
  std::map<int64_t, Entry> sparse_ages_;
  std::vector<Entry> dense_;
  std::map<TransitionKey, Entry> sparse_;
};

/// Sufficient statistics on state indices, after mapping ages to states (see summarize()).
struct TransitionStatistics {
  std::vector<int64_t> states;                ///< increasing state values
  std::map<int64_t, Eigen::MatrixXd> counts;  ///< gap g -> n x n counts C_g (only non-empty g)
  int64_t n_samples = 0;                      ///< observations used
  int64_t n_censored = 0;                     ///< observations above the top state
  std::map<int64_t, int64_t> censored_ages;   ///< age -> count, for the report
  int64_t n_transitions = 0;                  ///< scored pairs, all gap lengths
  int64_t n_gaps = 0;                         ///< scored pairs with g > 1
  int64_t n_missing = 0;                      ///< samples inside the gaps, sum (g - 1)
  int64_t n_no_packet = 0;
  int64_t n_outside_k_range = 0;  ///< samples skipped by --k-range
  KRange k_range;
  int64_t n_segments = 0;
  Eigen::MatrixXd oneStepCounts() const;  ///< C_1 (zeros if there is none)
  Eigen::VectorXd outgoing() const;       ///< transitions leaving each state, all g
};

/**
 * @brief Maps ages to states and validates, before any solver is built.
 * @throws AgeInputError kEmpty (no sample or no transition), kStatesExcludeAges (an observed age
 *         below the top state is not a state), kImpossibleTransition (a pair the structure forbids
 *         at its gap length), kBadValue (states outside int range)
 */
TransitionStatistics summarize(const AgeTally& tally, const MarkovFitOptions& options);

/// Structural support: allowed(i, j) is true when P(i, j) may be non-zero.
Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> allowedEntries(
    const std::vector<int64_t>& states, ChainStructure structure);

struct SolverReport {
  std::string termination;  ///< Ceres TerminationType name, CONVERGENCE on success
  int iterations = 0;       ///< Ceres iterations, the initial evaluation not counted
  /// The minimized objective sum_g sum_ij C'_g log(q_g / (P^g)), q_g the observed row frequencies
  /// and C'_1 including the prior's pseudo-counts: -log L - alpha sum log P plus the constant that
  /// makes it 0 for a fit that reproduces every observed frequency (so 0 on complete data without
  /// prior).
  double final_cost = 0.0;
};

struct MarkovFitResult {
  std::vector<int64_t> states;
  Eigen::MatrixXd P;  ///< rows stochastic to 1e-12, structural zeros exactly 0
  Eigen::MatrixXd ci_lower, ci_upper, standard_error;
  Eigen::VectorXd stationary;
  double log_likelihood = 0.0;           ///< log L(P) at the estimate (data only, no prior)
  std::vector<int64_t> unobserved_rows;  ///< state values no transition starts from
  SolverReport solver;
};

/// Thrown when Ceres does not report CONVERGENCE or the intervals cannot be computed.
/**
 * @brief Refuses (ConfigError naming @p where and @p value) a chain of @p states states whose fit
 *        would exceed the memory bound (common/resource_bound.h): the observed information of the
 *        s(s-1) free probabilities and its inverse, 2 x 8 s^4 bytes (about 100 states at most).
 */
void requireFitStatesWithinBound(const std::string& where, const std::string& value, double states);

class MarkovFitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * @brief Maximum likelihood (or posterior mode) of P with Ceres, and Wald intervals.
 *
 * Rows are parameterized on the simplex by normalized squares, P(i, j) = y_ij^2 / sum_k y_ik^2
 * over the allowed entries (structural zeros are not parameters), which reaches the boundary
 * P(i, j) = 0 at a finite point. Intervals: P +- z SE from the inverse observed information of the
 * objective in the free entries of each row (the row's largest entry is the dependent one);
 * clipped to [0, 1]. An entry estimated at 0 (never seen, allowed) gets [0, 1 - (a/2)^(1/n_i)]
 * (Clopper-Pearson for zero events among the n_i transitions out of state i); structural zeros
 * [0, 0]; unobserved rows hold the uniform distribution over their allowed entries (the prior's
 * mode) with intervals [0, 1].
 *
 * @throws MarkovFitError when the termination is not CONVERGENCE or the information is singular
 */
MarkovFitResult fitMarkovChain(const TransitionStatistics& stats, const MarkovFitOptions& options);

/// log L(P) of the statistics (data only); -inf when an observed pair has probability 0.
double logLikelihood(const TransitionStatistics& stats, const Eigen::MatrixXd& P);

}  // namespace ncs
