#include "reachlab/ik/dual_solver.h"

#include <gtest/gtest.h>

#include <random>

#include "reachlab/ik/comparison_metrics.h"
#include "support/allocation_counter.h"

namespace reachlab::ik {
namespace {

EffectorGoals reachableGoals(const Skeleton& sk) {
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.03, 0.0, -0.01);
  g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(0.35, 0.05, -0.2);
  g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(0.3, -0.05, -0.25);
  return g;
}

TEST(DualSolver, BothRunsTheAnalyticAndTheNumericSolverOnTheSameGoals) {
  const Skeleton sk = defaultSkeleton();
  DualSolver dual(sk);
  const EffectorGoals g = reachableGoals(sk);
  for (int frame = 0; frame < 10; ++frame) dual.solve(g);
  EXPECT_TRUE(dual.analytic().valid);
  EXPECT_TRUE(dual.numeric().valid);
  EXPECT_EQ(dual.analytic().solver, SolverKind::Analytic);
  EXPECT_EQ(dual.numeric().solver, SolverKind::Numeric);
  for (Side side : {Side::Left, Side::Right}) {
    EXPECT_LT(*wristGoalError(dual.analytic(), g, side), 1e-4);
    EXPECT_LT(*wristGoalError(dual.numeric(), g, side), 5e-3);  // 10 frames × 5 PIK steps from rest
  }
}

TEST(DualSolver, TheSelectionDecidesWhichSlotRuns) {
  const Skeleton sk = defaultSkeleton();
  DualSolver dual(sk, DualSolverSettings{SolverSelection::Analytic, {}, {}});
  const EffectorGoals g = reachableGoals(sk);
  dual.solve(g);
  EXPECT_TRUE(dual.analytic().valid);
  EXPECT_FALSE(dual.numeric().valid);
  EXPECT_EQ(dual.numeric().stats.status, SolveStatus::NotRun);
  EXPECT_FALSE(dual.runs(SolverKind::Numeric));

  dual.setSelection(SolverSelection::Numeric);
  dual.solve(g);
  EXPECT_FALSE(dual.analytic().valid);
  EXPECT_EQ(dual.analytic().stats.status, SolveStatus::NotRun);
  EXPECT_TRUE(dual.numeric().valid);
  EXPECT_NE(dual.numeric().stats.status, SolveStatus::NotRun);

  dual.reset();
  EXPECT_FALSE(dual.numeric().valid);
}

// Any PostureSolver fits a slot: two analytic solvers with the same settings agree exactly;
// an empty slot never runs.
TEST(DualSolver, AcceptsAnyTwoSolvers) {
  const Skeleton sk = defaultSkeleton();
  DualSolver twins(std::make_unique<AnalyticSolver>(sk), std::make_unique<AnalyticSolver>(sk));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> box(-0.4, 0.4);
  for (int frame = 0; frame < 50; ++frame) {
    EffectorGoals g = reachableGoals(sk);
    *g.wrist_left_W += Eigen::Vector3d(box(rng), box(rng), box(rng));
    twins.solve(g);
    for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(twins.analytic().p_W[j], twins.numeric().p_W[j]);
  }
  DualSolver half(std::make_unique<AnalyticSolver>(sk), nullptr);
  half.solve(reachableGoals(sk));
  EXPECT_TRUE(half.analytic().valid);
  EXPECT_FALSE(half.numeric().valid);
  EXPECT_FALSE(half.runs(SolverKind::Numeric));
}

TEST(DualSolver, BadSettingsAreRefusedNamingTheField) {
  DualSolverSettings settings;
  settings.analytic.swivel_fine_step = -1;
  try {
    DualSolver dual(defaultSkeleton(), settings);
    ADD_FAILURE() << "accepted a negative swivel_fine_step";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("swivel_fine_step"), std::string::npos) << e.what();
  }
}

TEST(DualSolver, SolvingBothDoesNotAllocate) {
  const Skeleton sk = defaultSkeleton();
  DualSolver dual(sk);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> box(-0.3, 0.3);
  std::vector<EffectorGoals> frames(50, reachableGoals(sk));
  for (EffectorGoals& g : frames) *g.wrist_right_W += Eigen::Vector3d(box(rng), box(rng), box(rng));
  dual.solve(frames[0]);
  const test::AllocationScope scope;
  for (const EffectorGoals& g : frames) dual.solve(g);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace reachlab::ik
