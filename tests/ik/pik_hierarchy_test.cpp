// PikHierarchy: the paper's Table 1 stack stays selectable and blind to the head goal; the
// ReachLab stack follows the head and turns the thorax toward two-handed work in front.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pik_test_support.h"
#include "reachlab/ik/body_mass.h"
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
  bad.facing.symmetry_scale = -0.01;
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
  BodyKinematics kin = testing::standingKinematics(with_head.model());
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
  BodyKinematics kin = testing::standingKinematics(reachlab.model());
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
// On the virtual-foot body, whose twist nothing else moves (the legged body's pelvis turns with
// the hands' reach, so its thorax twist is not the facing task's alone).
TEST(PikHierarchy, FacingIsOffWithOneHandAtTheSide) {
  const Skeleton skeleton = defaultSkeleton();
  PikSettings settings = settingsFor(PikHierarchy::ReachLab);
  settings.body.layout = BodyLayout::VirtualFoot;
  PikSolver solver(skeleton, settings);
  BodyVector q = holdingInFront(solver.model(), 0.0);
  q[dofIndex(BodyDof::ShoulderLeftFlexion)] = 0.0;
  q[dofIndex(BodyDof::ElbowLeftFlexion)] = solver.model().restAngles()[dofIndex(BodyDof::ElbowLeftFlexion)];
  BodyKinematics kin = testing::standingKinematics(solver.model());
  forwardKinematics(solver.model(), q, kin);
  EffectorGoals goals = testing::wristGoalsOf(kin);
  // Move the hanging hand back 15 cm: the hands' line now points 30° away from the body's
  // lateral axis, which the facing task would follow if it were on.
  goals.wrist_left_W = *goals.wrist_left_W + Eigen::Vector3d(-0.15, 0.0, 0.0);
  goals.head_W.reset();
  for (int frame = 0; frame < 30; ++frame) solver.solve(goals);
  EXPECT_LT(std::abs(solver.jointAngles()[dofIndex(BodyDof::ThoraxTwist)]), 0.1);
}

// One hand reaching past the other is not two-handed work, whatever their line says: the right
// arm ahead at shoulder height, the left hand at the chest. Their line turns ~30° from
// the body's lateral axis; the facing task stays off (the hands do not mirror each other across
// the trunk axis, the analytic's §5.1 test). Without that test (symmetry_scale 0) it turns the
// thorax toward that line (reach-deep-bench, seed 1: the shoulders' line 20°, the shoulders 124 / 64 mm off).
// Virtual foot, as above, so the twist is the facing task's alone.
TEST(PikHierarchy, FacingIsOffWhenOneHandReachesPastTheOther) {
  const Skeleton skeleton = defaultSkeleton();
  auto twistAfter = [&](double symmetry_scale) {
    PikSettings settings = settingsFor(PikHierarchy::ReachLab);
    settings.body.layout = BodyLayout::VirtualFoot;
    settings.facing.symmetry_scale = symmetry_scale;
    PikSolver solver(skeleton, settings);
    BodyVector q = holdingInFront(solver.model(), 0.0);
    q[dofIndex(BodyDof::ShoulderRightFlexion)] = 1.5;
    q[dofIndex(BodyDof::ElbowRightFlexion)] = 0.3;
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), q, kin);
    EffectorGoals goals = testing::wristGoalsOf(kin);
    goals.head_W.reset();
    for (int frame = 0; frame < 60; ++frame) solver.solve(goals);
    EXPECT_LT(testing::wristError(solver.kinematics(), goals), 1e-3);
    return solver.jointAngles()[dofIndex(BodyDof::ThoraxTwist)];
  };
  const double gated = twistAfter(PikFacingSettings{}.symmetry_scale);
  const double ungated = twistAfter(0.0);
  std::printf("[facing] one hand past the other: thorax twist %.3f rad (without the mirror test %.3f)\n",
              gated, ungated);
  EXPECT_LT(std::abs(gated), 0.06);
  EXPECT_GT(std::abs(ungated), 0.12);
  EXPECT_GT(std::abs(ungated), 3.0 * std::abs(gated));
}

// Mass model: the ReachLab stack balances the whole body (head and arms included), so a
// forward reach with the right arm moves the hips back and keeps the true whole-body CoM over
// the foot; the paper's trunk-only masses (its stack's default) see no reason to move.
TEST(PikHierarchy, FullBodyMassesMoveTheHipsBackOnAForwardReach) {
  const Skeleton skeleton = defaultSkeleton();
  PikSettings full = settingsFor(PikHierarchy::ReachLab);
  full.body.layout = BodyLayout::VirtualFoot;  // balance onto the rest CoM (the legged body's target moves)
  PikSettings trunk_only = full;
  trunk_only.body.mass_model = BodyMassModel::Paper;
  PikSolver full_solver(skeleton, full), trunk_solver(skeleton, trunk_only);
  EXPECT_EQ(full_solver.model().massModel(), BodyMassModel::FullBody);
  EXPECT_EQ(PikSolver(skeleton, settingsFor(PikHierarchy::Paper)).model().massModel(), BodyMassModel::Paper);
  BodyVector q = full_solver.model().restAngles();
  q[dofIndex(BodyDof::ShoulderRightFlexion)] = 1.5;  // arm straight ahead at shoulder height
  BodyKinematics kin = testing::standingKinematics(full_solver.model());
  forwardKinematics(full_solver.model(), q, kin);
  EffectorGoals goals = testing::wristGoalsOf(kin);
  goals.head_W.reset();
  for (int frame = 0; frame < 60; ++frame) {
    full_solver.solve(goals);
    trunk_solver.solve(goals);
  }
  const Eigen::Vector3d rest_com =
      centreOfMass(skeleton.rest_W, massPoints(BalanceMasses{}), full_solver.model().forwardScaled());
  auto whole_body_com_miss = [&](const PikSolver& solver) {
    const Eigen::Vector3d com =
        centreOfMass(solver.kinematics().p_W, massPoints(BalanceMasses{}), solver.model().forwardScaled());
    return (com - rest_com).head<2>().norm();
  };
  const double back_rest = skeleton.rest(Joint::Back).x();
  EXPECT_LT(testing::wristError(full_solver.kinematics(), goals), 1e-3);
  EXPECT_LT(whole_body_com_miss(full_solver), 1e-3);
  EXPECT_LT(full_solver.kinematics().position(Joint::Back).x(), back_rest - 0.008);
  EXPECT_GT(whole_body_com_miss(trunk_solver), 0.008);
  EXPECT_GT(trunk_solver.kinematics().position(Joint::Back).x(), back_rest - 0.003);
  std::printf("[balance] forward reach: back joint %.1f mm (full body) vs %.1f mm (trunk only) from rest\n",
              1e3 * (full_solver.kinematics().position(Joint::Back).x() - back_rest),
              1e3 * (trunk_solver.kinematics().position(Joint::Back).x() - back_rest));
}

// The stance tolerance: an arm raised sideways moves the whole-body CoM ≈ 1.5 cm to the side,
// inside the 4 cm the balance task leaves free; with a strict goal (tolerance 0) the hips shift
// away from the arm to bring it back.
TEST(PikHierarchy, ASidewaysArmDoesNotShiftTheHipsWithinTheStance) {
  const Skeleton skeleton = defaultSkeleton();
  PikSettings tolerant = settingsFor(PikHierarchy::ReachLab);
  PikSettings strict = tolerant;
  strict.balance_lateral_tolerance = 0.0;
  PikSolver tolerant_solver(skeleton, tolerant), strict_solver(skeleton, strict);
  BodyVector q = tolerant_solver.model().restAngles();
  q[dofIndex(BodyDof::ShoulderRightAbduction)] = 1.5;  // right arm out sideways
  BodyKinematics kin = testing::standingKinematics(tolerant_solver.model());
  forwardKinematics(tolerant_solver.model(), q, kin);
  EffectorGoals goals = testing::wristGoalsOf(kin);
  goals.head_W.reset();
  for (int frame = 0; frame < 60; ++frame) {
    tolerant_solver.solve(goals);
    strict_solver.solve(goals);
  }
  const double back_rest = skeleton.rest(Joint::Back).y();
  // The posture's wrists: on legs the shoulder girdle carries a straight arm the last
  // centimetres (a goal at arm's length from a shoulder that moved a little).
  const Posture& tolerant_posture = tolerant_solver.posture();
  EXPECT_LT((tolerant_posture.position(Joint::WristRight) - *goals.wrist_right_W).norm(), 1e-3);
  EXPECT_LT((tolerant_posture.position(Joint::WristLeft) - *goals.wrist_left_W).norm(), 1e-3);
  const double tolerant_shift = tolerant_solver.kinematics().position(Joint::Back).y() - back_rest;
  const double strict_shift = strict_solver.kinematics().position(Joint::Back).y() - back_rest;
  std::printf("[stance] sideways arm: back joint %+.1f mm (4 cm tolerance) vs %+.1f mm (strict)\n",
              1e3 * tolerant_shift, 1e3 * strict_shift);
  EXPECT_GT(strict_shift, tolerant_shift + 0.008);  // the strict goal pushes the hips away from the arm
}

}  // namespace
}  // namespace reachlab::ik
