#include "ncs_compensation/stability/lmi_certificate.h"

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/stability/lmi_condition.h"
#include "ncs_compensation/stability/lmi_reference.h"

namespace ncs {
namespace {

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

}  // namespace ncs
