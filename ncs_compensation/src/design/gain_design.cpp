#include "ncs_compensation/design/gain_design.h"

#include <algorithm>
#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/estimation/riccati.h"
#include "ncs_compensation/model/predictor.h"
#include "ncs_compensation/stability/extended_model.h"

namespace ncs {

std::string toString(GainObjective objective) {
  return objective == GainObjective::kCost ? "cost" : "gamma";
}

GainObjective parseGainObjective(const std::string& text, const std::string& where) {
  if (text == "gamma") return GainObjective::kGamma;
  if (text == "cost") return GainObjective::kCost;
  throw ConfigError(where, "'" + text + "'", "must be 'gamma' or 'cost'");
}

Variant designedLoop(Formulation formulation) {
  return formulation == Formulation::kConsistent ? Variant::kConsistent : Variant::kCompensated;
}

double score(const GainEvaluation& e, GainObjective objective) {
  return objective == GainObjective::kCost ? -e.cost : e.gamma;
}

Eigen::MatrixXd lqrGain(const Scenario& scenario, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R) {
  const int n = scenario.plant.stateSize(), q = scenario.plant.inputSize();
  const Eigen::MatrixXd Qd = Q.size() ? Q : Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Rd = R.size() ? R : Eigen::MatrixXd::Identity(q, q);
  return discreteLqr(scenario.plant.A, scenario.plant.B, Qd, Rd).K;
}

Scenario withGain(const Scenario& scenario, const Eigen::MatrixXd& K, const std::string& where) {
  Scenario s = scenario;
  const int q = s.plant.inputSize(), n = s.plant.stateSize();
  const bool physical = s.isContinuous() && K.cols() == s.continuous.stateSize();
  if (K.rows() != q || (K.cols() != n && !physical)) {
    throw ConfigError(
        where, shapeString(K),
        "must be " + std::to_string(q) + "x" + std::to_string(n) + " (inputs x model states)");
  }
  s.K_given = K;
  s.resolveModel(where);  // K on x alone becomes [K 0] on an augmented model; N = auto follows K
  return s;
}

GainEvaluation evaluateGain(const Scenario& scenario, const MarkovChain& chain,
                            const Eigen::MatrixXd& K, const GainSearchOptions& options) {
  GainEvaluation e;
  e.K = K;
  std::string where = scenario.source;
  if (!where.empty() && where.back() == ':') where.pop_back();
  const ExtendedModel model(scenario.plant, K, scenario.m, options.formulation, where);
  e.ms_radius = meanSquareStability(nominalModes(model, chain), chain, options.ms_method).radius;
  if (options.objective == GainObjective::kCost) {
    e.cost = stationaryCost(noisyLoopModel(designedLoop(options.formulation), scenario.plant, K,
                                           scenario.m, chain),
                            chain, options.cost)
                 .cost;
    return e;
  }
  // A gain that destabilizes the nominal loop has no margin: no CSDP solve for it.
  if (!(e.ms_radius < 1.0)) return e;
  const RobustnessResult r = robustnessMargin(scenario.plant, K, scenario.m, options.formulation,
                                              chain, options.sdp, options.robustness);
  e.gamma = r.gamma;
  e.capped = r.capped;
  e.solves = r.solves;
  return e;
}

GainSearchResult searchGain(const Scenario& scenario, const MarkovChain& chain,
                            const Eigen::MatrixXd& K0, const GainSearchOptions& options) {
  GainSearchResult out;
  out.start = evaluateGain(scenario, chain, K0, options);
  out.best = out.start;
  out.evaluations = 1;
  // Relative steps per entry: a zero entry (e.g. the U(k−1) column) moves relative to ‖K‖.
  const double scale = std::max(K0.norm(), 1e-6);
  Eigen::MatrixXd base(K0.rows(), K0.cols());
  for (Eigen::Index i = 0; i < K0.size(); ++i) {
    base(i) = std::abs(K0(i)) > 1e-9 * scale ? std::abs(K0(i)) : scale;
  }
  double step = options.initial_step;
  while (out.evaluations < options.max_evaluations && step >= options.min_step) {
    bool improved = false;
    for (Eigen::Index i = 0; i < K0.size() && out.evaluations < options.max_evaluations; ++i) {
      for (double sign : {1.0, -1.0}) {
        if (out.evaluations >= options.max_evaluations) break;
        Eigen::MatrixXd K = out.best.K;
        K(i) += sign * step * base(i);
        const GainEvaluation e = evaluateGain(scenario, chain, K, options);
        ++out.evaluations;
        if (score(e, options.objective) > score(out.best, options.objective)) {
          out.best = e;
          ++out.improvements;
          improved = true;
          break;  // keep the direction's entry, go on with the next one
        }
      }
    }
    if (!improved) step *= 0.5;
  }
  return out;
}

}  // namespace ncs
