// The exact mean-square test on systems with known answers, and against simulated second moments.
#include <gtest/gtest.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {
namespace {

MarkovChain chain2(double p11, double p22) {
  Eigen::MatrixXd P(2, 2);
  P << p11, 1.0 - p11, 1.0 - p22, p22;
  return MarkovChain({1, 2}, P, "test");
}

TEST(MeanSquare, StableModesCanMakeAnUnstableJumpSystem) {
  Eigen::MatrixXd A1(2, 2), A2(2, 2);
  A1 << 0.5, 2.0, 0.0, 0.5;
  A2 << 0.5, 0.0, 2.0, 0.5;
  const MeanSquareResult r = meanSquareStability({A1, A2}, chain2(0.0, 0.0));
  EXPECT_NEAR(r.mode_radii[0], 0.5, 1e-12);
  EXPECT_NEAR(r.mode_radii[1], 0.5, 1e-12);
  // Strict alternation: T² = diag((A2A1)⊗(A2A1), (A1A2)⊗(A1A2)), so ρ(T) = ρ(A2 A1).
  EXPECT_NEAR(r.radius, spectralRadius(A2 * A1), 1e-9);
  EXPECT_GT(r.radius, 1.0);
  EXPECT_FALSE(r.stable());
}

TEST(MeanSquare, UnstableModesCanMakeAStableJumpSystem) {
  Eigen::MatrixXd A1 = Eigen::Vector2d(2.0, 0.1).asDiagonal(),
                  A2 = Eigen::Vector2d(0.1, 2.0).asDiagonal();
  const MarkovChain chain = chain2(0.1, 0.1);
  const MeanSquareResult r = meanSquareStability({A1, A2}, chain);
  EXPECT_NEAR(r.mode_radii[0], 2.0, 1e-12);
  EXPECT_NEAR(r.mode_radii[1], 2.0, 1e-12);
  // Diagonal modes decouple: coordinate c obeys the scalar jump system with a_i = A_i(c, c),
  // whose second moment operator is Pᵀ diag(a_i²) (2×2, the same for both coordinates here).
  Eigen::MatrixXd scalar =
      chain.transitionMatrix().transpose() * Eigen::Vector2d(4.0, 0.01).asDiagonal();
  EXPECT_NEAR(r.radius, spectralRadius(scalar), 1e-9);
  EXPECT_LT(r.radius, 1.0);
  EXPECT_TRUE(r.stable());
}

TEST(MeanSquare, AModeNoTransitionEntersDoesNotCount) {
  // State 3 is left for good after one step: its wildly unstable mode must not matter.
  Eigen::MatrixXd P(3, 3);
  P << 0.5, 0.5, 0.0, 0.5, 0.5, 0.0, 0.5, 0.5, 0.0;
  const MarkovChain with(std::vector<int>{1, 2, 3}, P, "test");
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 1, 0.9),
                  b = Eigen::MatrixXd::Constant(1, 1, 0.3),
                  wild = Eigen::MatrixXd::Constant(1, 1, 50.0);
  const MeanSquareResult r = meanSquareStability({a, b, wild}, with);
  Eigen::MatrixXd P2(2, 2);
  P2 << 0.5, 0.5, 0.5, 0.5;
  const MeanSquareResult without = meanSquareStability({a, b}, MarkovChain({1, 2}, P2, "test"));
  EXPECT_NEAR(r.radius, without.radius, 1e-12);
  EXPECT_TRUE(r.stable());
  EXPECT_NEAR(r.stationary(2), 0.0, 1e-12);
  EXPECT_NEAR(r.mode_radii[2], 50.0, 1e-12);
}

TEST(MeanSquare, TransientModesStillCount) {
  // State 2 is transient (stationary probability 0) but stays 0.9 of the time while there.
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 0.0, 0.1, 0.9;
  const MarkovChain chain({1, 2}, P, "test");
  const MeanSquareResult r = meanSquareStability(
      {Eigen::MatrixXd::Constant(1, 1, 0.5), Eigen::MatrixXd::Constant(1, 1, 1.2)}, chain);
  EXPECT_NEAR(r.stationary(1), 0.0, 1e-12);
  EXPECT_NEAR(r.radius, 0.9 * 1.44, 1e-12);  // triangular T: its diagonal is 0.25, 1.296
  EXPECT_FALSE(r.stable());
}

TEST(MeanSquare, OperatorPropagatesTheExactSecondMoments) {
  // E[Z Zᵀ 1{r = j}] over every path of a 3-step horizon equals T³ applied to the initial moments.
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const ExtendedModel model(s.plant, s.K, s.m, Formulation::kDerived, "paper");
  const auto modes = nominalModes(model, s.age_chain);
  const Eigen::MatrixXd T = secondMomentOperator(modes, s.age_chain);
  const Eigen::Index N = model.extendedSize(), S = s.age_chain.size();
  Eigen::VectorXd z0 = Eigen::VectorXd::LinSpaced(N, 1.0, -0.5);
  Eigen::VectorXd q(S * N * N);
  const Eigen::VectorXd pi0 = Eigen::Vector3d(0.2, 0.3, 0.5);
  const Eigen::MatrixXd zz = z0 * z0.transpose();
  for (Eigen::Index i = 0; i < S; ++i)
    q.segment(i * N * N, N * N) = pi0(i) * Eigen::Map<const Eigen::VectorXd>(zz.data(), N * N);
  const Eigen::VectorXd predicted = T * (T * (T * q));
  Eigen::VectorXd exact = Eigen::VectorXd::Zero(S * N * N);
  const Eigen::MatrixXd& P = s.age_chain.transitionMatrix();
  for (int i0 = 0; i0 < S; ++i0)
    for (int i1 = 0; i1 < S; ++i1)
      for (int i2 = 0; i2 < S; ++i2)
        for (int i3 = 0; i3 < S; ++i3) {
          const double p = pi0(i0) * P(i0, i1) * P(i1, i2) * P(i2, i3);
          if (p == 0.0) continue;
          const Eigen::VectorXd z = modes[i2] * (modes[i1] * (modes[i0] * z0));
          const Eigen::MatrixXd m = p * z * z.transpose();
          exact.segment(i3 * N * N, N * N) += Eigen::Map<const Eigen::VectorXd>(m.data(), N * N);
        }
  EXPECT_LT((predicted - exact).norm(), 1e-12 * exact.norm());
}

TEST(MeanSquare, PaperScenarioIsMeanSquareStableNominally) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const ExtendedModel model(s.plant, s.K, s.m, Formulation::kDerived, "paper");
  const MeanSquareResult r = meanSquareStability(nominalModes(model, s.age_chain), s.age_chain);
  // Nominally the prediction is exact, so X follows A − BK whatever the ages.
  Eigen::MatrixXd closed = s.plant.A - s.plant.B * s.K;
  EXPECT_GE(r.radius, spectralRadius(closed) * spectralRadius(closed) - 1e-12);
  EXPECT_LT(r.radius, 1.0);
  ASSERT_EQ(r.mode_radii.size(), 3u);
}

TEST(MeanSquare, RadiusIsNotAlwaysTheClosedLoopRadiusSquared) {
  // Π(r) is block triangular (X row over the error rows), so ρ(T) = max(ρ(A − BK)², the error
  // block's radius); the paper's K makes the first win, a faster K on the same plant and chain
  // lets the error block dominate: ρ(A − BK)² = 0.536 but ρ(T) = 0.846.
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  Eigen::MatrixXd K(1, 2);
  K << 30.0, 10.0;
  const ExtendedModel model(s.plant, K, s.m, Formulation::kDerived, "fast gain");
  const double closed = spectralRadius(s.plant.A - s.plant.B * K);
  for (MsMethod method : {MsMethod::kKrylov, MsMethod::kDense}) {
    const MeanSquareResult r =
        meanSquareStability(nominalModes(model, s.age_chain), s.age_chain, method);
    EXPECT_NEAR(closed * closed, 0.5360510, 1e-6);
    EXPECT_NEAR(r.radius, 0.8464233, 1e-6) << toString(method);
    EXPECT_GT(r.radius, closed * closed + 0.3);
  }
  // The paper's K: equal, a property of this example.
  const ExtendedModel paper(s.plant, s.K, s.m, Formulation::kDerived, "paper");
  const double paper_closed = spectralRadius(s.plant.A - s.plant.B * s.K);
  EXPECT_NEAR(meanSquareStability(nominalModes(paper, s.age_chain), s.age_chain).radius,
              paper_closed * paper_closed, 1e-9);
}

TEST(MeanSquare, KrylovRadiusEqualsTheDenseOneOnRandomSystems) {
  Rng rng(5);
  int unstable = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int s = 1 + trial % 4, N = 1 + trial % 5;
    Eigen::MatrixXd P(s, s);
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j)
        P(i, j) = rng.uniform(0.0, 1.0) < 0.3 ? 0.0 : rng.uniform(0.0, 1.0);
      if (P.row(i).sum() == 0.0) P(i, i) = 1.0;
      P.row(i) /= P.row(i).sum();
    }
    std::vector<int> states;
    std::vector<Eigen::MatrixXd> modes;
    const double scale = rng.uniform(0.3, 1.5);
    for (int i = 0; i < s; ++i) {
      states.push_back(i + 1);
      Eigen::MatrixXd M(N, N);
      for (int a = 0; a < N; ++a)
        for (int b = 0; b < N; ++b) M(a, b) = scale * rng.uniform(-1.0, 1.0);
      modes.push_back(M);
    }
    const MarkovChain chain(states, P, "random");
    const double dense = meanSquareStability(modes, chain, MsMethod::kDense).radius;
    const double krylov = meanSquareStability(modes, chain, MsMethod::kKrylov).radius;
    EXPECT_NEAR(krylov, dense, 1e-9 * std::max(1.0, dense)) << "trial " << trial;
    EXPECT_EQ(krylov < 1.0, dense < 1.0) << "trial " << trial;
    unstable += dense >= 1.0;
  }
  EXPECT_GT(unstable, 5);  // both verdicts occur
  EXPECT_LT(unstable, 35);
}

TEST(MeanSquare, BadInputIsRefused) {
  const MarkovChain chain = chain2(0.5, 0.5);
  try {
    meanSquareStability({Eigen::MatrixXd::Ones(2, 3), Eigen::MatrixXd::Ones(2, 3)}, chain);
    FAIL() << "non-square mode accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "mode 1");
    EXPECT_NE(e.rule().find("square"), std::string::npos);
  }
  EXPECT_THROW(meanSquareStability({Eigen::MatrixXd::Ones(2, 2)}, chain), ConfigError);
  EXPECT_THROW(
      meanSquareStability({Eigen::MatrixXd::Ones(2, 2), Eigen::MatrixXd::Ones(3, 3)}, chain),
      ConfigError);
  Eigen::MatrixXd bad(2, 2);
  bad << 0.5, 0.6, 0.5, 0.5;
  EXPECT_THROW(MarkovChain({1, 2}, bad, "fit.yaml"), ConfigError);
}

}  // namespace
}  // namespace ncs
