#include "ncs_compensation/model/markov_chain.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

MarkovChain::MarkovChain(std::vector<int> states, Eigen::MatrixXd P, const std::string& where,
                         double tolerance)
    : states_(std::move(states)), P_(std::move(P)) {
  const std::string where_p = where + ".transition_matrix";
  if (states_.empty()) throw ConfigError(where + ".states", "[]", "must list at least one state");
  if (std::set<int>(states_.begin(), states_.end()).size() != states_.size()) {
    std::string text = "[";
    for (size_t i = 0; i < states_.size(); ++i)
      text += (i ? ", " : "") + std::to_string(states_[i]);
    throw ConfigError(where + ".states", text + "]", "states must be distinct");
  }
  const auto n = static_cast<Eigen::Index>(states_.size());
  if (P_.rows() != n || P_.cols() != n) {
    throw ConfigError(where_p, shapeString(P_),
                      "must be " + std::to_string(n) + "x" + std::to_string(n) +
                          " (one row and column per state)");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double v = P_(i, j);
      if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
        throw ConfigError(where_p + "[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                          formatDouble(v), "probabilities must be finite and in [0, 1]");
      }
    }
    const double sum = P_.row(i).sum();
    if (std::abs(sum - 1.0) > tolerance) {
      throw ConfigError(where_p + "[" + std::to_string(i) + "]",
                        vectorString(P_.row(i).transpose()),
                        "row sums to " + formatDouble(sum) + "; each row must sum to 1");
    }
  }
}

int MarkovChain::indexOf(int state) const {
  const auto it = std::find(states_.begin(), states_.end(), state);
  return it == states_.end() ? -1 : static_cast<int>(it - states_.begin());
}

Eigen::VectorXd MarkovChain::stationary() const {
  const Eigen::Index n = P_.rows();
  // Stack (Pᵀ − I) π = 0 with 1ᵀπ = 1 and solve in the least-squares sense: robust for reducible
  // chains where the plain eigenvector is not unique.
  Eigen::MatrixXd M(n + 1, n);
  M.topRows(n) = P_.transpose() - Eigen::MatrixXd::Identity(n, n);
  M.row(n).setOnes();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = 1.0;
  Eigen::VectorXd pi = M.completeOrthogonalDecomposition().solve(rhs);
  pi = pi.cwiseMax(0.0);
  return pi / pi.sum();
}

int MarkovChain::sampleIndex(const Eigen::VectorXd& probabilities, Rng& rng) {
  const double u = rng.uniform();
  double cumulative = 0.0;
  int last_positive = 0;
  for (Eigen::Index j = 0; j < probabilities.size(); ++j) {
    if (probabilities(j) <= 0.0) continue;
    cumulative += probabilities(j);
    last_positive = static_cast<int>(j);
    if (u < cumulative) return static_cast<int>(j);
  }
  return last_positive;  // rounding: rows sum to 1 only within tolerance
}

int MarkovChain::sampleNextIndex(int current_index, Rng& rng) const {
  return sampleIndex(P_.row(current_index).transpose(), rng);
}

std::vector<int> MarkovChain::samplePath(int64_t length, Rng& rng, int initial_index) const {
  std::vector<int> path;
  if (length <= 0) return path;
  path.reserve(static_cast<size_t>(length));
  int index = initial_index >= 0 ? initial_index : sampleIndex(stationary(), rng);
  path.push_back(states_[index]);
  for (int64_t k = 1; k < length; ++k) {
    index = sampleNextIndex(index, rng);
    path.push_back(states_[index]);
  }
  return path;
}

bool MarkovChain::respectsAgeStructure(std::string* violation) const {
  for (int i = 0; i < size(); ++i) {
    for (int j = 0; j < size(); ++j) {
      if (P_(i, j) > 0.0 && states_[j] > states_[i] + 1) {
        if (violation) {
          *violation = "P(" + std::to_string(states_[i]) + " -> " + std::to_string(states_[j]) +
                       ") = " + formatDouble(P_(i, j)) +
                       " > 0, but an age can grow by at most one per step (r_{k+1} <= r_k + 1)";
        }
        return false;
      }
    }
  }
  return true;
}

}  // namespace ncs
