// The raw tally of an age log and its sufficient statistics on states (markov_fit.h): everything
// that is validated before a Ceres problem is built.
#include <algorithm>
#include <limits>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/resource_bound.h"
#include "ncs_compensation/fit/age_log_reader.h"
#include "ncs_compensation/fit/markov_fit.h"

namespace ncs {

using BoolMatrix = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>;

ChainStructure parseChainStructure(const std::string& text, const std::string& where) {
  if (text == "free") return ChainStructure::kFree;
  if (text == "age") return ChainStructure::kAge;
  throw UsageError(where + ": value '" + text + "' must be 'free' or 'age'");
}

const char* chainStructureName(ChainStructure structure) {
  return structure == ChainStructure::kAge ? "age" : "free";
}

std::string RecordLocation::format(int64_t record) const {
  return numbered_lines ? source + ":" + std::to_string(record)
                        : source + " message #" + std::to_string(record);
}

// ---------------------------------------------------------------------------------------------
// AgeTally

AgeTally::AgeTally(RecordLocation location)
    : location_(std::move(location)),
      dense_ages_(kDenseAges),
      dense_(kDenseGaps * kDenseAges * kDenseAges) {}

void AgeTally::addSlow(int64_t k, int64_t age, int64_t record) {
  if (age < 0) {
    throw AgeInputError(AgeInputProblem::kNegativeAge, location_.format(record),
                        std::to_string(age), "an age r_k = k - s counts samples and must be >= 0");
  }
  if (has_previous_) {
    const int64_t gap = k - previous_k_;
    if (gap <= 0) {
      throw AgeInputError(AgeInputProblem::kMalformed, location_.format(record),
                          "k = " + std::to_string(k),
                          "k must increase from one record to the next (previous k = " +
                              std::to_string(previous_k_) + ")");
    }
    Entry* entry;
    if (gap <= kDenseGaps && previous_age_ < kDenseAges && age < kDenseAges) {
      entry =
          &dense_[static_cast<size_t>(((gap - 1) * kDenseAges + previous_age_) * kDenseAges + age)];
    } else {
      entry = &sparse_[TransitionKey{gap, previous_age_, age}];
    }
    if (entry->count++ == 0) entry->first_record = record;
  } else {
    ++segments;
  }
  Entry& seen = age < kDenseAges ? dense_ages_[static_cast<size_t>(age)] : sparse_ages_[age];
  if (seen.count++ == 0) seen.first_record = record;
  has_previous_ = true;
  previous_k_ = k;
  previous_age_ = age;
  ++samples_;
}

std::map<int64_t, AgeTally::Entry> AgeTally::ages() const {
  std::map<int64_t, Entry> all = sparse_ages_;
  for (int a = 0; a < kDenseAges; ++a) {
    if (dense_ages_[static_cast<size_t>(a)].count > 0) all[a] = dense_ages_[static_cast<size_t>(a)];
  }
  return all;
}

std::map<AgeTally::TransitionKey, AgeTally::Entry> AgeTally::transitions() const {
  std::map<TransitionKey, Entry> all = sparse_;
  for (int g = 0; g < kDenseGaps; ++g) {
    for (int a = 0; a < kDenseAges; ++a) {
      for (int b = 0; b < kDenseAges; ++b) {
        const Entry& e = dense_[static_cast<size_t>((g * kDenseAges + a) * kDenseAges + b)];
        if (e.count > 0) all[TransitionKey{g + 1, a, b}] = e;
      }
    }
  }
  return all;
}

// ---------------------------------------------------------------------------------------------
// Statistics

Eigen::MatrixXd TransitionStatistics::oneStepCounts() const {
  const auto n = static_cast<Eigen::Index>(states.size());
  const auto it = counts.find(1);
  return it == counts.end() ? Eigen::MatrixXd::Zero(n, n) : it->second;
}

Eigen::VectorXd TransitionStatistics::outgoing() const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(states.size()));
  for (const auto& [g, c] : counts) out += c.rowwise().sum();
  return out;
}

BoolMatrix allowedEntries(const std::vector<int64_t>& states, ChainStructure structure) {
  const auto n = static_cast<Eigen::Index>(states.size());
  BoolMatrix allowed = BoolMatrix::Constant(n, n, true);
  if (structure == ChainStructure::kAge) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) allowed(i, j) = states[j] <= states[i] + 1;
    }
  }
  return allowed;
}

void requireFitStatesWithinBound(const std::string& where, const std::string& value,
                                 double states) {
  requireMemoryWithinBound(
      where, value, 2.0 * 8.0 * states * states * states * states,
      formatDouble(states) + " states: the information of the s(s-1) free probabilities");
}

namespace {

BoolMatrix booleanProduct(const BoolMatrix& a, const BoolMatrix& b) {
  return (a.cast<int>() * b.cast<int>()).array() > 0;
}

// Which pairs can be reached in exactly g steps under the structure.
BoolMatrix reachable(const BoolMatrix& allowed, int64_t g) {
  BoolMatrix result = BoolMatrix::Identity(allowed.rows(), allowed.cols());
  BoolMatrix base = allowed;
  for (; g > 0; g >>= 1) {
    if (g & 1) result = booleanProduct(result, base);
    base = booleanProduct(base, base);
  }
  return result;
}

std::string statesText(const std::vector<int64_t>& states) {
  std::string text;
  for (int64_t s : states) text += (text.empty() ? "" : ",") + std::to_string(s);
  return text;
}

}  // namespace

TransitionStatistics summarize(const AgeTally& tally, const MarkovFitOptions& options) {
  const RecordLocation& where = tally.location();
  if (tally.samples() == 0) {
    throw AgeInputError(
        AgeInputProblem::kEmpty, where.source, "(no samples)",
        "the input must contain at least two age samples" +
            std::string(tally.no_packet ? " (all " + std::to_string(tally.no_packet) +
                                              " messages had age -1, no packet yet)"
                                        : ""));
  }
  TransitionStatistics stats;
  stats.n_no_packet = tally.no_packet;
  stats.n_outside_k_range = tally.outside_k_range;
  stats.k_range = tally.kRange();
  stats.n_segments = tally.segments;
  stats.n_samples = tally.samples();
  stats.states = options.states;
  const std::map<int64_t, AgeTally::Entry> ages = tally.ages();
  if (stats.states.empty()) {
    const int64_t lo = ages.begin()->first, hi = ages.rbegin()->first;
    requireFitStatesWithinBound(where.source + ": observed ages",
                                std::to_string(lo) + ".." + std::to_string(hi),
                                static_cast<double>(hi) - static_cast<double>(lo) + 1.0);
    for (int64_t s = ages.begin()->first; s <= ages.rbegin()->first; ++s) {
      stats.states.push_back(s);
    }
  }
  for (int64_t s : stats.states) {
    if (s < 0 || s > std::numeric_limits<int>::max()) {
      throw AgeInputError(
          AgeInputProblem::kBadValue, where.source + ": states", std::to_string(s),
          "states are ages in samples, in 0.." + std::to_string(std::numeric_limits<int>::max()));
    }
  }
  const int64_t top = stats.states.back();
  auto indexOf = [&](int64_t age) -> Eigen::Index {
    if (age > top) return static_cast<Eigen::Index>(stats.states.size()) - 1;
    const auto it = std::lower_bound(stats.states.begin(), stats.states.end(), age);
    return it != stats.states.end() && *it == age ? it - stats.states.begin() : -1;
  };

  std::string excluded;
  for (const auto& [age, entry] : ages) {
    if (age > top) {
      stats.n_censored += entry.count;
      stats.censored_ages[age] = entry.count;
    } else if (indexOf(age) < 0) {
      excluded += std::string(excluded.empty() ? "" : "; ") + "age " + std::to_string(age) + " (" +
                  std::to_string(entry.count) + " samples, first at " +
                  where.format(entry.first_record) + ")";
    }
  }
  if (!excluded.empty()) {
    throw AgeInputError(
        AgeInputProblem::kStatesExcludeAges,
        where.source + ": --states " + statesText(stats.states), excluded,
        "every observed age up to the top state must be a state (ages above the top state "
        "are kept as the censored top state); widen --states");
  }

  const auto n = static_cast<Eigen::Index>(stats.states.size());
  const BoolMatrix allowed = allowedEntries(stats.states, options.structure);
  std::map<int64_t, BoolMatrix> reach;
  for (const auto& [key, entry] : tally.transitions()) {
    const auto [g, from, to] = key;
    const Eigen::Index i = indexOf(from), j = indexOf(to);
    auto& c = stats.counts[g];
    if (c.size() == 0) c = Eigen::MatrixXd::Zero(n, n);
    c(i, j) += static_cast<double>(entry.count);
    stats.n_transitions += entry.count;
    if (g > 1) {
      stats.n_gaps += entry.count;
      stats.n_missing += entry.count * (g - 1);
    }
    if (options.structure == ChainStructure::kFree) continue;
    if (!reach.count(g)) reach[g] = reachable(allowed, g);
    if (!reach[g](i, j)) {
      throw AgeInputError(
          AgeInputProblem::kImpossibleTransition, where.format(entry.first_record),
          "age " + std::to_string(from) + " -> " + std::to_string(to) + " over " +
              std::to_string(g) + " sample(s) (" + std::to_string(entry.count) + " times)",
          "--structure age allows an age to grow by at most one per sample (r_{k+1} <= r_k + 1)" +
              std::string(to > top ? "; ages above " + std::to_string(top) + " count as " +
                                         std::to_string(top)
                                   : "") +
              "; use --structure free to fit such data");
    }
  }
  if (stats.n_transitions == 0) {
    throw AgeInputError(
        AgeInputProblem::kEmpty, where.source, std::to_string(stats.n_samples) + " sample(s)",
        "needs at least one transition (two consecutive observations of one segment)");
  }
  return stats;
}

}  // namespace ncs
