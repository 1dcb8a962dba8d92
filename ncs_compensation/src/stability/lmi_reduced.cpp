#include "ncs_compensation/stability/lmi_reduced.h"

#include <algorithm>
#include <cmath>

#include "ncs_compensation/common/resource_bound.h"
#include "ncs_compensation/stability/lmi_compact.h"
#include "ncs_compensation/stability/lmi_condition.h"

namespace ncs {
namespace {

std::vector<int> sortedIndices(const std::vector<bool>& flags) {
  std::vector<int> out;
  for (size_t c = 0; c < flags.size(); ++c)
    if (flags[c]) out.push_back(static_cast<int>(c));
  return out;
}

/// Z coordinates the modes reachable from @p i keep: ∪_{j: P_ij > 0} D_j.
std::vector<bool> successorCoordinates(const LmiData& d, const std::vector<std::vector<bool>>& D,
                                       int i) {
  std::vector<bool> rows(static_cast<size_t>(d.N()), false);
  for (int j = 0; j < d.modes(); ++j) {
    if (d.P(i, j) == 0.0) continue;
    for (int c = 0; c < d.N(); ++c) rows[c] = rows[c] || D[j][c];
  }
  return rows;
}

/// Emits the upper triangle of the symmetric @p M (negated: blocks hold t I − F) into @p out.
void emitNegated(const Eigen::MatrixXd& M, int block, std::vector<SdpEntry>& out) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r <= c; ++r)
      if (M(r, c) != 0.0)
        out.push_back({block, static_cast<int>(r), static_cast<int>(c), -M(r, c)});
}

/// W_r on the coordinates outside D_r: W_r = I + A_rᵀ (Σ_j P_rj W_j) A_r, A_r = Π̄_r(:, I_r).
/// Returned embedded in N×N (zero on D_r); empty when the recursion does not converge.
std::vector<Eigen::MatrixXd> outsideLyapunov(const LmiData& d, const ReducedStructure& st) {
  const int s = d.modes(), N = d.N();
  std::vector<Eigen::MatrixXd> identity(s), W(s);
  for (int r = 0; r < s; ++r) {
    identity[r] = Eigen::MatrixXd::Identity(N, N);
    for (int c : st.coordinates[r]) identity[r](c, c) = 0.0;
    W[r] = identity[r];
  }
  for (int iteration = 0; iteration < 50 * N + 50; ++iteration) {
    std::vector<Eigen::MatrixXd> next(s);
    double change = 0.0, size = 0.0;
    for (int r = 0; r < s; ++r) {
      Eigen::MatrixXd bar = Eigen::MatrixXd::Zero(N, N);
      for (int j = 0; j < s; ++j)
        if (d.P(r, j) != 0.0) bar += d.P(r, j) * W[j];
      const Eigen::MatrixXd A = d.nominal[r] * identity[r];  // columns outside D_r
      next[r] = identity[r] + A.transpose() * bar * A;
      change = std::max(change, (next[r] - W[r]).cwiseAbs().maxCoeff());
      size = std::max(size, next[r].cwiseAbs().maxCoeff());
    }
    W = std::move(next);
    if (!(size < 1e12)) return {};
    if (change <= 1e-13 * size) return W;
  }
  return {};
}

struct ReducedPoint {
  double t = 0.0;
  std::vector<Eigen::MatrixXd> S;  ///< S̃_j, |D_j| square
  Eigen::VectorXd lambda;
};

ReducedPoint decodeReducedPoint(const LmiData& d, const ReducedStructure& st,
                                const Eigen::VectorXd& y) {
  const int s = d.modes();
  ReducedPoint p;
  p.t = y(0);
  p.lambda = y.segment(1, s);
  Eigen::Index v = 1 + s;
  for (int j = 0; j < s; ++j) {
    const int n = static_cast<int>(st.coordinates[j].size());
    Eigen::MatrixXd S(n, n);
    for (int b = 0; b < n; ++b)
      for (int a = 0; a <= b; ++a) S(a, b) = S(b, a) = y(v++);
    p.S.push_back(std::move(S));
  }
  return p;
}

/// The full compact point embed(S̃_j) + δ W_j, scaled to Σ tr S_j ≤ 1, with the δ of a small
/// grid that gives the most negative λ_max(F_i) (into @p worst); verified (and @p out filled)
/// when it passes.
bool extendAndVerify(const LmiData& d, const ReducedStructure& st, const ReducedPoint& p,
                     double tolerance, LmiSolution* out, double* worst_max) {
  const int s = d.modes(), N = d.N();
  const std::vector<Eigen::MatrixXd> W = outsideLyapunov(d, st);
  if (W.empty()) return false;
  std::vector<Eigen::MatrixXd> base(s);
  double trace_W = 0.0;
  for (int j = 0; j < s; ++j) {
    base[j] = Eigen::MatrixXd::Zero(N, N);
    const std::vector<int>& D = st.coordinates[j];
    for (size_t a = 0; a < D.size(); ++a)
      for (size_t b = 0; b < D.size(); ++b) base[j](D[a], D[b]) = p.S[j](a, b);
    trace_W += W[j].trace();
  }
  // δ W adds δ·tr W to the trace normalization and moves F_i by O(δ): try δ around |t̃*|.
  const double scale = std::max(std::abs(p.t), 1e-12) / std::max(trace_W, 1.0);
  double best_value = INFINITY, best_delta = 0.0;
  for (double e = 2.0; e >= -8.0; e -= 1.0) {
    const double delta = scale * std::pow(10.0, e);
    CompactPoint full;
    full.lambda = p.lambda;
    double trace = 0.0;
    for (int j = 0; j < s; ++j) {
      full.S.push_back(base[j] + delta * W[j]);
      trace += full.S.back().trace();
    }
    double worst = -INFINITY;
    for (int i = 0; i < s; ++i) {
      const Eigen::MatrixXd F =
          compactLmiMatrix(d, i, full.S, full.lambda(i)) / std::max(trace, 1.0);
      worst =
          std::max(worst, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly)
                              .eigenvalues()
                              .maxCoeff());
    }
    if (worst < best_value) best_value = worst, best_delta = delta;
  }
  *worst_max = best_value;
  CompactPoint full;
  full.lambda = p.lambda;
  double trace = 0.0;
  for (int j = 0; j < s; ++j) {
    full.S.push_back(base[j] + best_delta * W[j]);
    trace += full.S.back().trace();
  }
  if (trace > 1.0) {
    for (Eigen::MatrixXd& S : full.S) S /= trace;
    full.lambda /= trace;
  }
  return verifyCompactPoint(d, full, tolerance, out);
}

}  // namespace

int ReducedStructure::variables() const {
  int k = 1 + static_cast<int>(coordinates.size());
  for (const std::vector<int>& D : coordinates)
    k += static_cast<int>(D.size() * (D.size() + 1) / 2);
  return k;
}

ReducedStructure reducedStructure(const LmiData& d) {
  const int s = d.modes(), N = d.N(), R = static_cast<int>(d.Dhat.cols());
  std::vector<std::vector<bool>> D(s, std::vector<bool>(static_cast<size_t>(N), false));
  for (int r = 0; r < s; ++r)
    for (int c = 0; c < N; ++c) D[r][c] = (d.output[r].col(c).array() != 0.0).any();
  // Least fixed point: grow each D_r by the columns of Π̄_r that feed the successors' D_j.
  for (bool grown = true; grown;) {
    grown = false;
    for (int r = 0; r < s; ++r) {
      const std::vector<bool> rows = successorCoordinates(d, D, r);
      for (int c = 0; c < N; ++c) {
        if (D[r][c]) continue;
        for (int a = 0; a < N && !D[r][c]; ++a) D[r][c] = rows[a] && d.nominal[r](a, c) != 0.0;
        grown = grown || D[r][c];
      }
    }
  }
  ReducedStructure st;
  for (int r = 0; r < s; ++r) {
    st.coordinates.push_back(sortedIndices(D[r]));
    const std::vector<bool> rows = successorCoordinates(d, D, r);
    std::vector<bool> inputs(static_cast<size_t>(R), false);
    for (int c = 0; c < R; ++c)
      for (int a = 0; a < N && !inputs[c]; ++a) inputs[c] = rows[a] && d.Dhat(a, c) != 0.0;
    st.inputs.push_back(sortedIndices(inputs));
  }
  return st;
}

SdpProblem buildReducedMarginSdp(const LmiData& d, const ReducedStructure& st) {
  const int s = d.modes();
  // Block of F̃_i (−1 when it is empty), then the S̃_j ⪰ 0 blocks, then λ_i ≥ 0, 1 − Σ tr S̃_j ≥ 0.
  std::vector<int> f_block(s, -1), s_block(s, -1), size(s);
  SdpProblem p;
  for (int i = 0; i < s; ++i) {
    size[i] = static_cast<int>(st.coordinates[i].size() + st.inputs[i].size());
    if (size[i] == 0) continue;
    f_block[i] = static_cast<int>(p.blocks.size());
    p.blocks.push_back({size[i], SdpBlockKind::kMatrix});
  }
  for (int j = 0; j < s; ++j) {
    if (st.coordinates[j].empty()) continue;
    s_block[j] = static_cast<int>(p.blocks.size());
    p.blocks.push_back({static_cast<int>(st.coordinates[j].size()), SdpBlockKind::kMatrix});
  }
  const int diag_block = static_cast<int>(p.blocks.size());
  p.blocks.push_back({s + 1, SdpBlockKind::kDiagonal});
  p.C.push_back({diag_block, s, s, -1.0});
  std::vector<SdpEntry> t;
  for (int i = 0; i < s; ++i)
    for (int r = 0; r < size[i]; ++r) t.push_back({f_block[i], r, r, 1.0});
  p.A.push_back(std::move(t));
  // U_i = [Π̄_i(:, D_i)ᵀ e_a; D̂(:, inputs_i)ᵀ e_a] for the kept coordinates a: row a of U_i's
  // transpose, so S̃_j(a, b) enters F̃_i as P_ij (u_a u_bᵀ + u_b u_aᵀ) − δ_ij E_ab.
  std::vector<Eigen::MatrixXd> U(s);
  for (int i = 0; i < s; ++i) {
    const std::vector<int>& D = st.coordinates[i];
    const std::vector<int>& in = st.inputs[i];
    U[i] = Eigen::MatrixXd::Zero(size[i], d.N());
    for (size_t c = 0; c < D.size(); ++c) U[i].row(c) = d.nominal[i].col(D[c]).transpose();
    for (size_t c = 0; c < in.size(); ++c) U[i].row(D.size() + c) = d.Dhat.col(in[c]).transpose();
    Eigen::MatrixXd coefficient = Eigen::MatrixXd::Zero(size[i], size[i]);
    Eigen::MatrixXd E(d.output[i].rows(), D.size());
    for (size_t c = 0; c < D.size(); ++c) E.col(c) = d.output[i].col(D[c]);
    const int n = static_cast<int>(D.size());
    coefficient.topLeftCorner(n, n) = E.transpose() * E;
    coefficient.bottomRightCorner(size[i] - n, size[i] - n).diagonal().setConstant(-1.0);
    std::vector<SdpEntry> e;
    if (f_block[i] >= 0) emitNegated(coefficient, f_block[i], e);
    e.push_back({diag_block, i, i, 1.0});
    p.A.push_back(std::move(e));
  }
  for (int j = 0; j < s; ++j) {
    const std::vector<int>& D = st.coordinates[j];
    const int n = static_cast<int>(D.size());
    for (int b = 0; b < n; ++b) {
      for (int a = 0; a <= b; ++a) {
        std::vector<SdpEntry> e;
        for (int i = 0; i < s; ++i) {
          if ((d.P(i, j) == 0.0 && i != j) || f_block[i] < 0) continue;
          Eigen::MatrixXd coefficient = U[i].col(D[a]) * U[i].col(D[b]).transpose();
          if (a != b) coefficient += U[i].col(D[b]) * U[i].col(D[a]).transpose();
          coefficient *= d.P(i, j);
          if (i == j) {
            coefficient(a, b) -= 1.0;
            if (a != b) coefficient(b, a) -= 1.0;
          }
          emitNegated(coefficient, f_block[i], e);
        }
        e.push_back({s_block[j], a, b, 1.0});
        if (a == b) e.push_back({diag_block, s, s, -1.0});
        p.A.push_back(std::move(e));
      }
    }
  }
  p.objective = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.A.size()));
  p.objective(0) = 1.0;
  return p;
}

LmiSolution solveReducedMargin(const LmiData& d, const SdpSettings& settings,
                               const LmiVerdictOptions& verdict) {
  const ReducedStructure st = reducedStructure(d);
  LmiSolution out;
  bool solved = false;
  bool any_block = false;
  for (int i = 0; i < d.modes(); ++i)
    any_block = any_block || !st.coordinates[i].empty() || !st.inputs[i].empty();
  if (any_block) {
    const SdpProblem problem = buildReducedMarginSdp(d, st);
    const SdpSolution sol = solveSdp(problem, settings);
    out = solverFacts(problem, sol);
    solved = true;
    double worst = 0.0;
    const bool verified =
        extendAndVerify(d, st, decodeReducedPoint(d, st, sol.y), verdict.tolerance, &out, &worst);
    out.status =
        decideLmiVerdict(verified, sol.code, out.margin, out.lower_bound, verdict.tolerance);
    // An inconclusive reduced solve is settled by the compact form below.
    if (out.status != LmiVerdict::kInconclusive) return out;
  } else {
    // Nothing is relevant (no uncertainty output): only the outside recursion, λ_i = 1.
    ReducedPoint p;
    p.S.resize(static_cast<size_t>(d.modes()));
    p.lambda = Eigen::VectorXd::Ones(d.modes());
    p.t = -1.0;
    out.variables = 0;
    double worst = 0.0;
    if (extendAndVerify(d, st, p, verdict.tolerance, &out, &worst)) {
      // No SDP: the margin is that of the verified point itself.
      out.status = LmiVerdict::kFeasible;
      out.margin = out.lower_bound = worst;
      out.solver_code = 0;
      return out;
    }
  }
  // The compact form's Schur complement may not fit where the reduced one did (the size check
  // of the tools counts the reduced unknowns): then the reduced verdict stays inconclusive.
  const double compact_unknowns = 1.0 + d.modes() * (1.0 + d.N() * (d.N() + 1.0) / 2.0);
  if (8.0 * compact_unknowns * compact_unknowns > kMemoryBoundBytes) {
    out.status = LmiVerdict::kInconclusive;
    return out;
  }
  const double seconds = solved ? out.seconds : 0.0;
  out = solveCompactMargin(d, settings, verdict);
  out.seconds += seconds;
  out.fallback = true;
  return out;
}

}  // namespace ncs
