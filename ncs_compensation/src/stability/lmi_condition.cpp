#include "ncs_compensation/stability/lmi_condition.h"

#include <cmath>
#include <map>
#include <tuple>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/stability/lmi_compact.h"
#include "ncs_compensation/stability/lmi_reduced.h"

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

double maxEigenvalue(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

/// argmin over ε > 0 of λ_max(M_i(P, ε)): convex in ε, so unimodal in log ε; grid, then golden
/// section.
std::pair<double, double> bestEpsilon(const LmiData& d, int i,
                                      const std::vector<Eigen::MatrixXd>& P) {
  auto f = [&](double log_e) { return maxEigenvalue(lmiMatrix(d, i, P, std::pow(10.0, log_e))); };
  double best = 0.0, best_value = INFINITY;
  for (double x = -9.0; x <= 9.0; x += 0.5) {
    const double v = f(x);
    if (v < best_value) best_value = v, best = x;
  }
  double lo = best - 0.5, hi = best + 0.5;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  const double x = f1 < f2 ? x1 : x2, v = std::min(f1, f2);
  return v < best_value ? std::make_pair(std::pow(10.0, x), v)
                        : std::make_pair(std::pow(10.0, best), best_value);
}

}  // namespace

int LmiData::blockSize() const {
  return N() + modes() * N() + (output.empty() ? 0 : static_cast<int>(output.front().rows()));
}

LmiData makeLmiData(const ExtendedModel& model, const MarkovChain& chain) {
  LmiData d;
  d.states = chain.states();
  d.P = chain.transitionMatrix();
  for (int r : d.states) {
    d.nominal.push_back(model.nominal(r));
    d.output.push_back(model.uncertaintyOutput(r));
  }
  d.Dhat = model.Dhat();
  return d;
}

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

Certificate readCertificate(const YamlReader& root) {
  root.rejectUnknownKeys({"description", "source", "modes"});
  const YAML::Node list = root.node()["modes"];
  if (!list.IsDefined() || !list.IsSequence() || list.size() == 0) {
    throw ConfigError(root.where("modes"), "(missing or not a list)",
                      "must be a list of {age: <r>, epsilon: <e>, P: [[...], ...]}, one per mode");
  }
  Certificate c;
  c.epsilon.resize(static_cast<Eigen::Index>(list.size()));
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader item(list[i], root.where("modes") + "[" + std::to_string(i) + "]");
    if (!list[i].IsMap())
      throw ConfigError(item.location(), "(not a mapping)", "must be {age, epsilon, P}");
    item.rejectUnknownKeys({"age", "epsilon", "P"});
    c.states.push_back(static_cast<int>(item.getInt("age")));
    c.epsilon(static_cast<Eigen::Index>(i)) = item.getDouble("epsilon");
    Eigen::MatrixXd P = item.getMatrix("P");
    if (P.rows() != P.cols()) throw ConfigError(item.where("P"), shapeString(P), "must be square");
    c.P.push_back(std::move(P));
  }
  return c;
}

CertificateCheck checkCertificate(const LmiData& d, const Certificate& c, const std::string& where,
                                  bool search_epsilon) {
  const int s = d.modes(), N = d.N();
  if (static_cast<int>(c.P.size()) != s || c.epsilon.size() != s || c.states != d.states) {
    std::string have = "[", want = "[";
    for (size_t i = 0; i < c.states.size(); ++i)
      have += (i ? ", " : "") + std::to_string(c.states[i]);
    for (size_t i = 0; i < d.states.size(); ++i)
      want += (i ? ", " : "") + std::to_string(d.states[i]);
    throw ConfigError(where + ".modes", "ages " + have + "]",
                      "must list the chain's modes in its order: ages " + want + "]");
  }
  std::vector<Eigen::MatrixXd> sym;
  CertificateCheck out;
  out.satisfied = true;
  for (int i = 0; i < s; ++i) {
    const Eigen::MatrixXd& P = c.P[static_cast<size_t>(i)];
    if (P.rows() != N || P.cols() != N) {
      throw ConfigError(where + ".modes[" + std::to_string(i) + "].P", shapeString(P),
                        "must be N x N with N = n(m+1) = " + std::to_string(N));
    }
    if (!P.allFinite())
      throw ConfigError(where + ".modes[" + std::to_string(i) + "].P", "(matrix)",
                        "entries must be finite");
    out.asymmetry.push_back((P - P.transpose()).cwiseAbs().maxCoeff());
    sym.push_back(0.5 * (P + P.transpose()));
    const double min_eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym.back(), Eigen::EigenvaluesOnly)
            .eigenvalues()(0);
    out.min_eigenvalues_P.push_back(min_eig);
    if (!(min_eig > 0.0) || !(c.epsilon(i) > 0.0)) out.satisfied = false;
  }
  for (int i = 0; i < s; ++i) {
    const Eigen::MatrixXd M = lmiMatrix(d, i, sym, c.epsilon(i));
    const double max_eig = maxEigenvalue(M);
    out.max_eigenvalues.push_back(max_eig);
    if (!(max_eig < 0.0)) out.satisfied = false;
    if (search_epsilon) {
      const std::pair<double, double> best = bestEpsilon(d, i, sym);
      out.best_epsilon.push_back(best.first);
      out.best_max_eigenvalues.push_back(best.second);
    }
  }
  return out;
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

std::string toString(LmiForm form) {
  if (form == LmiForm::kReduced) return "reduced";
  return form == LmiForm::kReference ? "reference" : "compact";
}

LmiForm parseLmiForm(const std::string& text, const std::string& where) {
  if (text == "reduced") return LmiForm::kReduced;
  if (text == "compact") return LmiForm::kCompact;
  if (text == "reference") return LmiForm::kReference;
  throw ConfigError(where, "'" + text + "'", "must be 'reduced', 'compact' or 'reference'");
}

LmiSolution solverFacts(const SdpProblem& problem, const SdpSolution& solution) {
  LmiSolution out;
  out.margin = solution.dual_objective;
  out.lower_bound = solution.primal_objective;
  out.solver_code = solution.code;
  out.variables = problem.variables();
  out.seconds = solution.seconds;
  return out;
}

LmiSolution solveLmiMargin(const LmiData& d, const SdpSettings& settings,
                           const LmiVerdictOptions& verdict) {
  if (verdict.form == LmiForm::kReduced) return solveReducedMargin(d, settings, verdict);
  if (verdict.form == LmiForm::kCompact) return solveCompactMargin(d, settings, verdict);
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
  if (worst < -verdict.tolerance && positive) {
    out.status = "feasible";
  } else if (sol.code == 0 && out.margin >= -verdict.tolerance &&
             out.lower_bound >= -verdict.tolerance) {
    out.status = "infeasible";
  } else {
    out.status = "inconclusive";
  }
  return out;
}

RobustnessResult robustnessMargin(const PlantMatrices& plant, const Eigen::MatrixXd& K, int m,
                                  Formulation formulation, const MarkovChain& chain,
                                  const SdpSettings& settings, const RobustnessOptions& options) {
  return robustnessMargin(
      [&](double gamma) {
        return makeLmiData(
            ExtendedModel(scaleUncertainty(plant, gamma), K, m, formulation, "robustness"), chain);
      },
      settings, options);
}

RobustnessResult robustnessMargin(const std::function<LmiData(double)>& data_at,
                                  const SdpSettings& settings, const RobustnessOptions& options) {
  RobustnessResult out;
  auto feasible = [&](double gamma) {
    const LmiSolution s = solveLmiMargin(data_at(gamma), settings, options.verdict);
    ++out.solves;
    out.seconds += s.seconds;
    return s.status == "feasible";
  };
  out.nominal_feasible = feasible(0.0);
  if (!out.nominal_feasible) return out;
  double lo = 0.0, hi = 1.0;
  while (feasible(hi)) {
    lo = hi;
    if (hi >= options.gamma_max) {
      out.gamma = lo;
      out.gamma_infeasible = INFINITY;
      out.capped = true;
      return out;
    }
    hi = std::min(2.0 * hi, options.gamma_max);
  }
  while (hi - lo > options.relative_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  out.gamma = lo;
  out.gamma_infeasible = hi;
  return out;
}

}  // namespace ncs
