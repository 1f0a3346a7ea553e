// PikHierarchy: the paper's Table 1 stack stays selectable and blind to the head goal; the
// ReachLab stack follows the head and turns the thorax toward two-handed work in front.
#include <gtest/gtest.h>

#include <cmath>

#include "pik_test_support.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::ik {
namespace {

PikSettings settingsFor(PikHierarchy h) {
  PikSettings s;
  s.hierarchy = h;
  s.elbow_goals = false;  // the observed-elbow level (below the shoulders) is counted apart below
  return s;
}

// Both hands in front of the chest, 40 cm apart, the thorax turned left by `twist`.
BodyVector holdingInFront(const BodyModel& model, double twist) {
  BodyVector q = model.restAngles();
  q[dofIndex(BodyDof::ThoraxTwist)] = twist;
  q[dofIndex(BodyDof::ShoulderLeftFlexion)] = q[dofIndex(BodyDof::ShoulderRightFlexion)] = 0.9;
  q[dofIndex(BodyDof::ElbowLeftFlexion)] = q[dofIndex(BodyDof::ElbowRightFlexion)] = 1.0;
  return q;
}

TEST(PikHierarchy, NamesAndLevels) {
  EXPECT_EQ(hierarchyName(PikHierarchy::Paper), "paper");
  EXPECT_EQ(hierarchyName(PikHierarchy::ReachLab), "reachlab");
  EXPECT_EQ(PikSettings{}.hierarchy, PikHierarchy::ReachLab);
  const Skeleton skeleton = defaultSkeleton();
  EXPECT_EQ(PikSolver(skeleton, settingsFor(PikHierarchy::Paper)).posture().stats.level_count, 3);
  EXPECT_EQ(PikSolver(skeleton, settingsFor(PikHierarchy::ReachLab)).posture().stats.level_count, 4);
  // Extra tasks keep the paper's level numbers: 2 is the shoulders' level in both stacks.
  for (PikHierarchy h : {PikHierarchy::Paper, PikHierarchy::ReachLab}) {
    PikSettings s = settingsFor(h);
    PikExtraTask elbow;
    elbow.joint = Joint::ElbowRight;
    elbow.level = 2;
    s.extra_tasks.push_back(elbow);
    EXPECT_EQ(PikSolver(skeleton, s).posture().stats.level_count, h == PikHierarchy::Paper ? 3 : 4);
    s.extra_tasks.back().level = 3;
    EXPECT_EQ(PikSolver(skeleton, s).posture().stats.level_count, h == PikHierarchy::Paper ? 4 : 5);
  }
  // The observed-elbow tasks add one level below the shoulders in both stacks.
  for (PikHierarchy h : {PikHierarchy::Paper, PikHierarchy::ReachLab}) {
    PikSettings s = settingsFor(h);
    s.elbow_goals = true;
    EXPECT_EQ(PikSolver(skeleton, s).posture().stats.level_count, h == PikHierarchy::Paper ? 4 : 5);
  }
  PikSettings bad = settingsFor(PikHierarchy::ReachLab);
  bad.facing.full_forward = bad.facing.min_forward;
  EXPECT_THROW(PikSolver(skeleton, bad), std::invalid_argument);
  bad = settingsFor(PikHierarchy::ReachLab);
  bad.head.damping = 0.0;
  EXPECT_THROW(PikSolver(skeleton, bad), std::invalid_argument);
  bad = settingsFor(PikHierarchy::ReachLab);
  bad.hierarchy = static_cast<PikHierarchy>(7);
  EXPECT_THROW(PikSolver(skeleton, bad), std::invalid_argument);
}

// Paper: the head goal is not a task, so any head goal gives bit-identical postures.
TEST(PikHierarchy, PaperIgnoresTheHeadGoal) {
  const Skeleton skeleton = defaultSkeleton();
  PikSolver with_head(skeleton, settingsFor(PikHierarchy::Paper));
  PikSolver without(skeleton, settingsFor(PikHierarchy::Paper));
  BodyKinematics kin;
  forwardKinematics(with_head.model(), holdingInFront(with_head.model(), 0.3), kin);
  EffectorGoals goals = testing::wristGoalsOf(kin);
  goals.head_W = *goals.head_W + Eigen::Vector3d(0.1, -0.05, 0.0);
  EffectorGoals no_head = goals;
  no_head.head_W.reset();
  for (int frame = 0; frame < 10; ++frame) {
    with_head.solve(goals);
    without.solve(no_head);
    ASSERT_EQ(with_head.jointAngles(), without.jointAngles()) << frame;
  }
}

// ReachLab: hands held in front of a thorax turned by 0.35 rad turn the model's thorax to
// within a few degrees over a second of frames; the paper's stack, whose shoulders are pulled
// to their calibration spots, leaves it near the rest heading. The head follows its goal.
TEST(PikHierarchy, ReachLabTurnsTheThoraxTowardTwoHandedWork) {
  const Skeleton skeleton = defaultSkeleton();
  PikSolver reachlab(skeleton, settingsFor(PikHierarchy::ReachLab));
  PikSolver paper(skeleton, settingsFor(PikHierarchy::Paper));
  BodyKinematics kin;
  const double twist = 0.35;
  forwardKinematics(reachlab.model(), holdingInFront(reachlab.model(), twist), kin);
  const EffectorGoals goals = testing::wristGoalsOf(kin);
  for (int frame = 0; frame < 30; ++frame) {
    reachlab.solve(goals);
    paper.solve(goals);
  }
  const int t = dofIndex(BodyDof::ThoraxTwist);
  EXPECT_NEAR(reachlab.jointAngles()[t], twist, 0.05);
  EXPECT_LT(std::abs(paper.jointAngles()[t]), 0.15);
  EXPECT_LT(testing::wristError(reachlab.kinematics(), goals), 1e-3);
  EXPECT_LT((reachlab.kinematics().position(Joint::Head) - *goals.head_W).norm(), 0.01);
}

// The facing task only engages while both hands work in front: with one hand hanging at the
// side the stack leaves the twist to the rest attraction, whatever the hands' line says.
TEST(PikHierarchy, FacingIsOffWithOneHandAtTheSide) {
  const Skeleton skeleton = defaultSkeleton();
  PikSolver solver(skeleton, settingsFor(PikHierarchy::ReachLab));
  BodyVector q = holdingInFront(solver.model(), 0.0);
  q[dofIndex(BodyDof::ShoulderLeftFlexion)] = 0.0;
  q[dofIndex(BodyDof::ElbowLeftFlexion)] = solver.model().restAngles()[dofIndex(BodyDof::ElbowLeftFlexion)];
  BodyKinematics kin;
  forwardKinematics(solver.model(), q, kin);
  EffectorGoals goals = testing::wristGoalsOf(kin);
  // Move the hanging hand back 15 cm: the hands' line now points 30° away from the body's
  // lateral axis, which the facing task would follow if it were on.
  goals.wrist_left_W = *goals.wrist_left_W + Eigen::Vector3d(-0.15, 0.0, 0.0);
  goals.head_W.reset();
  for (int frame = 0; frame < 30; ++frame) solver.solve(goals);
  EXPECT_LT(std::abs(solver.jointAngles()[dofIndex(BodyDof::ThoraxTwist)]), 0.1);
}

}  // namespace
}  // namespace reachlab::ik
