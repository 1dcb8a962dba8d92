#include <gtest/gtest.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/model/markov_chain.h"

namespace ncs {
namespace {

Eigen::MatrixXd paperP() {
  Eigen::MatrixXd P(3, 3);
  P << 0.4, 0.6, 0.0, 0.2, 0.3, 0.5, 0.2, 0.3, 0.5;
  return P;
}

TEST(MarkovChain, StationaryDistributionIsInvariant) {
  MarkovChain chain({1, 2, 3}, paperP(), "d");
  const Eigen::VectorXd pi = chain.stationary();
  EXPECT_NEAR(pi.sum(), 1.0, 1e-12);
  EXPECT_LT((pi.transpose() * chain.transitionMatrix() - pi.transpose()).norm(), 1e-12);
  // Closed form for this chain: pi = (1/4, 3/8, 3/8)... checked against the balance equations.
  EXPECT_NEAR(pi(0), 0.25, 1e-12);
  EXPECT_NEAR(pi(1), 0.375, 1e-12);
  EXPECT_NEAR(pi(2), 0.375, 1e-12);
}

TEST(MarkovChain, SeededSamplingIsReproducibleAndMatchesTheMatrix) {
  MarkovChain chain({1, 2, 3}, paperP(), "d");
  Rng a(5), b(5), c(6);
  const auto pa = chain.samplePath(200000, a, 0);
  EXPECT_EQ(pa, chain.samplePath(200000, b, 0));
  EXPECT_NE(pa, chain.samplePath(200000, c, 0));
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(3, 3);
  for (size_t i = 1; i < pa.size(); ++i) counts(pa[i - 1] - 1, pa[i] - 1) += 1;
  for (int i = 0; i < 3; ++i) {
    const double n = counts.row(i).sum();
    for (int j = 0; j < 3; ++j) {
      const double p = paperP()(i, j), se = std::sqrt(p * (1 - p) / n);
      EXPECT_NEAR(counts(i, j) / n, p, 5 * se + 1e-12) << i << "," << j;
    }
  }
  EXPECT_EQ(counts(0, 2), 0.0);  // structural zero is never drawn
}

TEST(MarkovChain, RejectsNonStochasticMatricesWithKeyValueAndRule) {
  Eigen::MatrixXd P = paperP();
  P(1, 2) = 0.6;
  try {
    MarkovChain({1, 2, 3}, P, "scn.yaml: delay");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "scn.yaml: delay.transition_matrix[1]");
    EXPECT_NE(e.rule().find("sum to 1"), std::string::npos);
    EXPECT_NE(e.value().find("0.6"), std::string::npos);
  }
  P = paperP();
  P(0, 0) = -0.1;
  P(0, 1) = 1.1;
  EXPECT_THROW(MarkovChain({1, 2, 3}, P, "d"), ConfigError);
  EXPECT_THROW(MarkovChain({1, 2}, paperP(), "d"), ConfigError);
  EXPECT_THROW(MarkovChain({1, 1, 3}, paperP(), "d"), ConfigError);
  EXPECT_THROW(MarkovChain({}, Eigen::MatrixXd(), "d"), ConfigError);
}

TEST(MarkovChain, ChecksTheAgeStructure) {
  EXPECT_TRUE(MarkovChain({1, 2, 3}, paperP(), "d").respectsAgeStructure());
  Eigen::MatrixXd P = paperP();
  P(0, 1) = 0.3;
  P(0, 2) = 0.3;  // age 1 -> 3 jumps by two
  std::string why;
  EXPECT_FALSE(MarkovChain({1, 2, 3}, P, "d").respectsAgeStructure(&why));
  EXPECT_NE(why.find("1 -> 3"), std::string::npos);
}

TEST(MarkovChain, ReducibleChainStillGetsAStationaryDistribution) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd pi = MarkovChain({0, 1}, P, "d").stationary();
  EXPECT_NEAR(pi.sum(), 1.0, 1e-12);
  EXPECT_GE(pi.minCoeff(), 0.0);
}

}  // namespace
}  // namespace ncs
