#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/model/plant_model.h"
#include "ncs_compensation/model/process_noise.h"

namespace ncs {
namespace {

PlantMatrices paperPlant() {
  PlantMatrices p;
  p.A.resize(2, 2);
  p.A << 1.0013, 0.05, 0.05, 1.0013;
  p.B.resize(2, 1);
  p.B << 0.0013, 0.05;
  p.C.resize(1, 2);
  p.C << 0.5, 0.2;
  p.D = 0.1 * Eigen::MatrixXd::Identity(2, 2);
  p.E1.resize(2, 2);
  p.E1 << 0.02, 0.17, 0.15, 0.12;
  p.E2.resize(2, 1);
  p.E2 << 0.1, 0.09;
  return p;
}

TEST(PlantModel, SinUncertaintyFollowsEquationOneAndThree) {
  const PlantMatrices m = paperPlant();
  UncertaintyOptions o;
  o.kind = UncertaintyKind::kSin;
  PlantModel plant(m, Uncertainty(o, 2, 2, "test"));
  Eigen::VectorXd x(2), u(1);
  x << 0.3, -0.7;
  u << 1.5;
  for (int64_t k : {0, 1, 5, 17, -3}) {
    const Eigen::MatrixXd F = std::sin(static_cast<double>(k)) * Eigen::MatrixXd::Identity(2, 2);
    const Eigen::VectorXd expected = (m.A + m.D * F * m.E1) * x + (m.B + m.D * F * m.E2) * u;
    EXPECT_LT((plant.step(x, u, k) - expected).norm(), 1e-15) << "k = " << k;
  }
  EXPECT_NEAR(plant.output(x)(0), 0.5 * 0.3 + 0.2 * -0.7, 1e-15);
}

TEST(PlantModel, ZeroUncertaintyIsTheNominalModel) {
  const PlantMatrices m = paperPlant();
  UncertaintyOptions o;
  o.kind = UncertaintyKind::kZero;
  PlantModel plant(m, Uncertainty(o, 2, 2, "test"));
  Eigen::VectorXd x(2), u(1);
  x << 1.0, 2.0;
  u << -0.5;
  EXPECT_EQ(plant.step(x, u, 3), m.A * x + m.B * u);
}

TEST(PlantModel, ConstantUncertaintyMustSatisfyEquationFour) {
  UncertaintyOptions o;
  o.kind = UncertaintyKind::kConstant;
  o.constant = 0.9 * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_NO_THROW(Uncertainty(o, 2, 2, "s.uncertainty"));
  o.constant(0, 1) = 0.8;  // spectral norm > 1
  try {
    Uncertainty(o, 2, 2, "s.uncertainty");
    FAIL() << "norm > 1 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.uncertainty.constant"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("<= 1"), std::string::npos);
  }
  o.constant = Eigen::MatrixXd::Zero(1, 2);
  EXPECT_THROW(Uncertainty(o, 2, 2, "s"), ConfigError);
}

TEST(PlantModel, RandomUncertaintyIsBoundedAndAFunctionOfKOnly) {
  UncertaintyOptions o;
  o.kind = UncertaintyKind::kRandom;
  o.seed = 42;
  Uncertainty a(o, 2, 3, "t"), b(o, 2, 3, "t");
  // Evaluated in different orders, the same k must give the same F(k).
  const Eigen::MatrixXd f10 = a.at(10);
  for (int64_t k = 0; k < 200; ++k) {
    const Eigen::MatrixXd f = b.at(k);
    EXPECT_LE(spectralNorm(f), 1.0 + 1e-12);
  }
  EXPECT_EQ(b.at(10), f10);
  EXPECT_NE(a.at(11), f10);
  o.seed = 43;
  EXPECT_NE(Uncertainty(o, 2, 3, "t").at(10), f10);
}

TEST(PlantModel, ValidateNamesTheBadMatrix) {
  PlantMatrices m = paperPlant();
  m.E2 = Eigen::MatrixXd::Zero(3, 1);
  try {
    m.validate("scn.yaml: plant");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "scn.yaml: plant.E2");
    EXPECT_EQ(e.value(), "3x1");
  }
  m = paperPlant();
  m.A(0, 0) = std::nan("");
  EXPECT_THROW(m.validate("p"), ConfigError);
  m = paperPlant();
  m.C = Eigen::MatrixXd::Zero(1, 3);
  EXPECT_THROW(m.validate("p"), ConfigError);
}

TEST(PlantModel, ParsesUncertaintyKinds) {
  EXPECT_EQ(parseUncertaintyKind("sin", "k"), UncertaintyKind::kSin);
  EXPECT_EQ(toString(UncertaintyKind::kRandom), "random");
  EXPECT_THROW(parseUncertaintyKind("cos", "k"), ConfigError);
}

}  // namespace
}  // namespace ncs

namespace ncs {
namespace {

TEST(ProcessNoise, DrawsDependOnSeedAndIndexOnlyAndHaveTheCovariance) {
  Eigen::MatrixXd W(2, 2);
  W << 4.0, 1.0, 1.0, 0.5;
  const ProcessNoise noise = ProcessNoise::fromCovariance(W, 3, "W");
  EXPECT_TRUE((noise.G * noise.G.transpose()).isApprox(W, 1e-12));
  // The same (seed, k) gives the same draw in any order; another seed another draw.
  const Eigen::VectorXd w5 = noise.at(5, 2);
  noise.at(4, 2);
  EXPECT_EQ(w5, noise.at(5, 2));
  ProcessNoise other = noise;
  other.seed = 4;
  EXPECT_NE(w5, other.at(5, 2));
  // The sample covariance of 20000 draws is W within a few standard errors.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2, 2);
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd w = noise.at(k, 2);
    S += w * w.transpose();
  }
  S /= n;
  EXPECT_NEAR(S(0, 0), 4.0, 4.0 * 5 * std::sqrt(2.0 / n)) << S;
  EXPECT_NEAR(S(1, 1), 0.5, 0.5 * 5 * std::sqrt(2.0 / n)) << S;
  EXPECT_NEAR(S(0, 1), 1.0, 5 * std::sqrt((4.0 * 0.5 + 1.0) / n)) << S;
  EXPECT_EQ(ProcessNoise{}.at(3, 2), Eigen::VectorXd::Zero(2));
}

TEST(ProcessNoise, RefusesACovarianceThatIsNotSymmetricPositiveSemidefinite) {
  Eigen::MatrixXd asym(2, 2), negative(2, 2);
  asym << 1.0, 0.5, 0.0, 1.0;
  negative << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_THROW(ProcessNoise::fromCovariance(asym, 1, "W"), ConfigError);
  EXPECT_THROW(ProcessNoise::fromCovariance(negative, 1, "W"), ConfigError);
  EXPECT_THROW(ProcessNoise::fromCovariance(Eigen::MatrixXd::Ones(2, 3), 1, "W"), ConfigError);
  try {
    ProcessNoise::fromCovariance(negative, 1, "--W");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--W"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("positive semidefinite"), std::string::npos) << e.what();
  }
  // A singular covariance (noise on one state only) is a valid one.
  Eigen::MatrixXd one = Eigen::MatrixXd::Zero(2, 2);
  one(1, 1) = 0.25;
  const ProcessNoise noise = ProcessNoise::fromCovariance(one, 1, "W");
  EXPECT_DOUBLE_EQ(noise.at(7, 2)(0), 0.0);
  EXPECT_NE(noise.at(7, 2)(1), 0.0);
}

}  // namespace
}  // namespace ncs
