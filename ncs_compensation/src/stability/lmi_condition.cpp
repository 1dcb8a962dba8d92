#include "ncs_compensation/stability/lmi_condition.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/stability/lmi_compact.h"
#include "ncs_compensation/stability/lmi_reduced.h"
#include "ncs_compensation/stability/lmi_reference.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {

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

std::string toString(LmiVerdict verdict) {
  switch (verdict) {
    case LmiVerdict::kFeasible:
      return "feasible";
    case LmiVerdict::kInfeasible:
      return "infeasible";
    case LmiVerdict::kInconclusive:
      return "inconclusive";
  }
  return "inconclusive";
}

LmiVerdict decideLmiVerdict(bool point_verified, int solver_code, double margin, double lower_bound,
                            double tolerance) {
  if (point_verified) return LmiVerdict::kFeasible;
  // CSDP's primal objective bounds t* from below only at full accuracy (code 0).
  if (solver_code == 0 && margin >= -tolerance && lower_bound >= -tolerance)
    return LmiVerdict::kInfeasible;
  return LmiVerdict::kInconclusive;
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

bool uncertaintyFree(const LmiData& d) {
  if (d.Dhat.size() == 0 || (d.Dhat.array() == 0.0).all()) return true;
  for (const Eigen::MatrixXd& E : d.output)
    if (E.size() > 0 && !(E.array() == 0.0).all()) return false;
  return true;
}

std::optional<LmiSolution> exactLmiVerdict(const LmiData& d) {
  const MarkovChain chain(d.states, d.P, "LMI data");
  const double radius = secondMomentRadius(d.nominal, chain);
  const bool free = uncertaintyFree(d);
  if (!free && radius < 1.0) return std::nullopt;
  LmiSolution out;
  out.exact = true;
  out.status = radius < 1.0 ? LmiVerdict::kFeasible : LmiVerdict::kInfeasible;
  out.margin = out.lower_bound = radius - 1.0;
  out.certificate.states = d.states;
  return out;
}

LmiSolution solveLmiMargin(const LmiData& d, const SdpSettings& settings,
                           const LmiVerdictOptions& verdict) {
  if (verdict.exact_when_decidable) {
    if (std::optional<LmiSolution> exact = exactLmiVerdict(d)) return *exact;
  }
  if (verdict.form == LmiForm::kReduced) return solveReducedMargin(d, settings, verdict);
  if (verdict.form == LmiForm::kCompact) return solveCompactMargin(d, settings, verdict);
  return solveReferenceMargin(d, settings, verdict);
}

}  // namespace ncs
