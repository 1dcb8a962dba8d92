// The delay-chain fit against its oracles: the closed form on complete data, the nominal coverage
// of its intervals, unbiasedness over gaps (where skipping them is not), structure, prior,
// censoring and the refusals that must happen before Ceres is called.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/fit/age_log_reader.h"
#include "ncs_compensation/fit/fit_report.h"
#include "ncs_compensation/fit/markov_fit.h"
#include "ncs_compensation/model/markov_chain.h"

namespace ncs {
namespace {

MarkovChain paperChain() {
  Eigen::MatrixXd P(3, 3);
  P << 0.4, 0.6, 0.0, 0.2, 0.3, 0.5, 0.2, 0.3, 0.5;
  return MarkovChain({1, 2, 3}, P, "paper");
}

// A seeded path; keep_probability < 1 removes samples at random (the k index keeps the gaps).
AgeTally tallyOf(const std::vector<int>& path, uint64_t seed = 0, double keep_probability = 1.0) {
  AgeTally tally(RecordLocation{"test", true});
  Rng rng(seed);
  for (size_t k = 0; k < path.size(); ++k) {
    if (keep_probability < 1.0 && rng.uniform() >= keep_probability) continue;
    tally.add(static_cast<int64_t>(k), path[k], static_cast<int64_t>(k) + 2);
  }
  return tally;
}

std::vector<int> samplePaper(int64_t length, uint64_t seed) {
  Rng rng(seed);
  return paperChain().samplePath(length, rng);
}

// The oracle on complete data: row-normalized one-step counts.
Eigen::MatrixXd closedForm(const TransitionStatistics& stats) {
  Eigen::MatrixXd P = stats.oneStepCounts();
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) /= P.row(i).sum();
  return P;
}

// Skipping the gaps: every pair of consecutive kept samples taken as one step.
Eigen::MatrixXd naiveSkippingGaps(const TransitionStatistics& stats) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, 3);
  for (const auto& [g, c] : stats.counts) C += c;
  for (Eigen::Index i = 0; i < C.rows(); ++i) C.row(i) /= C.row(i).sum();
  return C;
}

MarkovFitOptions ageOptions() {
  MarkovFitOptions o;
  o.structure = ChainStructure::kAge;
  return o;
}

AgeInputProblem problemOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const AgeInputError& e) {
    return e.problem();
  }
  ADD_FAILURE() << "no AgeInputError";
  return AgeInputProblem::kMissingFile;
}

TEST(MarkovFit, EqualsTheClosedFormOnCompleteData) {
  // A 4-state free chain with a small entry as well as the paper's age chain.
  Eigen::MatrixXd Q(4, 4);
  Q << 0.7, 0.2, 0.05, 0.05, 0.1, 0.1, 0.4, 0.4, 0.3, 0.3, 0.3, 0.1, 0.01, 0.09, 0.5, 0.4;
  const MarkovChain four({0, 1, 2, 3}, Q, "four");
  for (uint64_t seed : {1, 2, 3}) {
    for (int64_t length : {200, 5000, 100000}) {
      for (bool paper : {true, false}) {
        Rng rng(seed);
        const auto path = (paper ? paperChain() : four).samplePath(length, rng);
        MarkovFitOptions options = paper && seed == 2 ? ageOptions() : MarkovFitOptions{};
        const TransitionStatistics stats = summarize(tallyOf(path), options);
        const MarkovFitResult fit = fitMarkovChain(stats, options);
        ASSERT_EQ(fit.solver.termination, "CONVERGENCE");
        const Eigen::MatrixXd oracle = closedForm(stats);
        EXPECT_LE((fit.P - oracle).cwiseAbs().maxCoeff(), 1e-9)
            << "seed " << seed << " N " << length;
        // The Wald interval of the closed form, p +- z sqrt(p (1 - p) / n_i), from Ceres'
        // curvature.
        const double z = normalQuantileTwoSided(0.95);
        const Eigen::VectorXd n = stats.oneStepCounts().rowwise().sum();
        for (Eigen::Index i = 0; i < oracle.rows(); ++i) {
          for (Eigen::Index j = 0; j < oracle.cols(); ++j) {
            const double p = oracle(i, j);
            if (p == 0.0) continue;
            const double se = std::sqrt(p * (1 - p) / n(i));
            EXPECT_NEAR(fit.standard_error(i, j), se, 1e-6 * se) << i << j;
            EXPECT_NEAR(fit.ci_lower(i, j), std::max(0.0, p - z * se), 1e-6 * se);
            EXPECT_NEAR(fit.ci_upper(i, j), std::min(1.0, p + z * se), 1e-6 * se);
          }
        }
        double log_l = 0.0;
        const Eigen::MatrixXd C = stats.oneStepCounts();
        for (Eigen::Index i = 0; i < C.rows(); ++i) {
          for (Eigen::Index j = 0; j < C.cols(); ++j)
            log_l += C(i, j) > 0 ? C(i, j) * std::log(oracle(i, j)) : 0.0;
        }
        EXPECT_NEAR(fit.log_likelihood, log_l, 1e-9 * std::abs(log_l));
      }
    }
  }
  EXPECT_NEAR(normalQuantileTwoSided(0.95), 1.959963984540054, 1e-12);
}

TEST(MarkovFit, IntervalsCoverTheTrueEntriesAtTheNominalRate) {
  // 1000 seeded replicates of 2000 samples. For a correct 95 % interval the number of replicates
  // covering one entry is Binomial(1000, 0.95): sd 0.0069, so 4 sd = +-0.028 bounds each entry's
  // rate (intervals 25 % too narrow cover 0.86, 25 % too wide 0.986: both fail). The estimates
  // themselves must be unbiased within 4 standard errors of their mean.
  const int kReplicates = 1000;
  const Eigen::MatrixXd truth = paperChain().transitionMatrix();
  Eigen::MatrixXd covered = Eigen::MatrixXd::Zero(3, 3), sum = covered, sum_sq = covered;
  for (int r = 0; r < kReplicates; ++r) {
    const TransitionStatistics stats =
        summarize(tallyOf(samplePaper(2000, 1000 + r)), ageOptions());
    const MarkovFitResult fit = fitMarkovChain(stats, ageOptions());
    covered += ((fit.ci_lower.array() <= truth.array()) && (truth.array() <= fit.ci_upper.array()))
                   .cast<double>()
                   .matrix();
    sum += fit.P;
    sum_sq += fit.P.cwiseProduct(fit.P);
  }
  const double sd = std::sqrt(0.95 * 0.05 / kReplicates);
  double pooled = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (truth(i, j) == 0.0) {
        EXPECT_EQ(covered(i, j), kReplicates);  // structural zero: [0, 0] always holds it
        continue;
      }
      const double rate = covered(i, j) / kReplicates;
      pooled += rate / 8.0;
      EXPECT_NEAR(rate, 0.95, 4 * sd) << "entry " << i << j;
      const double mean = sum(i, j) / kReplicates;
      const double spread = std::sqrt(sum_sq(i, j) / kReplicates - mean * mean);
      EXPECT_NEAR(mean, truth(i, j), 4 * spread / std::sqrt(kReplicates)) << "entry " << i << j;
    }
  }
  std::printf("coverage of 95 %% intervals over %d replicates, pooled: %.4f\n", kReplicates,
              pooled);
  // Entries of one row are correlated, so the pooled rate has an sd between 0.0024 and 0.0069.
  EXPECT_NEAR(pooled, 0.95, 0.015);
}

TEST(MarkovFit, GapLikelihoodStaysUnbiasedWhileSkippingGapsDoesNot) {
  // 500 replicates of 3000 samples with 30 % removed at random. The gap likelihood scores a pair
  // g samples apart with (P^g)_ij: its mean estimate must be within 4 standard errors of the truth
  // and its intervals must still cover (pooled rate within 0.03 of nominal: its sd <= 0.01).
  // Taking consecutive kept samples as one step mixes P, P^2, ...: P(1 -> 3) alone is then about
  // 0.3 * 0.7 * 0.5 = 0.1 instead of 0, dozens of standard errors away.
  const int kReplicates = 500;
  const Eigen::MatrixXd truth = paperChain().transitionMatrix();
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(3, 3), sum_sq = sum, naive_sum = sum, naive_sq = sum,
                  covered = sum;
  int64_t gaps = 0, transitions = 0;
  for (int r = 0; r < kReplicates; ++r) {
    const TransitionStatistics stats =
        summarize(tallyOf(samplePaper(3000, 5000 + r), 77 + r, 0.7), ageOptions());
    gaps += stats.n_gaps;
    transitions += stats.n_transitions;
    const MarkovFitResult fit = fitMarkovChain(stats, ageOptions());
    sum += fit.P;
    sum_sq += fit.P.cwiseProduct(fit.P);
    covered += ((fit.ci_lower.array() <= truth.array()) && (truth.array() <= fit.ci_upper.array()))
                   .cast<double>()
                   .matrix();
    const Eigen::MatrixXd naive = naiveSkippingGaps(stats);
    naive_sum += naive;
    naive_sq += naive.cwiseProduct(naive);
  }
  EXPECT_NEAR(static_cast<double>(gaps) / transitions, 0.3, 0.01);  // a removed sample opens a gap
  double worst_naive = 0.0, pooled = 0.0;
  std::printf("entry  truth   gap-fit mean (bias/se)   naive mean (bias/se)\n");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double mean = sum(i, j) / kReplicates;
      const double se =
          std::sqrt(std::max(0.0, sum_sq(i, j) / kReplicates - mean * mean) / kReplicates);
      const double naive = naive_sum(i, j) / kReplicates;
      const double naive_se =
          std::sqrt(std::max(0.0, naive_sq(i, j) / kReplicates - naive * naive) / kReplicates);
      std::printf("P%d%d    %.3f   %.4f (%+6.1f)          %.4f (%+6.1f)\n", i + 1, j + 1,
                  truth(i, j), mean, se > 0 ? (mean - truth(i, j)) / se : 0.0, naive,
                  (naive - truth(i, j)) / naive_se);
      if (truth(i, j) == 0.0) {
        EXPECT_EQ(mean, 0.0);  // structural under --structure age
        continue;
      }
      EXPECT_NEAR(mean, truth(i, j), 4 * se) << "gap fit, entry " << i << j;
      worst_naive = std::max(worst_naive, std::abs(naive - truth(i, j)) / naive_se);
      pooled += covered(i, j) / kReplicates / 8.0;
    }
  }
  const double naive13 = naive_sum(0, 2) / kReplicates;
  EXPECT_GT(naive13, 0.05) << "skipping gaps should invent 1 -> 3 transitions";
  EXPECT_GT(worst_naive, 10.0) << "skipping gaps should be measurably biased";
  EXPECT_NEAR(pooled, 0.95, 0.03);
  std::printf("gap-fit pooled coverage %.4f; naive P13 %.4f; worst naive bias %.1f se\n", pooled,
              naive13, worst_naive);
}

TEST(MarkovFit, AgeStructureKeepsItsZerosAndRefusesImpossibleJumps) {
  const auto path = samplePaper(3000, 9);
  const TransitionStatistics stats = summarize(tallyOf(path), ageOptions());
  const MarkovFitResult fit = fitMarkovChain(stats, ageOptions());
  EXPECT_EQ(fit.P(0, 2), 0.0);
  EXPECT_EQ(fit.ci_lower(0, 2), 0.0);
  EXPECT_EQ(fit.ci_upper(0, 2), 0.0);
  // Free structure on the same data: the entry is estimated (at the boundary), not structural.
  const MarkovFitResult free_fit = fitMarkovChain(summarize(tallyOf(path), {}), {});
  EXPECT_LT(free_fit.P(0, 2), 1e-12);
  EXPECT_GT(free_fit.ci_upper(0, 2), 0.0);

  AgeTally jump(RecordLocation{"jump.csv", true});
  for (int64_t k = 0; k < 4; ++k) jump.add(k, k % 2 ? 3 : 1, k + 2);  // 1 -> 3 in one step
  try {
    summarize(jump, ageOptions());
    FAIL();
  } catch (const AgeInputError& e) {
    EXPECT_EQ(e.problem(), AgeInputProblem::kImpossibleTransition);
    EXPECT_EQ(e.where(), "jump.csv:3");
    EXPECT_NE(e.value().find("1 -> 3 over 1"), std::string::npos) << e.what();
  }
  // Over a gap of two samples an age can grow by two.
  AgeTally gap(RecordLocation{"gap.csv", true});
  for (int64_t k : {0, 1, 2, 4, 5}) gap.add(k, k == 4 ? 3 : (k == 5 ? 1 : 1 + k % 2), k + 2);
  EXPECT_NO_THROW(summarize(gap, ageOptions()));
}

TEST(MarkovFit, PriorGivesTheDirichletPosteriorMode) {
  for (double alpha : {0.5, 3.0}) {
    for (ChainStructure structure : {ChainStructure::kFree, ChainStructure::kAge}) {
      MarkovFitOptions options;
      options.structure = structure;
      options.prior_alpha = alpha;
      const TransitionStatistics stats = summarize(tallyOf(samplePaper(300, 4)), options);
      const MarkovFitResult fit = fitMarkovChain(stats, options);
      const auto allowed = allowedEntries(stats.states, structure);
      const Eigen::MatrixXd C = stats.oneStepCounts();
      for (Eigen::Index i = 0; i < 3; ++i) {
        const double a = static_cast<double>(allowed.row(i).count());
        for (Eigen::Index j = 0; j < 3; ++j) {
          // Dirichlet(alpha + 1) prior: posterior mode (C + alpha) / (n + a alpha).
          const double mode =
              allowed(i, j) ? (C(i, j) + alpha) / (C.row(i).sum() + a * alpha) : 0.0;
          EXPECT_NEAR(fit.P(i, j), mode, 1e-9) << alpha << " " << i << j;
        }
      }
      if (structure == ChainStructure::kFree) {
        EXPECT_GT(fit.P(0, 2), 0.0);  // never seen, pulled up by the prior
      }
      // The likelihood reported is that of the data alone, lower than at the plain ML estimate.
      EXPECT_LT(fit.log_likelihood, fitMarkovChain(stats, {}).log_likelihood);
    }
  }
}

TEST(MarkovFit, AgesAboveTheTopStateAreCensoredNotDropped) {
  const auto path = samplePaper(4000, 11);
  MarkovFitOptions options;
  options.states = {1, 2};
  const TransitionStatistics stats = summarize(tallyOf(path), options);
  const int64_t threes = std::count(path.begin(), path.end(), 3);
  EXPECT_EQ(stats.n_censored, threes);
  EXPECT_EQ(stats.censored_ages.at(3), threes);
  EXPECT_EQ(stats.n_samples, 4000);
  EXPECT_EQ(stats.n_transitions, 3999);
  // The top state means "2 or more": the closed form of the lumped sequence.
  std::vector<int> lumped = path;
  for (int& a : lumped) a = std::min(a, 2);
  const Eigen::MatrixXd oracle = closedForm(summarize(tallyOf(lumped), {}));
  EXPECT_LE((fitMarkovChain(stats, options).P - oracle).cwiseAbs().maxCoeff(), 1e-9);

  // States that leave out an observed age below the top one are refused, naming it.
  options.states = {2, 3};
  EXPECT_EQ(problemOf([&] { summarize(tallyOf(path), options); }),
            AgeInputProblem::kStatesExcludeAges);
  options.states = {1, 3};
  try {
    summarize(tallyOf(path), options);
    FAIL();
  } catch (const AgeInputError& e) {
    EXPECT_NE(e.value().find("age 2 ("), std::string::npos) << e.what();
    EXPECT_NE(e.value().find("first at test:"), std::string::npos) << e.what();
  }
}

TEST(MarkovFit, UnobservedRowsAreUniformValidAndListed) {
  MarkovFitOptions options;
  options.states = {0, 1, 2, 3};
  options.structure = ChainStructure::kAge;
  const TransitionStatistics stats = summarize(tallyOf(samplePaper(1000, 3)), options);
  const MarkovFitResult fit = fitMarkovChain(stats, options);
  ASSERT_EQ(fit.unobserved_rows, std::vector<int64_t>{0});
  EXPECT_EQ(fit.P(0, 0), 0.5);  // age structure: 0 -> 0 or 1
  EXPECT_EQ(fit.P(0, 1), 0.5);
  EXPECT_EQ(fit.ci_upper(0, 1), 1.0);
  EXPECT_EQ(fit.ci_upper(0, 2), 0.0);
  EXPECT_NO_THROW(MarkovChain({0, 1, 2, 3}, fit.P, "fit"));
}

TEST(MarkovFit, FitYamlIsReadBackByTheChainReaderBitForBit) {
  const TransitionStatistics stats = summarize(tallyOf(samplePaper(500, 8), 3, 0.8), {});
  const MarkovFitResult fit = fitMarkovChain(stats, {});
  const std::string text = fitYaml(FitSource{"x.csv", "csv", "age", true}, stats, {}, fit);
  const YamlReader yaml = YamlReader::fromString(text, "fit.yaml");
  const std::vector<int64_t> states = yaml.getIntList("states");
  const MarkovChain chain(std::vector<int>(states.begin(), states.end()),
                          yaml.getMatrix("transition_matrix"), "fit.yaml");
  EXPECT_EQ(chain.transitionMatrix(), fit.P);
  EXPECT_EQ(yaml.getInt("n_gaps"), stats.n_gaps);
  EXPECT_EQ(yaml.getInt("n_transitions"), stats.n_transitions);
  EXPECT_EQ(yaml.getMatrix("ci_upper"), fit.ci_upper);
  EXPECT_EQ(yaml.child("solver").getString("termination"), "CONVERGENCE");
  const Eigen::MatrixXd C = stats.oneStepCounts();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(yaml.node()["counts"][i][j].Scalar(),
                std::to_string(static_cast<long long>(C(i, j))));
    }
  }
  EXPECT_TRUE(yaml.node()["gap_counts"].IsSequence());
  EXPECT_GT(yaml.node()["gap_counts"].size(), 0u);
}

TEST(MarkovFit, SolverOutcomesOtherThanConvergenceAreErrors) {
  MarkovFitOptions options;
  options.max_iterations = 1;  // Ceres stops with NO_CONVERGENCE, whose solution is "usable"
  const TransitionStatistics stats = summarize(tallyOf(samplePaper(500, 8)), options);
  try {
    fitMarkovChain(stats, options);
    FAIL();
  } catch (const MarkovFitError& e) {
    EXPECT_NE(std::string(e.what()).find("NO_CONVERGENCE"), std::string::npos) << e.what();
  }
}

TEST(MarkovFit, LongGapsAreScoredExactly) {
  // Gaps of 1000 samples: (P^1000)_ij is the stationary distribution; they carry almost no
  // information, so the fit stays at the one-step closed form of the rest.
  auto path = samplePaper(3000, 21);
  AgeTally tally(RecordLocation{"long", true});
  for (int64_t k = 0; k < 3000; ++k)
    tally.add(k < 1500 ? k : k + 1000, path[static_cast<size_t>(k)], k);
  const TransitionStatistics stats = summarize(tally, {});
  EXPECT_EQ(stats.n_gaps, 1);
  EXPECT_EQ(stats.n_missing, 1000);
  const MarkovFitResult fit = fitMarkovChain(stats, {});
  EXPECT_LE((fit.P - closedForm(stats)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(MarkovFit, RefusesInputWithNothingToFit) {
  AgeTally empty(RecordLocation{"e.csv", true});
  EXPECT_EQ(problemOf([&] { summarize(empty, {}); }), AgeInputProblem::kEmpty);
  AgeTally one(RecordLocation{"one.csv", true});
  one.add(0, 2, 2);
  EXPECT_EQ(problemOf([&] { summarize(one, {}); }), AgeInputProblem::kEmpty);
  AgeTally negative(RecordLocation{"n.csv", true});
  EXPECT_EQ(problemOf([&] { negative.add(0, -2, 5); }), AgeInputProblem::kNegativeAge);
  AgeTally backwards(RecordLocation{"b.csv", true});
  backwards.add(5, 1, 2);
  EXPECT_EQ(problemOf([&] { backwards.add(5, 1, 3); }), AgeInputProblem::kMalformed);
}

}  // namespace
}  // namespace ncs
