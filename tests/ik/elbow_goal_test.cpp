// The optional observed-elbow goal (EffectorGoals::elbow_*): both solvers move the elbow to an
// observed one on its swivel circle while the wrists stay on their goals, and a goal of low
// confidence moves it less.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::ik {
namespace {

EffectorGoals wristGoals(const Skeleton& sk) {
  EffectorGoals g;
  g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(0.3, 0.05, -0.25);
  g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(0.3, -0.05, -0.25);
  return g;
}

// The elbow swung outward (world −y for the right arm) by `angle` about the shoulder–wrist axis.
Eigen::Vector3d swungOut(const Posture& p, double angle) {
  const Eigen::Vector3d s = p.position(Joint::ShoulderRight), w = p.position(Joint::WristRight);
  const Eigen::Vector3d e = p.position(Joint::ElbowRight);
  const Eigen::Vector3d n = (w - s).normalized();
  const Eigen::Vector3d a = s + Eigen::AngleAxisd(angle, n) * (e - s);
  const Eigen::Vector3d b = s + Eigen::AngleAxisd(-angle, n) * (e - s);
  return a.y() < b.y() ? a : b;
}

TEST(ElbowGoal, AnalyticSwivelFollowsTheObservedElbow) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  EffectorGoals g = wristGoals(sk);
  const Posture free = solver.solve(g);
  const Eigen::Vector3d observed = swungOut(free, 0.8);
  ASSERT_GT((observed - free.position(Joint::ElbowRight)).norm(), 0.1);
  g.elbow_right = ElbowGoal{observed, 1.0};
  const Posture& with = solver.solve(g);
  EXPECT_LT((with.position(Joint::ElbowRight) - observed).norm(), 0.01);
  EXPECT_LT((with.position(Joint::WristRight) - *g.wrist_right_W).norm(), 1e-4);
  // The other arm had no elbow goal: unchanged.
  EXPECT_LT((with.position(Joint::ElbowLeft) - free.position(Joint::ElbowLeft)).norm(), 1e-9);
  // A weak goal moves the elbow part of the way.
  g.elbow_right = ElbowGoal{observed, 0.02};
  const double weak = (solver.solve(g).position(Joint::ElbowRight) - observed).norm();
  EXPECT_GT(weak, 0.01);
  EXPECT_LT(weak, (free.position(Joint::ElbowRight) - observed).norm());
  // Bad confidences are rejected like non-finite goals.
  g.elbow_right = ElbowGoal{observed, 0.0};
  EXPECT_EQ(solver.solve(g).stats.status, SolveStatus::InvalidInput);
}

TEST(ElbowGoal, PikMovesTheElbowInTheWristsNullSpace) {
  const Skeleton sk = defaultSkeleton();
  PikSolver solver(sk);
  EffectorGoals g = wristGoals(sk);
  for (int frame = 0; frame < 60; ++frame) solver.solve(g);
  const Posture free = solver.posture();
  const Eigen::Vector3d observed = swungOut(free, 0.6);
  g.elbow_right = ElbowGoal{observed, 1.0};
  for (int frame = 0; frame < 60; ++frame) solver.solve(g);
  const Posture& with = solver.posture();
  EXPECT_LT((with.position(Joint::ElbowRight) - observed).norm(), 0.03);
  EXPECT_LT((with.position(Joint::WristRight) - *g.wrist_right_W).norm(), 0.001);
  EXPECT_LT((with.position(Joint::WristLeft) - *g.wrist_left_W).norm(), 0.001);

  // Switched off in the settings: the goal is ignored.
  PikSettings off;
  off.elbow_goals = false;
  PikSolver ignoring(sk, off);
  for (int frame = 0; frame < 60; ++frame) ignoring.solve(g);
  EXPECT_GT((ignoring.posture().position(Joint::ElbowRight) - observed).norm(), 0.05);
}

}  // namespace
}  // namespace reachlab::ik
