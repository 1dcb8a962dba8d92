#include "ncs_compensation/fit/markov_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/fit/matrix_power.h"
#include "ncs_compensation/model/markov_chain.h"

namespace ncs {

using BoolMatrix = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>;

// ---------------------------------------------------------------------------------------------
// Likelihood

namespace {

// The minimized objective, -log L - alpha sum log P up to a constant, as a sum of Poisson
// deviance terms over every row (g, i) with n = sum_j C'_g(i, j) > 0:
//   f(P) = sum n mu - c + c log(c / (n mu)),   mu = (P^g)(i, j), c = C'_g(i, j),
// where C'_1 holds alpha extra pseudo-transitions on the prior's entries (the Dirichlet kernel
// prod P^alpha is exactly that). Because rows of P^g sum to 1, sum_j (n mu - c) = 0 and f is
// -log L - alpha sum log P + const; but each term is >= 0 and second order in (mu - q), q = c / n,
// so f is computed with relative accuracy near its minimum (0 on complete data): the line search
// then resolves steps far below sqrt(machine epsilon), which 1e-9 agreement needs.
double excessOverLog1p(double e) {  // e - log(1 + e) without cancellation for small e
  if (std::abs(e) >= 1e-2) return e - std::log1p(e);
  double term = e, sum = 0.0;
  for (int k = 2; k <= 10; ++k) {
    term *= -e;
    sum -= term / k;
  }
  return sum;
}

class Objective {
 public:
  Objective(const TransitionStatistics& stats, const BoolMatrix& prior_entries, double alpha) {
    for (const auto& [g, c] : stats.counts) counts_[g] = c;
    if (alpha > 0.0) {
      auto& c1 = counts_[1];
      if (c1.size() == 0) c1 = Eigen::MatrixXd::Zero(prior_entries.rows(), prior_entries.cols());
      c1 += alpha * prior_entries.cast<double>();
    }
    for (const auto& [g, c] : counts_) {
      Eigen::MatrixXd q = c;
      for (Eigen::Index i = 0; i < q.rows(); ++i) {
        const double row = q.row(i).sum();
        if (row > 0.0) q.row(i) /= row;
      }
      frequencies_[g] = q;
    }
  }

  // False where f is undefined (an observed pair or a prior entry has probability 0).
  bool evaluate(const Eigen::MatrixXd& P, double* cost, Eigen::MatrixXd* gradient) const {
    double value = 0.0;
    if (gradient) *gradient = Eigen::MatrixXd::Zero(P.rows(), P.cols());
    for (const auto& [g, c] : counts_) {
      const Eigen::MatrixXd Pg = matrixPower(P, g);
      const Eigen::MatrixXd& q = frequencies_.at(g);
      Eigen::MatrixXd W = Eigen::MatrixXd::Zero(P.rows(), P.cols());
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const double n = c.row(i).sum();
        if (n == 0.0) continue;
        for (Eigen::Index j = 0; j < P.cols(); ++j) {
          const double mu = Pg(i, j);
          if (c(i, j) == 0.0) {
            value += n * mu;
            W(i, j) = n;
            continue;
          }
          if (!(mu > 0.0)) return false;
          // c log(c / (n mu)) + n mu - c = c (e - log(1 + e)) with e = (mu - q) / q
          value += c(i, j) * excessOverLog1p((mu - q(i, j)) / q(i, j));
          W(i, j) = n * (mu - q(i, j)) / mu;  // d/dmu, = n - c / mu without cancellation
        }
      }
      if (gradient) *gradient += powerAdjoint(P, W, g);
    }
    if (!std::isfinite(value)) return false;
    *cost = value;
    return true;
  }

 private:
  std::map<int64_t, Eigen::MatrixXd> counts_, frequencies_;
};

// Ceres' view: rows i in free_rows are y_i (one value per allowed entry), P_ij = y_ij^2 / |y_i|^2.
// The objective is divided by `scale` so that gradient tolerances mean the same for any log size.
class SimplexRowsFunction : public ceres::FirstOrderFunction {
 public:
  SimplexRowsFunction(const Objective& objective, const Eigen::MatrixXd& fixed,
                      const BoolMatrix& allowed, std::vector<Eigen::Index> free_rows, double scale)
      : objective_(objective),
        fixed_(fixed),
        allowed_(allowed),
        free_rows_(std::move(free_rows)),
        scale_(scale) {
    for (Eigen::Index i : free_rows_) parameters_ += static_cast<int>(allowed_.row(i).count());
  }

  int NumParameters() const override { return parameters_; }

  Eigen::MatrixXd matrixFrom(const double* y) const {
    Eigen::MatrixXd P = fixed_;
    int offset = 0;
    for (Eigen::Index i : free_rows_) {
      double norm = 0.0;
      int start = offset;
      for (Eigen::Index j = 0; j < P.cols(); ++j) {
        if (allowed_(i, j)) norm += y[offset] * y[offset], ++offset;
      }
      offset = start;
      for (Eigen::Index j = 0; j < P.cols(); ++j) {
        P(i, j) = allowed_(i, j) ? y[offset] * y[offset] / norm : 0.0;
        offset += allowed_(i, j);
      }
    }
    return P;
  }

  bool Evaluate(const double* y, double* cost, double* gradient) const override {
    const Eigen::MatrixXd P = matrixFrom(y);
    if (!P.allFinite()) return false;
    Eigen::MatrixXd G;
    if (!objective_.evaluate(P, cost, gradient ? &G : nullptr)) return false;
    *cost /= scale_;
    if (!gradient) return true;
    int offset = 0;
    for (Eigen::Index i : free_rows_) {
      double norm = 0.0, mean = 0.0;
      int start = offset;
      for (Eigen::Index j = 0; j < P.cols(); ++j) {
        if (!allowed_(i, j)) continue;
        norm += y[offset] * y[offset], ++offset;
        mean += G(i, j) * P(i, j);
      }
      offset = start;
      // dP_ij/dy_ik = 2 y_ik (delta_jk - P_ij) / |y_i|^2
      for (Eigen::Index j = 0; j < P.cols(); ++j) {
        if (!allowed_(i, j)) continue;
        gradient[offset] = 2.0 * y[offset] * (G(i, j) - mean) / norm / scale_;
        ++offset;
      }
    }
    return true;
  }

 private:
  const Objective& objective_;
  Eigen::MatrixXd fixed_;
  BoolMatrix allowed_;
  std::vector<Eigen::Index> free_rows_;
  double scale_;
  int parameters_ = 0;
};

}  // namespace

double logLikelihood(const TransitionStatistics& stats, const Eigen::MatrixXd& P) {
  double value = 0.0;
  for (const auto& [g, c] : stats.counts) {
    const Eigen::MatrixXd Pg = matrixPower(P, g);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      for (Eigen::Index j = 0; j < P.cols(); ++j) {
        if (c(i, j) == 0.0) continue;
        if (!(Pg(i, j) > 0.0)) return -std::numeric_limits<double>::infinity();
        value += c(i, j) * std::log(Pg(i, j));
      }
    }
  }
  return value;
}

// ---------------------------------------------------------------------------------------------
// The fit

namespace {

const char* terminationName(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE:
      return "CONVERGENCE";
    case ceres::NO_CONVERGENCE:
      return "NO_CONVERGENCE";
    case ceres::FAILURE:
      return "FAILURE";
    case ceres::USER_SUCCESS:
      return "USER_SUCCESS";
    case ceres::USER_FAILURE:
      return "USER_FAILURE";
  }
  return "UNKNOWN";
}

// Wald intervals from the inverse observed information in the free entries of each fitted row.
void computeIntervals(const Objective& objective, const BoolMatrix& allowed,
                      const std::vector<Eigen::Index>& free_rows, const Eigen::VectorXd& outgoing,
                      double confidence, MarkovFitResult* result) {
  const Eigen::MatrixXd& P = result->P;
  const Eigen::Index n = P.rows();
  const double z = normalQuantileTwoSided(confidence);
  // An estimate this close to 0 is on the boundary, where the curvature says nothing.
  constexpr double kBoundary = 1e-9;
  struct Coordinate {
    Eigen::Index i, j, ref;
  };
  std::vector<Coordinate> coords;
  std::vector<Eigen::Index> refs(static_cast<size_t>(n), -1);
  for (Eigen::Index i : free_rows) {
    Eigen::Index ref = 0;
    P.row(i).maxCoeff(&ref);
    refs[static_cast<size_t>(i)] = ref;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (allowed(i, j) && j != ref && P(i, j) > kBoundary) coords.push_back({i, j, ref});
    }
  }
  const auto m = static_cast<Eigen::Index>(coords.size());
  auto freeGradient = [&](const Eigen::MatrixXd& Q) {
    double cost = 0.0;
    Eigen::MatrixXd G;
    if (!objective.evaluate(Q, &cost, &G))
      throw MarkovFitError("the objective is undefined next to the estimate");
    Eigen::VectorXd g(m);
    for (Eigen::Index k = 0; k < m; ++k)
      g(k) = G(coords[k].i, coords[k].j) - G(coords[k].i, coords[k].ref);
    return g;
  };
  Eigen::MatrixXd H(m, m);
  for (Eigen::Index k = 0; k < m; ++k) {
    // Central differences of the analytic gradient: P is affine in the free entries, so this is
    // the Hessian up to O(h^2) with h relative to the entry.
    const double h = 1e-5 * P(coords[k].i, coords[k].j);
    Eigen::MatrixXd plus = P, minus = P;
    plus(coords[k].i, coords[k].j) += h, plus(coords[k].i, coords[k].ref) -= h;
    minus(coords[k].i, coords[k].j) -= h, minus(coords[k].i, coords[k].ref) += h;
    H.col(k) = (freeGradient(plus) - freeGradient(minus)) / (2.0 * h);
  }
  H = 0.5 * (H + H.transpose()).eval();
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(m, m);
  if (m > 0) {
    Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() != Eigen::Success) {
      throw MarkovFitError(
          "the observed information is not positive definite: the data do not identify every entry "
          "(e.g. only gaps, no one-step transitions); add a prior (--prior 1) or use more data");
    }
    covariance = llt.solve(Eigen::MatrixXd::Identity(m, m));
  }

  result->standard_error = Eigen::MatrixXd::Zero(n, n);
  result->ci_lower = P;
  result->ci_upper = P;
  Eigen::VectorXd ref_variance = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < m; ++k) {
    result->standard_error(coords[k].i, coords[k].j) = std::sqrt(covariance(k, k));
    for (Eigen::Index l = 0; l < m; ++l) {
      if (coords[l].i == coords[k].i) ref_variance(coords[k].i) += covariance(k, l);
    }
  }
  const double alpha_tail = 0.5 * (1.0 - confidence);
  for (Eigen::Index i : free_rows) {
    result->standard_error(i, refs[static_cast<size_t>(i)]) =
        std::sqrt(std::max(0.0, ref_variance(i)));
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!allowed(i, j)) continue;
      if (P(i, j) <= kBoundary) {
        result->ci_lower(i, j) = 0.0;
        result->ci_upper(i, j) = 1.0 - std::pow(alpha_tail, 1.0 / outgoing(i));
        continue;
      }
      const double se = result->standard_error(i, j);
      result->ci_lower(i, j) = std::max(0.0, P(i, j) - z * se);
      result->ci_upper(i, j) = std::min(1.0, P(i, j) + z * se);
    }
  }
}

}  // namespace

MarkovFitResult fitMarkovChain(const TransitionStatistics& stats, const MarkovFitOptions& options) {
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw ConfigError("confidence", formatDouble(options.confidence), "must be in (0, 1)");
  }
  if (!(options.prior_alpha >= 0.0) || !std::isfinite(options.prior_alpha)) {
    throw ConfigError("prior", formatDouble(options.prior_alpha), "must be a finite number >= 0");
  }
  const auto n = static_cast<Eigen::Index>(stats.states.size());
  if (n == 0 || stats.n_transitions == 0)
    throw MarkovFitError("no transition to fit (validate with summarize())");
  const BoolMatrix allowed = allowedEntries(stats.states, options.structure);
  const Eigen::VectorXd outgoing = stats.outgoing();

  MarkovFitResult result;
  result.states = stats.states;
  Eigen::MatrixXd fixed = Eigen::MatrixXd::Zero(n, n);
  std::vector<Eigen::Index> free_rows;
  BoolMatrix prior_entries = BoolMatrix::Constant(n, n, false);
  Eigen::MatrixXd start = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd aggregated = Eigen::MatrixXd::Zero(n, n);
  for (const auto& [g, c] : stats.counts) aggregated += c;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto a = static_cast<double>(allowed.row(i).count());
    if (outgoing(i) == 0.0) {
      // Nothing starts here: the row holds the prior's mode, the uniform row.
      for (Eigen::Index j = 0; j < n; ++j) fixed(i, j) = allowed(i, j) ? 1.0 / a : 0.0;
      result.unobserved_rows.push_back(stats.states[static_cast<size_t>(i)]);
    } else if (a == 1.0) {
      for (Eigen::Index j = 0; j < n; ++j) fixed(i, j) = allowed(i, j) ? 1.0 : 0.0;
    } else {
      free_rows.push_back(i);
      for (Eigen::Index j = 0; j < n; ++j) {
        prior_entries(i, j) = allowed(i, j);
        // Start from smoothed pooled counts: interior, and close to the answer when gaps are few.
        if (allowed(i, j)) start(i, j) = aggregated(i, j) + 0.5;
      }
      start.row(i) /= start.row(i).sum();
    }
  }

  const Objective objective(stats, prior_entries, options.prior_alpha);
  const double scale =
      std::max(1.0, static_cast<double>(stats.n_transitions) +
                        options.prior_alpha * static_cast<double>(prior_entries.count()));
  auto function =
      std::make_unique<SimplexRowsFunction>(objective, fixed, allowed, free_rows, scale);
  std::vector<double> y;
  for (Eigen::Index i : free_rows) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (allowed(i, j)) y.push_back(std::sqrt(start(i, j)));
    }
  }

  if (y.empty()) {
    // Every row is determined (unobserved or a single allowed entry): there is nothing for Ceres
    // to do, and an empty problem would report CONVERGENCE without having looked at anything.
    result.P = fixed;
    result.solver = {"NO_FREE_PARAMETERS", 0, 0.0};
    double cost = 0.0;
    if (!objective.evaluate(fixed, &cost, nullptr))
      throw MarkovFitError("the data have probability 0 under the structure");
    result.solver.final_cost = cost;
  } else {
    const SimplexRowsFunction& rows = *function;         // owned by the problem from here on
    ceres::GradientProblem problem(function.release());  // Ceres 2.1 takes a raw pointer
    ceres::GradientProblemSolver::Options solver_options;
    solver_options.line_search_direction_type = ceres::BFGS;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.logging_type = ceres::SILENT;
    // The scaled objective is O(1); tolerances tight enough for 1e-9 agreement with the closed
    // form.
    solver_options.gradient_tolerance = 1e-13;
    solver_options.function_tolerance = 1e-16;
    solver_options.parameter_tolerance = 1e-14;
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(solver_options, problem, y.data(), &summary);
    result.solver.termination = terminationName(summary.termination_type);
    result.solver.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
    result.solver.final_cost = summary.final_cost * scale;
    // IsSolutionUsable() is true for NO_CONVERGENCE too: only CONVERGENCE is an estimate.
    if (summary.termination_type != ceres::CONVERGENCE) {
      throw MarkovFitError(
          "Ceres stopped with " + result.solver.termination + " after " +
          std::to_string(result.solver.iterations) + " iterations (" + summary.message +
          "); no estimate is written. The likelihood is too flat near its maximum (typically "
          "few samples, maxima on the boundary): use more data or a prior (--prior 1)");
    }
    result.P = rows.matrixFrom(y.data());
  }
  for (Eigen::Index i = 0; i < n; ++i) result.P.row(i) /= result.P.row(i).sum();
  result.log_likelihood = logLikelihood(stats, result.P);

  computeIntervals(objective, allowed, free_rows, outgoing, options.confidence, &result);
  for (int64_t s : result.unobserved_rows) {
    const auto i =
        std::lower_bound(stats.states.begin(), stats.states.end(), s) - stats.states.begin();
    for (Eigen::Index j = 0; j < n; ++j) result.ci_upper(i, j) = allowed(i, j) ? 1.0 : 0.0;
    result.ci_lower.row(i).setZero();
  }
  std::vector<int> int_states(stats.states.begin(), stats.states.end());
  result.stationary = MarkovChain(int_states, result.P, "fit").stationary();
  return result;
}

}  // namespace ncs
