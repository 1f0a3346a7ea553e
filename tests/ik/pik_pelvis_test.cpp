// The ReachLab PIK on the Pelvis body (PikSettings::body.layout): a knee bend seen only through
// the head and wrists is followed by the pelvis and the legs, the feet stay planted, a foot goal
// (a step) moves its ankle and the balance target, and the Paper hierarchy keeps its rigid body.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "pik_test_support.h"
#include "reachlab/ik/pik_solver.h"
#include "shoulder_girdle.h"
#include "tiptoe_goals.h"

namespace reachlab::ik {
namespace {

PikSettings pelvisSettings() {
  PikSettings settings;
  settings.body.layout = BodyLayout::Pelvis;
  return settings;
}

// The head where the skeleton has it and the wrists where the solver's rest posture has them.
EffectorGoals standingGoals(const Skeleton& sk, const PikSolver& solver) {
  EffectorGoals goals;
  goals.head_W = sk.rest(Joint::Head);
  goals.wrist_left_W = solver.kinematics().position(Joint::WristLeft);
  goals.wrist_right_W = solver.kinematics().position(Joint::WristRight);
  return goals;
}

Eigen::Vector3d pelvisCentre(const BodyKinematics& kin) {
  return 0.5 * (kin.position(Joint::HipLeft) + kin.position(Joint::HipRight));
}

// From the rest posture (a cold start of 60 steps) to random knee bends. The wrists chase their
// goals here (wrist_within_reach off): with it on, a goal out of the arm's reach from the rest
// shoulder is asked of the shoulder on the trunk level, below the head, and 41 of the 50 cases
// reached the 2 mm in the 60 steps (measured), a convergence the tracking frames do not need.
TEST(PikPelvis, AKneeBendSeenThroughHeadAndWristsIsFollowedByThePelvisAndLegs) {
  const Skeleton sk = defaultSkeleton(1.75);
  PikSettings settings = pelvisSettings();
  settings.wrist_within_reach = false;
  PikSolver solver(sk, settings);
  ASSERT_EQ(solver.model().layout(), BodyLayout::Pelvis);
  std::mt19937 rng(41);
  int followed = 0;
  constexpr int kCases = 50;
  for (int c = 0; c < kCases; ++c) {
    const BodyVector truth = testing::randomBalancedAngles(solver.model(), rng, 0.4);
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), truth, kin);
    const EffectorGoals goals = testing::wristGoalsOf(kin);
    solver.reset();
    solver.solve(goals, 60);
    const BodyKinematics& got = solver.kinematics();
    const bool wrists = testing::wristError(got, goals) < 2e-3;
    const bool head = std::abs(got.position(Joint::Head).z() - goals.head_W->z()) < 5e-3;
    const bool pelvis = std::abs(pelvisCentre(got).z() - pelvisCentre(kin).z()) < 0.03;
    followed += wrists && head && pelvis;
    if (!(wrists && head && pelvis))
      std::printf("  case %d: wrists %.4f head %.4f pelvis dz %.4f (truth drop %.3f)\n", c,
                  testing::wristError(got, goals), (got.position(Joint::Head) - *goals.head_W).norm(),
                  pelvisCentre(got).z() - pelvisCentre(kin).z(), truth[dofIndex(BodyDof::PelvisHeight)]);
    for (int s = 0; s < 2; ++s) {
      const Side side = static_cast<Side>(s);
      EXPECT_LT((got.position(ankleOf(side)) - sk.rest(ankleOf(side))).norm(), 1e-9);  // planted
      EXPECT_NEAR((got.position(kneeOf(side)) - got.position(hipOf(side))).norm(), sk.thigh_length[s], 1e-9);
    }
  }
  std::printf(
      "[pik pelvis] knee bends followed (wrists < 2 mm, head height < 5 mm, pelvis height < 3 cm): %d of "
      "%d\n",
      followed, kCases);
  EXPECT_GE(followed, 0.9 * kCases);
}

TEST(PikPelvis, AStepMovesTheAnkleAndThePelvisGoesOverTheNewSupport) {
  const Skeleton sk = defaultSkeleton(1.75);
  PikSolver solver(sk, pelvisSettings());
  EffectorGoals goals = standingGoals(sk, solver);
  solver.solve(goals, 30);
  const Eigen::Vector2d before = solver.balanceTarget();
  // A step to the left with the left foot, then the weight on it; the head and wrists go along.
  const Eigen::Vector3d step(0.0, 0.15, 0.0);
  goals.foot_left = FootGoal{sk.rest(Joint::AnkleLeft) + step, true, std::nullopt};
  *goals.head_W += 0.5 * step;
  *goals.wrist_left_W += 0.5 * step;
  *goals.wrist_right_W += 0.5 * step;
  for (int frame = 0; frame < 10; ++frame) solver.solve(goals);
  const BodyKinematics& kin = solver.kinematics();
  EXPECT_LT((kin.position(Joint::AnkleLeft) - goals.foot_left->ankle_W).norm(), 1e-9);
  EXPECT_NEAR(solver.balanceTarget().y() - before.y(), 0.5 * step.y(), 0.01);
  // Balance keeps the CoM within its lateral tolerance of the target; the pelvis moved along.
  EXPECT_LT(std::abs(kin.com_W.y() - solver.balanceTarget().y()),
            solver.settings().balance_lateral_tolerance + 1e-3);
  EXPECT_GT(kin.com_W.y() - before.y(), 0.02);
  EXPECT_GT(pelvisCentre(kin).y() - 0.5 * (sk.rest(Joint::HipLeft) + sk.rest(Joint::HipRight)).y(), 0.015);
}

// Up on the balls of both feet: the balance target moves onto the forefeet and the legged
// body's CoM follows it, standing on the raised ankles.
TEST(PikPelvis, OnTheBallsOfTheFeetTheBalanceTargetIsOverTheForefeet) {
  const Skeleton sk = defaultSkeleton(1.75);
  const FootPrint print;
  const double h = sk.subject_height;
  // The forefoot rule alone: this head goal stays over the standing place while the CoM goes onto
  // the balls, and the head's lead would move the target within the forefoot toward it
  // (TheHeadLeadsTheBalanceTargetForwardWithinTheSupport).
  PikSettings settings = pelvisSettings();
  settings.balance_target.head_lead_gain = 0.0;
  PikSolver solver(sk, settings);
  EffectorGoals goals = standingGoals(sk, solver);
  solver.solve(goals, 30);
  const double ball_x = sk.rest(Joint::AnkleLeft).x() + print.ball * h;
  EXPECT_LT(solver.balanceTarget().x(), ball_x);
  const double rise = testing::raiseBothHeels(sk, 0.35, goals);
  *goals.head_W += Eigen::Vector3d(0.0, 0.0, rise);
  for (int frame = 0; frame < 30; ++frame) solver.solve(goals);
  const BodyKinematics& kin = solver.kinematics();
  EXPECT_NEAR(solver.balanceTarget().x(), ball_x + 0.5 * (print.toe - print.ball) * h, 1e-6);
  EXPECT_NEAR(kin.com_W.x(), solver.balanceTarget().x(), 0.01);
  for (int s = 0; s < 2; ++s)
    EXPECT_LT((kin.position(ankleOf(static_cast<Side>(s))) - goals.foot(s)->ankle_W).norm(), 1e-9) << s;
}

// A weight shift over one leg, seen as the silhouette CoG moving sideways: balance puts the model's
// CoM on it. The stance tolerance (balance_lateral_tolerance, 4 cm) is for a fixed target; with it
// the CoM stopped 4 cm short of a measured one (weight-shift-knee-bend, true goals: 40 mm in every
// frame of the shift).
TEST(PikPelvis, AWeightShiftSeenThroughTheCogPutsTheCentreOfMassOnIt) {
  const Skeleton sk = defaultSkeleton(1.75);
  PikSolver solver(sk, pelvisSettings());
  EffectorGoals goals = standingGoals(sk, solver);
  const Eigen::Vector3d rest_com = solver.kinematics().com_W;
  const Eigen::Vector3d shift(0.0, 0.06, 0.0);
  goals.cog_W = rest_com + shift;
  *goals.head_W += 0.5 * shift;  // the upright trunk goes along, less than the hips
  for (int frame = 0; frame < 30; ++frame) solver.solve(goals);
  const BodyKinematics& kin = solver.kinematics();
  std::printf("[pik pelvis] CoG 60 mm to the left: model CoM %.1f mm, pelvis %.1f mm to the left\n",
              1e3 * (kin.com_W.y() - rest_com.y()),
              1e3 * (pelvisCentre(kin).y() - 0.5 * (sk.rest(Joint::HipLeft) + sk.rest(Joint::HipRight)).y()));
  EXPECT_NEAR(solver.balanceTarget().y(), goals.cog_W->y(), 1e-9);  // inside the support: unclamped
  EXPECT_NEAR(kin.com_W.y(), goals.cog_W->y(), 3e-3);
  EXPECT_LT(std::abs(kin.com_W.x() - solver.balanceTarget().x()), 3e-3);
}

// A wrist goal far out of reach: the legged body reaches toward it at arm's length and settles
// (status Unreachable). Chasing it with the pelvis and the back (wrist_within_reach off), it
// folded and cycled 0.2 m from frame to frame while the legs' range rows were corrected twice
// (spread over the last 20 frames 0.18 m); with the one-sided leg row it settles too (0.5 mm).
double farGoalSpread(bool within_reach, SolveStatus& last_status, double& first, double& last) {
  PikSettings settings = pelvisSettings();
  settings.cold_start_steps = settings.steps;
  settings.wrist_within_reach = within_reach;
  PikSolver solver(defaultSkeleton(1.75), settings);
  const Eigen::Vector3d shoulder = solver.kinematics().position(Joint::ShoulderRight);
  EffectorGoals goals;
  goals.wrist_right_W = shoulder + Eigen::Vector3d(1.5, -0.8, 0.2);  // 1.7 m away
  goals.wrist_left_W = solver.kinematics().position(Joint::WristLeft);
  std::vector<double> distance;
  for (int frame = 0; frame < 80; ++frame) {
    const Posture& p = solver.solve(goals);
    last_status = p.stats.status;
    distance.push_back((p.position(Joint::WristRight) - *goals.wrist_right_W).norm());
  }
  first = distance.front();
  last = distance.back();
  const auto [lo, hi] = std::minmax_element(distance.begin() + 60, distance.end());
  return *hi - *lo;
}

TEST(PikPelvis, AWristGoalOutOfReachIsReachedTowardAndTheBodySettles) {
  SolveStatus status = SolveStatus::NotRun;
  double first = 0.0, last = 0.0;
  const double spread = farGoalSpread(true, status, first, last);
  SolveStatus chased_status = SolveStatus::NotRun;
  double chased_first = 0.0, chased_last = 0.0;
  const double chased = farGoalSpread(false, chased_status, chased_first, chased_last);
  std::printf(
      "[pik pelvis] goal 1.7 m away: distance %.3f -> %.3f m, spread over the last 20 frames %.1f mm "
      "(chased: %.3f -> %.3f m, spread %.1f mm)\n",
      first, last, 1e3 * spread, chased_first, chased_last, 1e3 * chased);
  EXPECT_EQ(status, SolveStatus::Unreachable);
  EXPECT_LT(last, first - 0.3);  // it leaned and reached toward the goal
  EXPECT_LT(spread, 2e-3);
  EXPECT_LT(chased, 2e-3);
  EXPECT_EQ(chased_status, SolveStatus::Unreachable);
}

// A wrist goal just beyond the straight arm (a clicked arm a centimetre or two short): the
// shoulder girdle, which the body model has no dof for, carries the posture's shoulder and arm
// up to kGirdleReach toward it, as the analytic solver's, and the goal counts as reached; a goal
// further than that is met kGirdleReach closer than the arm alone reaches, and is Unreachable.
// The solver's own kinematics (the next frame's start) are the arm's alone.
TEST(PikPelvis, TheShoulderGirdleCarriesTheArmUpToItsReachBeyondIt) {
  const Skeleton sk = defaultSkeleton(1.75);
  for (const double beyond : {0.02, 0.08}) {
    SCOPED_TRACE(beyond);
    PikSolver solver(sk, pelvisSettings());
    EffectorGoals goals = standingGoals(sk, solver);
    const Eigen::Vector3d shoulder = solver.kinematics().position(Joint::ShoulderRight);
    const Eigen::Vector3d down = (*goals.wrist_right_W - shoulder).normalized();
    goals.wrist_right_W = shoulder + (solver.model().armLength(Side::Right) + beyond) * down;
    for (int frame = 0; frame < 30; ++frame) solver.solve(goals);
    const Posture& p = solver.solve(goals);
    const BodyKinematics& kin = solver.kinematics();
    const double arm_alone = (kin.position(Joint::WristRight) - *goals.wrist_right_W).norm();
    const double with_girdle = (p.position(Joint::WristRight) - *goals.wrist_right_W).norm();
    const Eigen::Vector3d shift = p.position(Joint::ShoulderRight) - kin.position(Joint::ShoulderRight);
    EXPECT_NEAR((p.position(Joint::WristRight) - kin.position(Joint::WristRight) - shift).norm(), 0.0, 1e-12)
        << "the arm moves with its shoulder";
    EXPECT_LE(shift.norm(), kGirdleReach + 1e-12);
    EXPECT_NEAR((p.com_W - kin.com_W - solver.model().options().segments.arm * shift).norm(), 0.0, 1e-12);
    EXPECT_EQ(p.position(Joint::ShoulderLeft), kin.position(Joint::ShoulderLeft)) << "within reach: no shift";
    if (beyond < kGirdleReach) {
      EXPECT_LT(with_girdle, 2e-3) << "arm alone " << arm_alone;
      EXPECT_NE(p.stats.status, SolveStatus::Unreachable);
    } else {
      EXPECT_GT(arm_alone, kGirdleReach + 0.01) << "the trunk did not take it all";
      EXPECT_NEAR(arm_alone - with_girdle, kGirdleReach, 1e-9);
      EXPECT_EQ(p.stats.status, SolveStatus::Unreachable);
    }
  }
  // The virtual foot (and the Paper hierarchy on it) chases the goal: no girdle.
  PikSettings virtual_foot;
  virtual_foot.body.layout = BodyLayout::VirtualFoot;
  PikSolver paper(sk, virtual_foot);
  EffectorGoals goals = standingGoals(sk, paper);
  const Eigen::Vector3d shoulder = paper.kinematics().position(Joint::ShoulderRight);
  goals.wrist_right_W = shoulder + (paper.model().armLength(Side::Right) + 0.02) *
                                       (*goals.wrist_right_W - shoulder).normalized();
  const Posture& p = paper.solve(goals);
  EXPECT_EQ(p.position(Joint::ShoulderRight), paper.kinematics().position(Joint::ShoulderRight));
}

// The trunk is asked only for what lies beyond the girdle's reach. A wrist goal straight ahead,
// 2 cm beyond the straight arm (a clicked arm 2 cm short, as the simulated operator's often is),
// leaves the trunk where balance puts it and the girdle carries the arm; asked for all of it, the
// trunk moved the shoulder 20 mm toward it (hanging arms a little beyond the clicked arm: arm-flex
// and elbow-sweep, PIK5 mean of the nine columns 16.4 / 20.0 -> 13.6 / 15.3 mm over ten seeds). A
// goal 8 cm beyond still moves the trunk, by what the girdle cannot carry.
TEST(PikPelvis, AGoalWithinTheGirdlesReachLeavesTheTrunkStanding) {
  const Skeleton sk = defaultSkeleton(1.75);
  for (const double beyond : {0.02, 0.08}) {
    SCOPED_TRACE(beyond);
    PikSolver solver(sk, pelvisSettings());
    BodyVector q = solver.model().restAngles();
    q[dofIndex(BodyDof::ShoulderRightFlexion)] = 1.5;  // straight ahead at shoulder height
    q[dofIndex(BodyDof::ElbowRightFlexion)] = 0.0;
    solver.setJointAngles(q);
    const BodyKinematics start = solver.kinematics();
    const Eigen::Vector3d shoulder = start.position(Joint::ShoulderRight);
    EffectorGoals goals;
    goals.head_W = start.position(Joint::Head);
    goals.wrist_left_W = start.position(Joint::WristLeft);
    const Eigen::Vector3d ahead = (start.position(Joint::WristRight) - shoulder).normalized();
    goals.wrist_right_W = shoulder + (solver.model().armLength(Side::Right) + beyond) * ahead;
    for (int frame = 0; frame < 30; ++frame) solver.solve(goals);
    const double moved = (solver.kinematics().position(Joint::ShoulderRight) - shoulder).norm();
    const double miss = (solver.posture().position(Joint::WristRight) - *goals.wrist_right_W).norm();
    std::printf(
        "[pik pelvis] goal %.0f mm beyond the arm: the shoulder moved %.1f mm, the wrist misses %.1f mm\n",
        1e3 * beyond, 1e3 * moved, 1e3 * miss);
    if (beyond < kGirdleReach) {
      // Balance still moves it a little (the arm ahead carries the CoM forward): 4.6 mm, where
      // asking the trunk for the girdle's share moved it 20 mm.
      EXPECT_LT(moved, 0.008) << "the girdle's share was asked of the trunk";
      EXPECT_LT(miss, 2e-3);
    } else {
      EXPECT_GT(moved, 0.02) << "what the girdle cannot carry is the trunk's";
    }
  }
}

// A hanging arm is nearly straight: its elbow moves ~sqrt(2 δ · upper · fore / arm) off the
// shoulder-wrist line for a shoulder-wrist distance δ short of the arm (2 mm -> ~25 mm). A vision
// head a millimetre or two high used to lift the pelvis (the knees had room to straighten) and the
// shoulders with it; the wrist, held on a higher level, then straightened the arm (arm-flex and
// elbow-sweep left elbow 4-5 -> 22-24 mm). head_height_noise keeps a standing pelvis standing.
double hangingElbowError(double head_height_noise) {
  Skeleton sk = defaultSkeleton(1.75);
  for (int s = 0; s < 2; ++s) sk.thigh_length[s] += 0.01, sk.shank_length[s] += 0.01;  // soft knees
  PikSettings settings = pelvisSettings();
  settings.head_height_noise = head_height_noise;
  PikSolver solver(sk, settings);
  BodyVector truth = solver.model().restAngles();
  truth[dofIndex(BodyDof::ElbowLeftFlexion)] += 0.08;  // hanging, slightly bent
  BodyKinematics kin = testing::standingKinematics(solver.model());
  forwardKinematics(solver.model(), truth, kin);
  EffectorGoals goals = testing::wristGoalsOf(kin);
  goals.head_W->z() += 0.002;  // the vision head's bias
  solver.setJointAngles(truth);
  for (int frame = 0; frame < 90; ++frame) solver.solve(goals);
  return (solver.kinematics().position(Joint::ElbowLeft) - kin.position(Joint::ElbowLeft)).norm();
}

TEST(PikPelvis, AHeadTwoMillimetresHighDoesNotStraightenAHangingArm) {
  const double held = hangingElbowError(PikSettings{}.head_height_noise);
  const double raw = hangingElbowError(0.0);
  std::printf("[pik pelvis] hanging left elbow, head goal 2 mm high: %.1f mm (raw head height: %.1f mm)\n",
              1e3 * held, 1e3 * raw);
  EXPECT_LT(held, 0.005);
  EXPECT_GT(raw, 0.01);  // the regression this guards against, reproduced without the tolerance
}

TEST(PikPelvis, ThePaperHierarchyKeepsTheRigidVirtualFootBody) {
  PikSettings settings = pelvisSettings();
  settings.hierarchy = PikHierarchy::Paper;
  const PikSolver solver(defaultSkeleton(1.75), settings);
  EXPECT_EQ(solver.model().layout(), BodyLayout::VirtualFoot);
  EXPECT_EQ(PikSolver(defaultSkeleton(1.75)).model().layout(), BodyLayout::Pelvis);  // the default
}

// Balance first holds the CoM over the standing support point, but that point is a prior: a
// person leaning across a bench rolls the weight onto the balls of the feet, and the head goal
// (measured to millimetres) then lies where the trunk cannot reach it with the CoM held back
// (reach-deep-bench: PIK head 53 mm behind). head_lead_gain moves the next frame's target forward
// by the head's miss; the target stays inside the support polygon, and the shift goes again when
// the head is met back at the standing place.
// A measured pelvis (vision's hip band) 12 cm forward of the standing one, the head and hands
// carried with it (the whole body leaning over planted feet): the balance target goes where that
// pelvis puts the CoM, the pelvis follows, and the head lead stays at rest meanwhile. With
// pelvis_weight 0 (the default) the same goals leave the target to the head lead.
TEST(PikPelvis, AMeasuredPelvisMovesTheBalanceTargetWhereItPutsTheCentreOfMass) {
  const Skeleton sk = defaultSkeleton(1.75);
  PikSettings following = pelvisSettings(), ignoring = pelvisSettings();
  following.balance_target.pelvis_weight = 1.0;
  ignoring.balance_target.pelvis_weight = 0.0;
  EXPECT_EQ(PikSettings{}.balance_target.pelvis_weight, 0.0) << "off by default (support.h)";
  PikSolver measured(sk, following), ignored(sk, ignoring);
  const EffectorGoals standing = standingGoals(sk, measured);
  measured.solve(standing, 30);
  ignored.solve(standing, 30);
  const Eigen::Vector3d rest_pelvis = pelvisCentre(measured.kinematics());
  const Eigen::Vector3d forward(0.12, 0.0, 0.0);
  EffectorGoals lean = standing;
  lean.head_W = *standing.head_W + 1.6 * forward + Eigen::Vector3d(0, 0, -0.02);
  lean.wrist_left_W = *standing.wrist_left_W + forward;
  lean.wrist_right_W = *standing.wrist_right_W + forward;
  lean.pelvis_W = rest_pelvis + forward;
  for (int frame = 0; frame < 60; ++frame) {
    measured.solve(lean);
    ignored.solve(lean);
  }
  const double followed = pelvisCentre(measured.kinematics()).x() - rest_pelvis.x();
  const double unfollowed = pelvisCentre(ignored.kinematics()).x() - rest_pelvis.x();
  EXPECT_NEAR(followed, forward.x(), 0.015) << "the pelvis goes where it was measured";
  EXPECT_LT(unfollowed, followed - 0.03) << "without it the hips stay back and the trunk bows";
  const SupportPolygon support = supportPolygon(FeetState::standing(sk), sk.subject_height);
  EXPECT_GE(support.depth(measured.balanceTarget()), pelvisSettings().balance_target.margin - 1e-9);
}

TEST(PikPelvis, TheHeadLeadsTheBalanceTargetForwardWithinTheSupport) {
  const Skeleton sk = defaultSkeleton(1.75);
  PikSettings off = pelvisSettings();
  off.balance_target.head_lead_gain = 0.0;
  off.balance_target.head_lead_leak = 0.0;
  PikSettings on = pelvisSettings();
  on.balance_target.head_lead_gain = 0.5;
  on.balance_target.head_lead_leak = 0.1;
  PikSolver held(sk, off), led(sk, on);
  const EffectorGoals standing = standingGoals(sk, held);
  held.solve(standing, 30);
  led.solve(standing, 30);
  const Eigen::Vector2d prior = led.balanceTarget();
  EffectorGoals lean = standing;
  const Eigen::Vector3d forward(0.30, 0.0, -0.12);
  lean.head_W = *standing.head_W + forward;
  lean.wrist_left_W = *standing.head_W + Eigen::Vector3d(0.45, 0.15, -0.55);
  lean.wrist_right_W = *standing.head_W + Eigen::Vector3d(0.60, -0.15, -0.50);
  for (int frame = 0; frame < 60; ++frame) {
    held.solve(lean);
    led.solve(lean);
  }
  const auto miss = [&](PikSolver& s) {
    return (lean.head_W->head<2>() - s.solve(lean).position(Joint::Head).head<2>()).norm();
  };
  const double held_miss = miss(held), led_miss = miss(led);
  ASSERT_GT(held_miss, 0.03) << "the case needs a head the held-back CoM cannot reach";
  EXPECT_LT(led_miss, held_miss / 3.0) << "held " << held_miss << " led " << led_miss;
  EXPECT_NEAR(held.balanceTarget().x(), prior.x(), 1e-9) << "off: the standing support point";
  const Eigen::Vector2d target = led.balanceTarget();
  EXPECT_GT(target.x() - prior.x(), 0.02) << "the target went forward";
  const SupportPolygon support = supportPolygon(FeetState::standing(sk), sk.subject_height);
  EXPECT_GE(support.depth(target), on.balance_target.margin - 1e-9) << "inside the support";
  for (int frame = 0; frame < 90; ++frame) led.solve(standing);
  EXPECT_LT((led.balanceTarget() - prior).norm(), 0.005) << "and back at the standing place";
}

}  // namespace
}  // namespace reachlab::ik
