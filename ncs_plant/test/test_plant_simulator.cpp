#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>

#include "ncs_plant/plant_simulator.h"

namespace ncs {
namespace {

PlantModel scalarPlant() {
  PlantMatrices m;
  m.A = Eigen::MatrixXd::Constant(1, 1, 0.5);
  m.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.D = Eigen::MatrixXd::Constant(1, 1, 0.1);
  m.E1 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.E2 = Eigen::MatrixXd::Constant(1, 1, 0.0);
  UncertaintyOptions o;
  o.kind = UncertaintyKind::kZero;
  return PlantModel(m, Uncertainty(o, 1, 1, "t"));
}

TEST(SampleClock, MapsIndicesAndTimes) {
  SampleClock clock(100.0, 0.02);
  EXPECT_DOUBLE_EQ(clock.instantOf(0), 100.0);
  EXPECT_DOUBLE_EQ(clock.instantOf(-4), 99.92);
  EXPECT_EQ(clock.indexAt(100.0 + 0.02 * 7 + 0.01), 7);
  EXPECT_EQ(clock.indexAt(99.99), -1);
}

TEST(PlantSimulator, AddsTheScenarioDisturbancesBeforeSampling) {
  // As the offline simulator: X(k) += x at instant k, so the sample of k sees it.
  PlantSimulator sim(scalarPlant(), 0,
                     {Disturbance{0, Eigen::VectorXd::Constant(1, 0.25)},
                      Disturbance{2, Eigen::VectorXd::Constant(1, 1.0)}});
  EXPECT_DOUBLE_EQ(sim.sample().x(0), 0.25);
  sim.step(Eigen::VectorXd::Zero(1));  // x = 0.125
  EXPECT_DOUBLE_EQ(sim.sample().x(0), 0.125);
  sim.step(Eigen::VectorXd::Zero(1));  // x = 0.0625 + 1
  EXPECT_DOUBLE_EQ(sim.sample().x(0), 1.0625);
}

TEST(PlantSimulator, StepsWithTheAppliedValueAndHoldsOnADeadlineMiss) {
  PlantSimulator sim(scalarPlant(), -4);
  Sample s = sim.sample();
  EXPECT_EQ(s.k, -4);
  EXPECT_EQ(s.sequence, 0u);
  EXPECT_DOUBLE_EQ(s.x(0), 0.0);
  sim.step(Eigen::VectorXd::Constant(1, 2.0));  // x = 0.5*0 + 2
  EXPECT_DOUBLE_EQ(sim.state()(0), 2.0);
  const PlantStep miss = sim.step(std::nullopt);  // hold u = 2: x = 1 + 2
  EXPECT_TRUE(miss.deadline_miss);
  EXPECT_DOUBLE_EQ(miss.u(0), 2.0);
  EXPECT_DOUBLE_EQ(sim.state()(0), 3.0);
  EXPECT_EQ(sim.deadlineMisses(), 1u);
  const PlantStep bad = sim.step(Eigen::VectorXd::Constant(2, 1.0));  // wrong size
  EXPECT_TRUE(bad.deadline_miss);
  EXPECT_EQ(sim.rejectedInputs(), 1u);
  EXPECT_EQ(sim.k(), -1);
  EXPECT_EQ(sim.sample().sequence, 1u);
}

TEST(PlantSimulator, WithAnOperatingPointItStartsThereAndStepsOnTheDeviations) {
  // x(k+1) = x_op + 0.5 (x - x_op) + (u - u_op): at rest at x_op = 2 held by u_op = 3.
  PlantModel plant = scalarPlant();
  plant.setOperatingPoint(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 3.0));
  PlantSimulator sim(plant, -4);
  EXPECT_EQ(sim.sample().x(0), 2.0);
  EXPECT_EQ(sim.step(std::nullopt).u(0), 3.0);  // nothing applied yet: u_op is held
  EXPECT_EQ(sim.sample().x(0), 2.0);
  sim.step(Eigen::VectorXd::Constant(1, 4.0));  // 2 + 0.5 * 0 + (4 - 3)
  EXPECT_DOUBLE_EQ(sim.sample().x(0), 3.0);
  sim.step(Eigen::VectorXd::Constant(1, 3.0));  // 2 + 0.5 * 1 + 0
  EXPECT_DOUBLE_EQ(sim.sample().x(0), 2.5);
  EXPECT_THROW(plant.setOperatingPoint(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncs
