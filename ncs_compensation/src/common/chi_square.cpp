#include "ncs_compensation/common/chi_square.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ncs {
namespace {

constexpr int kMaxIterations = 100000;
constexpr double kEpsilon = 1e-15;

// Series expansion; converges fast for x < a + 1 (Numerical Recipes §6.2).
double gammaPSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction (modified Lentz); converges fast for x ≥ a + 1.
double gammaQContinuedFraction(double a, double x) {
  const double tiny = std::numeric_limits<double>::min() / kEpsilon;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

void checkGammaArguments(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0) || !std::isfinite(a)) {
    throw std::invalid_argument("incomplete gamma needs a > 0 and x >= 0, got a = " +
                                std::to_string(a) + ", x = " + std::to_string(x));
  }
}

}  // namespace

double regularizedGammaP(double a, double x) {
  checkGammaArguments(a, x);
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1.0 ? gammaPSeries(a, x) : 1.0 - gammaQContinuedFraction(a, x);
}

double regularizedGammaQ(double a, double x) {
  checkGammaArguments(a, x);
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  return x < a + 1.0 ? 1.0 - gammaPSeries(a, x) : gammaQContinuedFraction(a, x);
}

double chiSquareSurvival(double statistic, double dof) {
  if (!(dof > 0.0))
    throw std::invalid_argument("chi-square needs dof > 0, got " + std::to_string(dof));
  if (std::isnan(statistic)) throw std::invalid_argument("chi-square statistic is NaN");
  if (statistic <= 0.0) return 1.0;
  return regularizedGammaQ(0.5 * dof, 0.5 * statistic);
}

ChiSquareResult chiSquareGoodnessOfFit(const Eigen::VectorXd& observed,
                                       const Eigen::VectorXd& probabilities) {
  if (observed.size() != probabilities.size()) {
    throw std::invalid_argument("chi-square: " + std::to_string(observed.size()) + " counts but " +
                                std::to_string(probabilities.size()) + " probabilities");
  }
  if (observed.size() > 0 && observed.minCoeff() < 0.0) {
    throw std::invalid_argument("chi-square: counts must be >= 0");
  }
  ChiSquareResult result;
  const double n = observed.sum();
  if (n <= 0.0) return result;  // nothing observed: nothing to test
  int positive = 0;
  result.min_expected = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < observed.size(); ++j) {
    if (probabilities(j) <= 0.0) {
      result.impossible += static_cast<uint64_t>(observed(j));
      continue;
    }
    const double expected = n * probabilities(j);
    result.statistic += (observed(j) - expected) * (observed(j) - expected) / expected;
    result.min_expected = std::min(result.min_expected, expected);
    ++positive;
  }
  result.dof = positive - 1;
  if (result.impossible > 0) {
    // A structural zero that was observed refutes the hypothesis outright.
    result.statistic = std::numeric_limits<double>::infinity();
    result.p_value = 0.0;
  } else {
    result.p_value = result.dof > 0 ? chiSquareSurvival(result.statistic, result.dof) : 1.0;
  }
  return result;
}

ChiSquareResult chiSquareTransitions(const Eigen::MatrixXd& counts, const Eigen::MatrixXd& P) {
  if (counts.rows() != P.rows() || counts.cols() != P.cols()) {
    throw std::invalid_argument("chi-square: counts and transition matrix differ in shape");
  }
  ChiSquareResult total;
  total.min_expected = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < counts.rows(); ++i) {
    const ChiSquareResult row =
        chiSquareGoodnessOfFit(counts.row(i).transpose(), P.row(i).transpose());
    if (counts.row(i).sum() <= 0.0) continue;
    total.statistic += row.statistic;
    total.dof += row.dof;
    total.impossible += row.impossible;
    if (row.dof >= 0) total.min_expected = std::min(total.min_expected, row.min_expected);
  }
  if (total.impossible > 0) {
    total.statistic = std::numeric_limits<double>::infinity();
    total.p_value = 0.0;
  } else {
    total.p_value = total.dof > 0 ? chiSquareSurvival(total.statistic, total.dof) : 1.0;
  }
  if (std::isinf(total.min_expected)) total.min_expected = 0.0;
  return total;
}

Eigen::MatrixXd transitionCounts(const std::vector<int>& path, int states) {
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(states, states);
  for (size_t t = 0; t < path.size(); ++t) {
    if (path[t] < 0 || path[t] >= states) {
      throw std::invalid_argument("transition counts: state index " + std::to_string(path[t]) +
                                  " at position " + std::to_string(t) + " is outside 0.." +
                                  std::to_string(states - 1));
    }
    if (t > 0) counts(path[t - 1], path[t]) += 1.0;
  }
  return counts;
}

double chiSquareQuantile(double probability, double dof) {
  if (!(probability > 0.0 && probability < 1.0) || !(dof > 0.0)) {
    throw std::invalid_argument("chiSquareQuantile: needs 0 < probability < 1 and dof > 0");
  }
  const double tail = 1.0 - probability;
  double lo = 0.0, hi = std::max(1.0, dof);
  while (chiSquareSurvival(hi, dof) > tail) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareSurvival(mid, dof) > tail ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double normalQuantileTwoSided(double confidence) {
  // P(|Z| <= z) = erf(z / sqrt 2): bisection is exact enough and has no tables to get wrong.
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace ncs
