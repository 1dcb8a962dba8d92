#include "ncs_compensation/monitor/chain_estimate.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ncs_compensation/common/chi_square.h"
#include "ncs_compensation/fit/markov_fit.h"
#include "ncs_compensation/model/markov_chain.h"

namespace ncs {

ChainEstimate estimateAgeChain(const std::vector<int64_t>& states, const Eigen::MatrixXd& counts,
                               double confidence) {
  const auto n = static_cast<Eigen::Index>(states.size());
  if (counts.rows() != n || counts.cols() != n) {
    throw std::invalid_argument("age chain estimate: counts are " + std::to_string(counts.rows()) +
                                "x" + std::to_string(counts.cols()) + " for " + std::to_string(n) +
                                " states");
  }
  const auto allowed = allowedEntries(states, ChainStructure::kAge);
  const double z = normalQuantileTwoSided(confidence);
  const double alpha_tail = 0.5 * (1.0 - confidence);
  ChainEstimate e;
  e.states = states;
  e.P = Eigen::MatrixXd::Zero(n, n);
  e.ci_lower = Eigen::MatrixXd::Zero(n, n);
  e.ci_upper = Eigen::MatrixXd::Zero(n, n);
  e.outgoing = counts.rowwise().sum();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (counts(i, j) < 0.0 || (!allowed(i, j) && counts(i, j) != 0.0)) {
        throw std::invalid_argument("age chain estimate: count " + std::to_string(counts(i, j)) +
                                    " from age " + std::to_string(states[i]) + " to " +
                                    std::to_string(states[j]) +
                                    " (negative, or a transition the age structure forbids)");
      }
    }
    const double ni = e.outgoing(i);
    e.transitions += static_cast<int64_t>(ni);
    if (ni == 0.0) {
      // As the fit: the prior's mode (uniform over the allowed entries), nothing known.
      e.unobserved_rows.push_back(states[static_cast<size_t>(i)]);
      const double a = static_cast<double>(allowed.row(i).count());
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!allowed(i, j)) continue;
        e.P(i, j) = 1.0 / a;
        e.ci_upper(i, j) = 1.0;
      }
      continue;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!allowed(i, j)) continue;
      const double p = counts(i, j) / ni;
      e.P(i, j) = p;
      if (counts(i, j) == 0.0) {
        e.ci_upper(i, j) = 1.0 - std::pow(alpha_tail, 1.0 / ni);
        continue;
      }
      const double se = std::sqrt(p * (1.0 - p) / ni);
      e.ci_lower(i, j) = std::max(0.0, p - z * se);
      e.ci_upper(i, j) = std::min(1.0, p + z * se);
    }
  }
  std::vector<int> int_states(states.begin(), states.end());
  e.stationary = MarkovChain(int_states, e.P, "age chain estimate").stationary();
  return e;
}

ChangeTest likelihoodRatioTest(const Eigen::MatrixXd& counts, const Eigen::MatrixXd& P0,
                               double alpha) {
  if (counts.rows() != P0.rows() || counts.cols() != P0.cols()) {
    throw std::invalid_argument("change test: counts and the configured chain differ in shape");
  }
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("change test: alpha = " + std::to_string(alpha) +
                                " must be in (0, 1)");
  }
  ChangeTest t;
  for (Eigen::Index i = 0; i < counts.rows(); ++i) {
    const double ni = counts.row(i).sum();
    if (ni == 0.0) continue;
    int positive = 0;
    for (Eigen::Index j = 0; j < counts.cols(); ++j) {
      if (P0(i, j) > 0.0) ++positive;
      if (counts(i, j) == 0.0) continue;
      if (!(P0(i, j) > 0.0)) {
        t.impossible += static_cast<int64_t>(counts(i, j));
        continue;
      }
      t.statistic += 2.0 * counts(i, j) * std::log(counts(i, j) / (ni * P0(i, j)));
    }
    t.dof += positive - 1;
  }
  if (t.impossible > 0) {
    t.statistic = std::numeric_limits<double>::infinity();
    t.p_value = 0.0;
  } else {
    t.statistic = std::max(0.0, t.statistic);  // rounding of a perfect fit
    t.p_value = t.dof > 0 ? chiSquareSurvival(t.statistic, t.dof) : 1.0;
  }
  t.alarm = t.p_value < alpha;
  return t;
}

double chiSquareThreshold(double alpha, double dof) {
  if (!(alpha > 0.0 && alpha < 1.0))
    throw std::invalid_argument("chi-square: alpha must be in (0, 1)");
  double lo = 0.0, hi = 1.0;
  while (chiSquareSurvival(hi, dof) > alpha) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareSurvival(mid, dof) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace ncs
