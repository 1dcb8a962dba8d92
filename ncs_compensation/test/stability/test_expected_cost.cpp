// The expected cost of the four loops (stability/expected_cost.h): each jump linear model against
// the loop simulator with process noise, step by step, and each J against a Monte Carlo of it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/expected_cost.h"

namespace ncs {
namespace {

/// The paper's plant and chain with F = 0, h = 0 and no warm-up input: every loop starts at rest.
Scenario quietPaper(int64_t steps) {
  Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  s.uncertainty.kind = UncertaintyKind::kZero;
  s.setpoint = SetpointSchedule({{0, Eigen::VectorXd::Zero(1)}}, 1, "test");
  s.steps = steps;
  return s;
}

CostWeights weights() {
  CostWeights w;
  w.Q = Eigen::Matrix2d(Eigen::Vector2d(1.0, 0.5).asDiagonal());
  w.R = Eigen::MatrixXd::Constant(1, 1, 0.1);
  w.W = (Eigen::Matrix2d() << 0.02, 0.005, 0.005, 0.01).finished();
  return w;
}

std::vector<Variant> variants() {
  return allVariants();
}

TEST(ExpectedCost, EachJumpModelReproducesTheLoopSimulatorWithProcessNoise) {
  // From rest ξ(0) = 0; the model propagated with the simulation's ages and the same w(k) must
  // give its X(k) and U(k) to rounding, for every loop.
  for (int m : {1, 3}) {
    Scenario s = quietPaper(80);
    if (m != 3) {
      s.m = s.horizon = m;
      s.age_chain = MarkovChain({1}, Eigen::MatrixXd::Ones(1, 1), "test");
    }
    LoopOptions options = s.loopOptions();
    options.process_noise = ProcessNoise::fromCovariance(weights().W, 11, "test");
    const std::vector<int64_t> ages = s.sampleAges(5);
    for (Variant v : variants()) {
      const LoopResult run =
          simulateLoop(v, s.plantModel(), s.predictor(), s.setpoint, ages, options);
      const JumpLinearModel model = noisyLoopModel(v, s.plant, s.K, s.m, s.age_chain);
      Eigen::VectorXd xi = Eigen::VectorXd::Zero(model.Phi.front().rows());
      double worst = 0.0, scale = 0.0;
      for (size_t k = 0; k < run.rows.size(); ++k) {
        const int mode = v == Variant::kDelayFree ? 0 : s.age_chain.indexOf(run.rows[k].age);
        ASSERT_GE(mode, 0);
        const Eigen::VectorXd x = model.Cx * xi, u = model.Cu[mode] * xi;
        worst = std::max({worst, (x - run.rows[k].x).cwiseAbs().maxCoeff(),
                          (u - run.rows[k].u).cwiseAbs().maxCoeff()});
        scale = std::max(
            {scale, run.rows[k].x.cwiseAbs().maxCoeff(), run.rows[k].u.cwiseAbs().maxCoeff()});
        xi = model.Phi[mode] * xi + model.G * options.process_noise.at(static_cast<int64_t>(k), 2);
      }
      EXPECT_GT(scale, 1e-2) << toString(v);  // the noise moved the loop
      EXPECT_LT(worst, 1e-12 * scale) << toString(v) << " m " << m;
    }
  }
}

TEST(ExpectedCost, EachCostMatchesAMonteCarloOfTheLoopSimulator) {
  const int64_t burn = 100, steps = 300, paths = 1000;
  const Scenario s = quietPaper(steps);
  const CostWeights w = weights();
  const std::vector<SchemeCost> costs = expectedCosts(s.plant, s.K, s.m, s.age_chain, w);
  ASSERT_EQ(costs.size(), 4u);
  for (const SchemeCost& c : costs) {
    ASSERT_TRUE(std::isfinite(c.cost)) << toString(c.variant);
    double sum = 0.0, sum_sq = 0.0;
    for (int64_t p = 0; p < paths; ++p) {
      LoopOptions options = s.loopOptions();
      options.process_noise = ProcessNoise::fromCovariance(w.W, 1000 + p, "test");
      const LoopResult run = simulateLoop(c.variant, s.plantModel(), s.predictor(), s.setpoint,
                                          s.sampleAges(static_cast<uint64_t>(p + 1)), options);
      double path = 0.0;
      for (int64_t k = burn; k < steps; ++k) {
        const StepRecord& row = run.rows[static_cast<size_t>(k)];
        path += row.x.dot(w.Q * row.x) + row.u.dot(w.R * row.u);
      }
      path /= static_cast<double>(steps - burn);
      sum += path;
      sum_sq += path * path;
    }
    const double mean = sum / paths;
    const double se = std::sqrt((sum_sq / paths - mean * mean) / (paths - 1));
    EXPECT_LT(std::abs(mean - c.cost), 3.0 * se)
        << toString(c.variant) << ": J " << c.cost << ", Monte Carlo " << mean << " +- " << se;
    EXPECT_LT(se, 0.05 * c.cost) << toString(c.variant);  // the comparison has teeth
  }
  // The paper's ordering: compensation costs about what the delay-free loop costs, the
  // uncompensated loop more.
  EXPECT_GT(costs[1].cost, costs[2].cost);
  EXPECT_GT(costs[2].cost, costs[0].cost);
}

TEST(ExpectedCost, AnUnstableLoopCostsInfinityAndBadWeightsAreRefused) {
  Scenario s = quietPaper(10);
  const Eigen::MatrixXd K = 3.0 * s.K;  // destabilizes the delayed loops
  const std::vector<SchemeCost> costs = expectedCosts(s.plant, K, s.m, s.age_chain, weights());
  bool any = false;
  for (const SchemeCost& c : costs) {
    EXPECT_EQ(std::isinf(c.cost), !(c.ms_radius < 1.0)) << toString(c.variant);
    any = any || std::isinf(c.cost);
  }
  EXPECT_TRUE(any);
  CostWeights bad = weights();
  bad.W(0, 0) = -1.0;
  try {
    expectedCosts(s.plant, s.K, s.m, s.age_chain, bad);
    ADD_FAILURE() << "a W that is not PSD was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "--W");
    EXPECT_NE(std::string(e.what()).find("positive semidefinite"), std::string::npos);
  }
  bad = weights();
  bad.R = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(expectedCosts(s.plant, s.K, s.m, s.age_chain, bad), ConfigError);
  bad = weights();
  bad.Q = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(expectedCosts(s.plant, s.K, s.m, s.age_chain, bad), ConfigError);
}

}  // namespace
}  // namespace ncs
