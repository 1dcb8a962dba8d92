#include "ncs_compensation/stability/lmi_robustness.h"

#include <algorithm>
#include <cmath>

namespace ncs {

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
    if (!s.exact) ++out.solves;
    out.seconds += s.seconds;
    return s.status == LmiVerdict::kFeasible;
  };
  out.nominal_feasible = feasible(0.0);
  if (!out.nominal_feasible) return out;
  // Scaling an uncertainty that never reaches the loop leaves it zero: every γ is feasible, as
  // the doubling would find solve by solve up to the limit.
  if (options.verdict.exact_when_decidable && uncertaintyFree(data_at(1.0))) {
    out.gamma = options.gamma_max;
    out.gamma_infeasible = INFINITY;
    out.capped = true;
    return out;
  }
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
