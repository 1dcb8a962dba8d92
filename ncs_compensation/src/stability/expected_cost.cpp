#include "ncs_compensation/stability/expected_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/stability/extended_model.h"
#include "ncs_compensation/stability/isolated_call.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {
namespace {

using Matrices = std::vector<Eigen::MatrixXd>;

/// 𝒯(Q)_j = Σ_i P_ij Φ_i Q_i Φ_iᵀ on the column-major stack of the Q_i.
Eigen::VectorXd applyMoments(const Matrices& Phi, const Eigen::MatrixXd& P,
                             const Eigen::VectorXd& x) {
  const Eigen::Index s = P.rows(), N = Phi.front().rows(), N2 = N * N;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  for (Eigen::Index i = 0; i < s; ++i) {
    const Eigen::MatrixXd& F = Phi[static_cast<size_t>(i)];
    const Eigen::MatrixXd image =
        F * Eigen::Map<const Eigen::MatrixXd>(x.data() + i * N2, N, N) * F.transpose();
    for (Eigen::Index j = 0; j < s; ++j)
      if (P(i, j) != 0.0)
        y.segment(j * N2, N2) += P(i, j) * Eigen::Map<const Eigen::VectorXd>(image.data(), N2);
  }
  return y;
}

/// Solves (I − 𝒯) x = b for ρ(𝒯) < 1: restarted GMRES(40), then fixed-point sweeps (which
/// converge at rate ρ) should GMRES stall; the residual decides.
Eigen::VectorXd solveMoments(const Matrices& Phi, const Eigen::MatrixXd& P,
                             const Eigen::VectorXd& b, double radius) {
  const auto residual = [&](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(b - x + applyMoments(Phi, P, x));
  };
  const double target = 1e-12 * std::max(b.norm(), 1e-300);
  const Eigen::Index d = b.size(), k = std::min<Eigen::Index>(d, 40);
  Eigen::VectorXd x = b;
  Eigen::VectorXd r = residual(x);
  for (int restart = 0; restart < 200 && r.norm() > target; ++restart) {
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(d, k + 1), H = Eigen::MatrixXd::Zero(k + 1, k);
    const double beta = r.norm();
    V.col(0) = r / beta;
    Eigen::Index used = k;
    for (Eigen::Index j = 0; j < k; ++j) {
      Eigen::VectorXd w = V.col(j) - applyMoments(Phi, P, V.col(j));
      for (int pass = 0; pass < 2; ++pass) {
        for (Eigen::Index l = 0; l <= j; ++l) {
          const double h = V.col(l).dot(w);
          H(l, j) += h;
          w -= h * V.col(l);
        }
      }
      H(j + 1, j) = w.norm();
      if (H(j + 1, j) <= 1e-14 * beta) {
        used = j + 1;
        break;
      }
      V.col(j + 1) = w / H(j + 1, j);
    }
    Eigen::VectorXd g = Eigen::VectorXd::Zero(used + 1);
    g(0) = beta;
    const Eigen::VectorXd y = H.topLeftCorner(used + 1, used).colPivHouseholderQr().solve(g);
    x += V.leftCols(used) * y;
    const double before = r.norm();
    r = residual(x);
    if (!(r.norm() < 0.999 * before)) break;  // stalled: the sweeps below take over
  }
  if (r.norm() > target) {
    const double sweeps = std::log(1e-12) / std::log(std::max(radius, 1e-3)) + 100.0;
    for (int it = 0; it < std::min(sweeps, 2e5) && r.norm() > target; ++it) {
      x += r;  // x ← b + 𝒯 x
      r = residual(x);
    }
  }
  if (!(r.norm() <= 1e-10 * std::max(b.norm(), 1e-300))) {
    throw SolverError(
        "the second-moment equations of the expected cost did not converge: "
        "relative residual " +
        formatDouble(r.norm() / std::max(b.norm(), 1e-300)) +
        " at rho(T) = " + formatDouble(radius));
  }
  return x;
}

Eigen::MatrixXd selector(int blocks, int block, int n) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n * blocks);
  S.block(0, n * block, n, n).setIdentity();
  return S;
}

}  // namespace

void checkCostWeights(const CostWeights& w, int n, int q, const std::string& prefix) {
  const auto check = [&](const Eigen::MatrixXd& M, int size, const std::string& name) {
    if (M.rows() != size || M.cols() != size) {
      throw ConfigError(prefix + name, shapeString(M),
                        "must be " + std::to_string(size) + "x" + std::to_string(size) +
                            (name == "R" ? " (inputs q)" : " (model states n)"));
    }
    requireSymmetricSemidefinite(M, prefix + name, false);
  };
  check(w.Q, n, "Q");
  check(w.R, q, "R");
  check(w.W, n, "W");
}

JumpLinearModel noisyLoopModel(Variant variant, const PlantMatrices& plant,
                               const Eigen::MatrixXd& K, int m, const MarkovChain& chain) {
  const int n = plant.stateSize();
  const Eigen::MatrixXd& A = plant.A;
  const Eigen::MatrixXd& B = plant.B;
  JumpLinearModel out;
  if (variant == Variant::kDelayFree) {
    out.Phi.assign(static_cast<size_t>(chain.size()), A - B * K);
    out.Cu.assign(static_cast<size_t>(chain.size()), -K);
    out.Cx = out.G = Eigen::MatrixXd::Identity(n, n);
    return out;
  }
  if (variant == Variant::kUncompensated) {
    const int M = *std::max_element(chain.states().begin(), chain.states().end());
    const int blocks = M + 1;
    out.Cx = selector(blocks, 0, n);
    out.G = out.Cx.transpose();
    for (int r : chain.states()) {
      Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n * blocks, n * blocks);
      Phi.block(0, 0, n, n) = A;
      Phi.block(0, n * r, n, n) -= B * K;
      for (int b = 1; b < blocks; ++b) Phi.block(n * b, n * (b - 1), n, n).setIdentity();
      out.Phi.push_back(std::move(Phi));
      out.Cu.push_back(-K * selector(blocks, r, n));
    }
    return out;
  }
  const ExtendedModel model(
      plant, K, m,
      variant == Variant::kConsistent ? Formulation::kConsistent : Formulation::kDerived,
      "expected cost");
  const int blocks = m + 1;
  out.Cx = selector(blocks, 0, n);
  out.G = Eigen::MatrixXd(n * blocks, n);
  for (int b = 0; b < blocks; ++b) out.G.block(n * b, 0, n, n).setIdentity();
  for (int r : chain.states()) {
    out.Phi.push_back(model.nominal(r));
    // Block m + 1 − r of Z holds e(k|k−r).
    Eigen::MatrixXd Cu = -K * out.Cx;
    if (r >= 1) Cu += K * selector(blocks, m + 1 - r, n);
    out.Cu.push_back(std::move(Cu));
  }
  return out;
}

SchemeCost stationaryCost(const JumpLinearModel& model, const MarkovChain& chain,
                          const CostWeights& w) {
  SchemeCost out;
  out.ms_radius = secondMomentRadius(model.Phi, chain);
  if (!(out.ms_radius < 1.0)) {
    out.cost = std::numeric_limits<double>::infinity();
    return out;
  }
  const Eigen::MatrixXd& P = chain.transitionMatrix();
  const Eigen::VectorXd pi = chain.stationary();
  const Eigen::Index s = P.rows(), N = model.Phi.front().rows(), N2 = N * N;
  const Eigen::MatrixXd noise = model.G * w.W * model.G.transpose();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(s * N2);
  for (Eigen::Index j = 0; j < s; ++j) {
    double weight = 0.0;
    for (Eigen::Index i = 0; i < s; ++i) weight += P(i, j) * pi(i);
    b.segment(j * N2, N2) = weight * Eigen::Map<const Eigen::VectorXd>(noise.data(), N2);
  }
  const Eigen::VectorXd q = solveMoments(model.Phi, P, b, out.ms_radius);
  const Eigen::MatrixXd state_weight = model.Cx.transpose() * w.Q * model.Cx;
  out.cost = 0.0;
  for (Eigen::Index i = 0; i < s; ++i) {
    const Eigen::MatrixXd& Cu = model.Cu[static_cast<size_t>(i)];
    const Eigen::MatrixXd weight = state_weight + Cu.transpose() * w.R * Cu;
    out.cost +=
        (weight.array() * Eigen::Map<const Eigen::MatrixXd>(q.data() + i * N2, N, N).array()).sum();
  }
  return out;
}

std::vector<SchemeCost> expectedCosts(const PlantMatrices& plant, const Eigen::MatrixXd& K, int m,
                                      const MarkovChain& chain, const CostWeights& weights) {
  checkCostWeights(weights, plant.stateSize(), plant.inputSize(), "--");
  std::vector<SchemeCost> out;
  for (Variant v : allVariants()) {
    SchemeCost c = stationaryCost(noisyLoopModel(v, plant, K, m, chain), chain, weights);
    c.variant = v;
    out.push_back(c);
  }
  return out;
}

}  // namespace ncs
