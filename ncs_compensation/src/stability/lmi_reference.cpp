#include "ncs_compensation/stability/lmi_reference.h"

#include <cmath>
#include <map>
#include <tuple>

#include "ncs_compensation/stability/lmi_condition.h"

namespace ncs {
namespace {

/// W_i = [√P_i1 I … √P_is I], N × sN.
Eigen::MatrixXd weights(const LmiData& d, int i) {
  const int N = d.N(), s = d.modes();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(N, s * N);
  for (int j = 0; j < s; ++j)
    W.block(0, j * N, N, N) = std::sqrt(d.P(i, j)) * Eigen::MatrixXd::Identity(N, N);
  return W;
}

using Key = std::tuple<int, int, int>;  // block, row, column (row ≤ column)
using Coefficients = std::map<Key, double>;

void add(Coefficients& c, int block, int i, int j, double value) {
  if (value == 0.0) return;
  if (i > j) std::swap(i, j);
  c[{block, i, j}] += value;
}

std::vector<SdpEntry> entries(const Coefficients& c) {
  std::vector<SdpEntry> out;
  for (const auto& kv : c) {
    if (kv.second == 0.0) continue;
    out.push_back({std::get<0>(kv.first), std::get<1>(kv.first), std::get<2>(kv.first), kv.second});
  }
  return out;
}

}  // namespace

Eigen::MatrixXd lmiMatrix(const LmiData& d, int i, const std::vector<Eigen::MatrixXd>& P,
                          double epsilon) {
  const int N = d.N(), s = d.modes(),
            S2 = static_cast<int>(d.output[static_cast<size_t>(i)].rows());
  const Eigen::MatrixXd W = weights(d, i);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(d.blockSize(), d.blockSize());
  const Eigen::MatrixXd& Pi = P[static_cast<size_t>(i)];
  M.block(0, 0, N, N) = -Pi;
  M.block(0, N, N, s * N) = Pi * d.nominal[static_cast<size_t>(i)].transpose() * W;
  M.block(0, N + s * N, N, S2) = Pi * d.output[static_cast<size_t>(i)].transpose();
  const Eigen::MatrixXd WD = W.transpose() * d.Dhat;
  M.block(N, N, s * N, s * N) = epsilon * WD * WD.transpose();
  for (int j = 0; j < s; ++j) M.block(N + j * N, N + j * N, N, N) -= P[static_cast<size_t>(j)];
  M.block(N + s * N, N + s * N, S2, S2) = -epsilon * Eigen::MatrixXd::Identity(S2, S2);
  M.block(N, 0, s * N, N) = M.block(0, N, N, s * N).transpose();
  M.block(N + s * N, 0, S2, N) = M.block(0, N + s * N, N, S2).transpose();
  return M;
}

SdpProblem buildMarginSdp(const LmiData& d) {
  const int N = d.N(), s = d.modes(), size = d.blockSize();
  // Variable layout: 0 = t, 1..s = ε_i, then P_j(a, b) for a ≤ b; the first one, P_1(0,0), is
  // eliminated through Σ tr P_j = 1 at the end.
  std::vector<Coefficients> c(static_cast<size_t>(1 + s));
  for (int i = 0; i < s; ++i)
    for (int r = 0; r < size; ++r) add(c[0], i, r, r, 1.0);  // t I
  const int diag_block = 2 * s;
  std::vector<Eigen::MatrixXd> X(s), Y(s), WDDW(s);
  for (int i = 0; i < s; ++i) {
    const Eigen::MatrixXd W = weights(d, i), WD = W.transpose() * d.Dhat;
    X[i] = d.nominal[i].transpose() * W;  // P_i Π̄ᵀW = P_i X
    Y[i] = d.output[i].transpose();       // P_i Êᵀ = P_i Y
    WDDW[i] = WD * WD.transpose();
    Coefficients& e = c[static_cast<size_t>(1 + i)];
    // The block holds t I − M_i, so every coefficient of M_i enters negated.
    for (int a = 0; a < s * N; ++a)
      for (int b = a; b < s * N; ++b) add(e, i, N + a, N + b, -WDDW[i](a, b));
    for (int a = 0; a < static_cast<int>(Y[i].cols()); ++a)
      add(e, i, N + s * N + a, N + s * N + a, 1.0);
    add(e, diag_block, i, i, 1.0);
  }
  std::vector<std::pair<int, int>> diagonal_vars;  // (variable index, is P_1(0,0))
  for (int j = 0; j < s; ++j) {
    for (int a = 0; a < N; ++a) {
      for (int b = a; b < N; ++b) {
        Coefficients e;
        // E = e_a e_bᵀ + e_b e_aᵀ (a ≠ b) or e_a e_aᵀ: M_j's (1,1) block −E, (1,2) E X, (1,3) E Y.
        add(e, j, a, b, 1.0);
        for (int col = 0; col < s * N; ++col) {
          add(e, j, a, N + col, -X[j](b, col));
          if (a != b) add(e, j, b, N + col, -X[j](a, col));
        }
        for (int col = 0; col < static_cast<int>(Y[j].cols()); ++col) {
          add(e, j, a, N + s * N + col, -Y[j](b, col));
          if (a != b) add(e, j, b, N + s * N + col, -Y[j](a, col));
        }
        // −Q in the (2,2) block of every mode's M_i.
        for (int i = 0; i < s; ++i) add(e, i, N + j * N + a, N + j * N + b, 1.0);
        add(e, s + j, a, b, 1.0);  // P_j ⪰ 0
        if (a == b) diagonal_vars.push_back({static_cast<int>(c.size()), 0});
        c.push_back(std::move(e));
      }
    }
  }
  // P_1(0,0) = 1 − Σ(other diagonal entries): substitute into every diagonal variable and C.
  const size_t eliminated = static_cast<size_t>(1 + s);
  SdpProblem p;
  for (int i = 0; i < s; ++i) p.blocks.push_back({size, SdpBlockKind::kMatrix});
  for (int j = 0; j < s; ++j) p.blocks.push_back({N, SdpBlockKind::kMatrix});
  p.blocks.push_back({s, SdpBlockKind::kDiagonal});
  for (const auto& kv : c[eliminated])
    p.C.push_back(
        {std::get<0>(kv.first), std::get<1>(kv.first), std::get<2>(kv.first), -kv.second});
  for (const auto& dv : diagonal_vars) {
    if (static_cast<size_t>(dv.first) == eliminated) continue;
    for (const auto& kv : c[eliminated]) c[static_cast<size_t>(dv.first)][kv.first] -= kv.second;
  }
  for (size_t v = 0; v < c.size(); ++v) {
    if (v == eliminated) continue;
    p.A.push_back(entries(c[v]));
  }
  p.objective = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.A.size()));
  p.objective(0) = 1.0;
  return p;
}

Certificate decodeMarginPoint(const LmiData& d, const Eigen::VectorXd& y, double* t) {
  const int N = d.N(), s = d.modes();
  Certificate c;
  c.states = d.states;
  if (t) *t = y(0);
  c.epsilon = y.segment(1, s);
  double other_diagonal = 0.0;
  Eigen::Index v = 1 + s;
  for (int j = 0; j < s; ++j) {
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(N, N);
    for (int a = 0; a < N; ++a) {
      for (int b = a; b < N; ++b) {
        if (j == 0 && a == 0 && b == 0) continue;
        P(a, b) = P(b, a) = y(v++);
        if (a == b) other_diagonal += P(a, a);
      }
    }
    c.P.push_back(std::move(P));
  }
  c.P[0](0, 0) = 1.0 - other_diagonal;
  return c;
}

LmiSolution solveReferenceMargin(const LmiData& d, const SdpSettings& settings,
                                 const LmiVerdictOptions& verdict) {
  const int s = d.modes();
  const SdpProblem problem = buildMarginSdp(d);
  const SdpSolution sol = solveSdp(problem, settings);
  LmiSolution out = solverFacts(problem, sol);
  double t = 0.0;
  out.certificate = decodeMarginPoint(d, sol.y, &t);
  const Certificate& c = out.certificate;
  out.check = checkCertificate(d, c, "solver result");
  double worst = -INFINITY;
  for (double e : out.check.max_eigenvalues) worst = std::max(worst, e);
  bool positive = true;
  for (double e : out.check.min_eigenvalues_P) positive = positive && e > 0.0;
  for (Eigen::Index i = 0; i < s; ++i) positive = positive && c.epsilon(i) > 0.0;
  out.status = decideLmiVerdict(worst < -verdict.tolerance && positive, sol.code, out.margin,
                                out.lower_bound, verdict.tolerance);
  return out;
}

}  // namespace ncs
