#include "ncs_compensation/stability/lmi_compact.h"

#include <cmath>

#include "ncs_compensation/stability/lmi_condition.h"

namespace ncs {
namespace {

/// S̄_i = Σ_j P_ij S_j.
Eigen::MatrixXd expected(const LmiData& d, int i, const std::vector<Eigen::MatrixXd>& S) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(d.N(), d.N());
  for (int j = 0; j < d.modes(); ++j) {
    if (d.P(i, j) != 0.0) out += d.P(i, j) * S[static_cast<size_t>(j)];
  }
  return out;
}

/// Emits the upper triangle of the symmetric @p M (negated: blocks hold t I − F) into @p out.
void emitNegated(const Eigen::MatrixXd& M, int block, std::vector<SdpEntry>& out) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r <= c; ++r)
      if (M(r, c) != 0.0)
        out.push_back({block, static_cast<int>(r), static_cast<int>(c), -M(r, c)});
}

}  // namespace

Eigen::MatrixXd compactLmiMatrix(const LmiData& d, int i, const std::vector<Eigen::MatrixXd>& S,
                                 double lambda) {
  const Eigen::MatrixXd& Pi = d.nominal[static_cast<size_t>(i)];
  const Eigen::MatrixXd& E = d.output[static_cast<size_t>(i)];
  const int N = d.N(), R = static_cast<int>(d.Dhat.cols());
  const Eigen::MatrixXd Sbar = expected(d, i, S);
  Eigen::MatrixXd F(N + R, N + R);
  F.topLeftCorner(N, N) =
      Pi.transpose() * Sbar * Pi - S[static_cast<size_t>(i)] + lambda * E.transpose() * E;
  F.topRightCorner(N, R) = Pi.transpose() * Sbar * d.Dhat;
  F.bottomLeftCorner(R, N) = F.topRightCorner(N, R).transpose();
  F.bottomRightCorner(R, R) =
      d.Dhat.transpose() * Sbar * d.Dhat - lambda * Eigen::MatrixXd::Identity(R, R);
  return F;
}

SdpProblem buildCompactMarginSdp(const LmiData& d) {
  const int N = d.N(), s = d.modes(), R = static_cast<int>(d.Dhat.cols()), size = N + R;
  const int diag_block = 2 * s;
  SdpProblem p;
  for (int i = 0; i < s; ++i) p.blocks.push_back({size, SdpBlockKind::kMatrix});
  for (int j = 0; j < s; ++j) p.blocks.push_back({N, SdpBlockKind::kMatrix});
  p.blocks.push_back({s + 1, SdpBlockKind::kDiagonal});  // λ_i ≥ 0, then 1 − Σ tr S_j ≥ 0
  p.C.push_back({diag_block, s, s, -1.0});
  std::vector<SdpEntry> t;
  for (int i = 0; i < s; ++i)
    for (int r = 0; r < size; ++r) t.push_back({i, r, r, 1.0});
  p.A.push_back(std::move(t));
  for (int i = 0; i < s; ++i) {
    Eigen::MatrixXd coefficient = Eigen::MatrixXd::Zero(size, size);
    const Eigen::MatrixXd& E = d.output[static_cast<size_t>(i)];
    coefficient.topLeftCorner(N, N) = E.transpose() * E;
    coefficient.bottomRightCorner(R, R) = -Eigen::MatrixXd::Identity(R, R);
    std::vector<SdpEntry> e;
    emitNegated(coefficient, i, e);
    e.push_back({diag_block, i, i, 1.0});
    p.A.push_back(std::move(e));
  }
  // U_a = [Π̄_iᵀ e_a; D̂ᵀ e_a]: S_j(a, b) enters F_i as P_ij (U_a U_bᵀ + U_b U_aᵀ) − δ_ij E_ab.
  std::vector<Eigen::MatrixXd> U(static_cast<size_t>(s));
  for (int i = 0; i < s; ++i) {
    U[static_cast<size_t>(i)].resize(size, N);
    U[static_cast<size_t>(i)].topRows(N) = d.nominal[static_cast<size_t>(i)].transpose();
    U[static_cast<size_t>(i)].bottomRows(R) = d.Dhat.transpose();
  }
  for (int j = 0; j < s; ++j) {
    for (int b = 0; b < N; ++b) {
      for (int a = 0; a <= b; ++a) {
        std::vector<SdpEntry> e;
        for (int i = 0; i < s; ++i) {
          if (d.P(i, j) == 0.0 && i != j) continue;
          const Eigen::MatrixXd& Ui = U[static_cast<size_t>(i)];
          Eigen::MatrixXd coefficient = Ui.col(a) * Ui.col(b).transpose();
          if (a != b) coefficient += Ui.col(b) * Ui.col(a).transpose();
          coefficient *= d.P(i, j);
          if (i == j) {
            coefficient(a, b) -= 1.0;
            if (a != b) coefficient(b, a) -= 1.0;
          }
          emitNegated(coefficient, i, e);
        }
        e.push_back({s + j, a, b, 1.0});
        if (a == b) e.push_back({diag_block, s, s, -1.0});
        p.A.push_back(std::move(e));
      }
    }
  }
  p.objective = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.A.size()));
  p.objective(0) = 1.0;
  return p;
}

CompactPoint decodeCompactPoint(const LmiData& d, const Eigen::VectorXd& y) {
  const int N = d.N(), s = d.modes();
  CompactPoint c;
  c.t = y(0);
  c.lambda = y.segment(1, s);
  Eigen::Index v = 1 + s;
  for (int j = 0; j < s; ++j) {
    Eigen::MatrixXd S(N, N);
    for (int b = 0; b < N; ++b)
      for (int a = 0; a <= b; ++a) S(a, b) = S(b, a) = y(v++);
    c.S.push_back(std::move(S));
  }
  return c;
}

bool verifyCompactPoint(const LmiData& d, const CompactPoint& point, double tolerance,
                        LmiSolution* out) {
  const int s = d.modes();
  bool verified = true;
  out->certificate = Certificate{};
  out->certificate.states = d.states;
  out->certificate.epsilon.resize(s);
  for (int i = 0; i < s; ++i) {
    const Eigen::MatrixXd& S = point.S[static_cast<size_t>(i)];
    const double min_eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
    const double max_eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
            compactLmiMatrix(d, i, point.S, point.lambda(i)), Eigen::EigenvaluesOnly)
            .eigenvalues()
            .maxCoeff();
    verified = verified && min_eig > 0.0 && point.lambda(i) > 0.0 && max_eig < -tolerance;
    // (18)'s certificate is the congruent point; meaningful only when S_i > 0 and λ_i > 0.
    out->certificate.P.push_back(min_eig > 0.0 ? Eigen::MatrixXd(S.inverse())
                                               : Eigen::MatrixXd::Zero(d.N(), d.N()));
    out->certificate.epsilon(i) = point.lambda(i) > 0.0 ? 1.0 / point.lambda(i) : 0.0;
  }
  out->check = checkCertificate(d, out->certificate, "solver result");
  return verified;
}

LmiSolution solveCompactMargin(const LmiData& d, const SdpSettings& settings,
                               const LmiVerdictOptions& verdict) {
  const SdpProblem problem = buildCompactMarginSdp(d);
  const SdpSolution sol = solveSdp(problem, settings);
  LmiSolution out = solverFacts(problem, sol);
  const bool verified =
      verifyCompactPoint(d, decodeCompactPoint(d, sol.y), verdict.tolerance, &out);
  out.status = decideLmiVerdict(verified, sol.code, out.margin, out.lower_bound, verdict.tolerance);
  return out;
}

}  // namespace ncs
