// The reduced form of (18) (lmi_reduced.h) against the compact form it replaces as the default:
// the relevant coordinates of the extended model, the same verdict at every γ and the same
// robustness margin γ (within 1e-3) for m = 1..4, and on random plants and chains.
#include <gtest/gtest.h>

#include <string>

#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/lmi_condition.h"
#include "ncs_compensation/stability/lmi_reduced.h"
#include "ncs_compensation/stability/lmi_robustness.h"

namespace ncs {
namespace {

Scenario paper() {
  return loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
}

/// Ages 1..m, row i uniform over the reachable ages 1..min(i+1, m) (bench_stability.sh's chain);
/// the paper's own chain for m = 3.
MarkovChain uniformChain(int m) {
  if (m == 3) return paper().age_chain;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m, m);
  std::vector<int> states;
  for (int i = 0; i < m; ++i) {
    states.push_back(i + 1);
    const int top = std::min(i + 2, m);
    for (int j = 0; j < top; ++j) P(i, j) = 1.0 / top;
  }
  return MarkovChain(states, P, "test");
}

LmiVerdictOptions form(LmiForm f) {
  LmiVerdictOptions o;
  o.exact_when_decidable = false;  // the SDP forms themselves are compared
  o.form = f;
  return o;
}

TEST(LmiReduced, ModeRKeepsTheStateAndTheErrorsOfTheLastRSteps) {
  // Z = [X; e(k|k−m); …; e(k|k−1)]: mode r (age r) keeps block 0 (X) and the last r blocks
  // e(k|k−r) … e(k|k−1); its F̃_r keeps the columns of D̂ of block 0 and the last r + 1 blocks
  // (the successors reach age r + 1), all m + 1 blocks for r = m.
  const Scenario s = paper();
  const int n = s.plant.stateSize();
  for (int m = 1; m <= 5; ++m) {
    const MarkovChain chain = uniformChain(m);
    const LmiData d =
        makeLmiData(ExtendedModel(s.plant, s.K, m, Formulation::kDerived, "paper"), chain);
    const ReducedStructure st = reducedStructure(d);
    int variables = 1 + m;
    for (int r = 1; r <= m; ++r) {
      std::vector<int> expected;
      for (int c = 0; c < n; ++c) expected.push_back(c);
      for (int c = n * (m + 1 - r); c < n * (m + 1); ++c) expected.push_back(c);
      EXPECT_EQ(st.coordinates[r - 1], expected) << "m " << m << " r " << r;
      const int blocks = r == m ? m + 1 : r + 2;
      EXPECT_EQ(static_cast<int>(st.inputs[r - 1].size()), blocks * n) << "m " << m << " r " << r;
      variables += static_cast<int>(expected.size() * (expected.size() + 1) / 2);
    }
    EXPECT_EQ(st.variables(), variables) << "m " << m;
    EXPECT_EQ(buildReducedMarginSdp(d, st).variables(), variables) << "m " << m;
  }
}

TEST(LmiReduced, SameVerdictAsTheCompactFormForMOneToFour) {
  const Scenario s = paper();
  for (int m = 1; m <= 4; ++m) {
    const MarkovChain chain = uniformChain(m);
    for (Formulation f : {Formulation::kDerived, Formulation::kPaper, Formulation::kConsistent}) {
      for (double gamma : {0.0, 0.4, 0.7, 0.75, 1.0, 2.0}) {
        const LmiData d =
            makeLmiData(ExtendedModel(scaleUncertainty(s.plant, gamma), s.K, m, f, "paper"), chain);
        const LmiSolution reduced = solveLmiMargin(d, SdpSettings{}, form(LmiForm::kReduced));
        const LmiSolution compact = solveLmiMargin(d, SdpSettings{}, form(LmiForm::kCompact));
        const std::string at =
            "m " + std::to_string(m) + " " + toString(f) + " gamma " + std::to_string(gamma);
        EXPECT_EQ(reduced.status, compact.status) << at;
        EXPECT_FALSE(reduced.fallback) << at;
        if (gamma > 0.0 && m > 1) EXPECT_LT(reduced.variables, compact.variables) << at;
        // Schur complements of a compact point satisfy the reduced LMI: t̃* ≤ t_c* (+ accuracy).
        EXPECT_LE(reduced.margin, compact.margin + 1e-7) << at;
        if (reduced.status == LmiVerdict::kFeasible) EXPECT_TRUE(reduced.check.satisfied) << at;
      }
    }
  }
}

TEST(LmiReduced, SameRobustnessMarginAsTheCompactFormForMOneToFour) {
  const Scenario s = paper();
  RobustnessOptions options;
  options.gamma_max = 8.0;
  for (int m = 1; m <= 4; ++m) {
    const MarkovChain chain = uniformChain(m);
    options.verdict.form = LmiForm::kReduced;
    const RobustnessResult reduced =
        robustnessMargin(s.plant, s.K, m, Formulation::kDerived, chain, SdpSettings{}, options);
    options.verdict.form = LmiForm::kCompact;
    const RobustnessResult compact =
        robustnessMargin(s.plant, s.K, m, Formulation::kDerived, chain, SdpSettings{}, options);
    EXPECT_EQ(reduced.nominal_feasible, compact.nominal_feasible) << "m " << m;
    EXPECT_NEAR(reduced.gamma, compact.gamma, 1e-3) << "m " << m;
    EXPECT_GT(reduced.gamma, 0.0) << "m " << m;
  }
}

TEST(LmiReduced, SameVerdictAsTheCompactFormOnRandomPlantsAndChains) {
  // Random plants (n 1–3, q 1–2), gains, uncertainty structures and age chains (states 0..m or
  // 1..m, random entries with the ages growing by at most one): verdicts at two scalings.
  Rng rng(29);
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd M(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) M(i, j) = rng.uniform(-1.0, 1.0);
    return M;
  };
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int n = 1 + trial % 3, q = 1 + trial % 2, m = 1 + trial % 3, first = trial % 2;
    PlantMatrices plant;
    plant.A = 0.6 * random(n, n);
    plant.B = random(n, q);
    plant.C = Eigen::MatrixXd::Ones(1, n);
    plant.D = 0.3 * random(n, 2);
    plant.E1 = 0.3 * random(2, n);
    plant.E2 = 0.3 * random(2, q);
    const Eigen::MatrixXd K = 0.2 * random(q, n);
    std::vector<int> states;
    for (int r = first; r <= m; ++r) states.push_back(r);
    const int s = static_cast<int>(states.size());
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(s, s);
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j <= std::min(i + 1, s - 1); ++j)
        P(i, j) = rng.uniform(0.0, 1.0) < 0.25 ? 0.0 : rng.uniform(0.1, 1.0);
      if (P.row(i).sum() == 0.0) P(i, 0) = 1.0;
      P.row(i) /= P.row(i).sum();
    }
    const MarkovChain chain(states, P, "test");
    for (double gamma : {0.5, 2.0}) {
      const LmiData d = makeLmiData(
          ExtendedModel(scaleUncertainty(plant, gamma), K, m, Formulation::kDerived, "random"),
          chain);
      const LmiSolution reduced = solveLmiMargin(d, SdpSettings{}, form(LmiForm::kReduced));
      const LmiSolution compact = solveLmiMargin(d, SdpSettings{}, form(LmiForm::kCompact));
      EXPECT_EQ(reduced.status, compact.status) << "trial " << trial << " gamma " << gamma;
      EXPECT_FALSE(reduced.fallback) << "trial " << trial << " gamma " << gamma;
      feasible += compact.status == LmiVerdict::kFeasible;
      infeasible += compact.status == LmiVerdict::kInfeasible;
    }
  }
  // Both verdicts occur, so the comparison is not vacuous.
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

}  // namespace
}  // namespace ncs
