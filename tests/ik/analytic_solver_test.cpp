#include "reachlab/ik/analytic_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ik/analytic_test_support.h"
#include "support/allocation_counter.h"

namespace reachlab::ik {
namespace {

using testing::angleBetween;
using testing::ArmTruth;
using testing::armTruth;
using testing::randomEuler;
using testing::randomRotation;

constexpr double kPi = 3.14159265358979323846;

void expectFinite(const Posture& p) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_TRUE(p.p_W[j].allFinite()) << jointName(Joint(j));
    EXPECT_TRUE(p.R_W[j].coeffs().allFinite()) << jointName(Joint(j));
  }
  EXPECT_TRUE(p.com_W.allFinite());
}

double elbowFlexionOf(const Posture& p, Side side) {
  const Eigen::Vector3d upper = p.position(elbowOf(side)) - p.position(shoulderOf(side));
  const Eigen::Vector3d fore = p.position(wristOf(side)) - p.position(elbowOf(side));
  return angleBetween(upper, fore);
}

AnalyticSettings paperTrunk() {
  AnalyticSettings settings;
  settings.trunk_model = AnalyticTrunkModel::Paper;
  return settings;
}

TEST(AnalyticSolver, ResetGivesTheCalibrationPostureAndItsCentreOfMass) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSolver solver(sk, paperTrunk());
  const Posture& p = solver.posture();
  EXPECT_TRUE(p.valid);
  EXPECT_EQ(p.solver, SolverKind::Analytic);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_LT((p.p_W[j] - sk.rest_W[j]).norm(), 1e-12) << jointName(Joint(j));
    EXPECT_LT(p.R_W[j].angularDistance(Eigen::Quaterniond::Identity()), 1e-12) << jointName(Joint(j));
  }
  const Eigen::Vector3d expected =
      0.5 * (sk.rest(Joint::Foot) + 0.70 * (sk.rest(Joint::Back) - sk.rest(Joint::Foot))) +
      0.25 * 0.5 * (sk.rest(Joint::Back) + sk.rest(Joint::Thorax)) +
      0.25 * 0.5 * (sk.rest(Joint::Thorax) + sk.rest(Joint::Neck));
  EXPECT_LT((p.com_W - expected).norm(), 1e-12);
}

// Goals from random arm postures inside the joint limits, with a random trunk: the wrist must
// land on the goal and the elbow take exactly the law-of-cosines flexion.
TEST(AnalyticSolver, ReachableGoalsAreMetWithTheLawOfCosinesElbow) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSettings settings = paperTrunk();
  settings.use_cog = false;  // trunk in calibration orientation: it follows the head only
  AnalyticSolver solver(sk, settings);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> flex(settings.elbow_min + 0.02, settings.elbow_max - 0.02);
  std::uniform_real_distribution<double> shift(-0.3, 0.3);
  double worst_error = 0.0, worst_flexion = 0.0;
  int converged = 0;
  const int cases = 2000;
  for (int trial = 0; trial < cases; ++trial) {
    const Eigen::Vector3d head = sk.rest(Joint::Head) + Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
    EffectorGoals goals;
    goals.head_W = head;
    std::array<ArmTruth, 2> truth;
    for (int s = 0; s < 2; ++s) {
      truth[s] = armTruth(sk, Side(s), randomEuler(rng, settings.shoulder_limits, 0.02), flex(rng),
                          Eigen::Matrix3d::Identity(), head);
    }
    goals.wrist_left_W = truth[0].wrist;
    goals.wrist_right_W = truth[1].wrist;
    const Posture& p = solver.solve(goals);
    converged += p.stats.status == SolveStatus::Converged;
    for (int s = 0; s < 2; ++s) {
      const Side side = Side(s);
      worst_error = std::max(worst_error, (p.position(wristOf(side)) - truth[s].wrist).norm());
      const double l1 = sk.upper_arm_length[s], l2 = sk.forearm_length[s];
      const double d = (truth[s].wrist - p.position(shoulderOf(side))).norm();
      const double law = std::acos((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2));
      worst_flexion = std::max(worst_flexion, std::abs(elbowFlexionOf(p, side) - law));
      EXPECT_NEAR(solver.armState(side).flexion, law, 1e-12);
    }
  }
  EXPECT_LT(worst_error, 1e-4);    // the bound; measured ~1e-15 (no clamp moves a reachable goal)
  EXPECT_LT(worst_flexion, 1e-7);  // measured from positions: acos near 0 amplifies rounding
  EXPECT_EQ(converged, cases);
  RecordProperty("worst_wrist_error_m", std::to_string(worst_error * 1e12) + "e-12");
}

// The sampled coarse-to-fine search against brute force at 0.001 rad, on random goals inside and
// outside the reachable range, both arms.
TEST(AnalyticSolver, SwivelSearchFindsTheGlobalMinimumOfItsCost) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSolver solver(sk);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> box(-0.7, 0.7);
  int cases = 0, found = 0, within_resolution = 0;
  double worst_excess = 0.0, worst_infeasible_excess = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const Side side = Side(trial % 2);
    const Eigen::Vector3d goal_T(box(rng), box(rng), box(rng));
    if (goal_T.norm() < 0.05) continue;
    ++cases;
    double brute = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 6284; ++k) brute = std::min(brute, solver.swivelCost(side, goal_T, k * 0.001));
    const double chosen = solver.swivelCost(side, goal_T, solver.searchSwivel(side, goal_T));
    // A quadratic bowl sampled every 0.01 rad can sit at most 0.005 rad from the optimum; the
    // brute grid's own 0.0005 rad error is smaller. 1e-3 relative is far below either basin gap.
    double arg = 0;
    for (int k = 0; k < 6284; ++k)
      if (solver.swivelCost(side, goal_T, k * 0.001) == brute) arg = k * 0.001;
    const double psi = solver.searchSwivel(side, goal_T);
    const double gap = std::abs(std::remainder(psi - arg, 2 * kPi));
    const double excess = (chosen - brute) / std::max(1.0, brute);
    worst_excess = std::max(worst_excess, excess);
    // Found: the same cost within 1e-3 (a smooth bowl sampled every 0.01 rad), or the brute-force
    // minimiser within one fine step (a kink near the Euler gimbal lock, resolved to 0.01 rad).
    // Inside the limits every normalised Euler term is at most 1, so cost <= 3; above that the
    // goal is only reachable outside the limits and the arm is clamped to them anyway: there
    // the penalised cost has several narrow basins, and 5 % is accepted (worst recorded).
    const bool feasible = brute <= 3.0;
    if (!feasible && gap > solver.settings().swivel_fine_step + 1e-9)  // another basin than brute force's
      worst_infeasible_excess = std::max(worst_infeasible_excess, excess);
    const bool ok = excess <= (feasible ? 1e-3 : 5e-2) || gap <= solver.settings().swivel_fine_step + 1e-9;
    found += ok;
    within_resolution += !(excess <= 1e-3) && ok;
    if (!ok)
      ADD_FAILURE() << "side " << int(side) << " goal " << goal_T.transpose() << ": brute " << brute << " at "
                    << arg << ", chosen " << chosen << " at " << psi;
  }
  RecordProperty("kinks_resolved_to_fine_step", within_resolution);
  RecordProperty("worst_relative_excess_other_basin_outside_limits", std::to_string(worst_infeasible_excess));
  EXPECT_EQ(found, cases) << "worst relative excess " << worst_excess;
}

// Trunk: synthetic head/CoG/hands from a known trunk rotation (flexion and twist: the lateral
// axis stays horizontal, as the hand heuristic assumes).
TEST(AnalyticSolver, TrunkAxesAreRecoveredFromHeadCogAndHands) {
  const Skeleton sk = defaultSkeleton(1.75);
  for (double weight : {1.0, 0.5}) {
    AnalyticSettings settings = paperTrunk();
    settings.trunk_hand_weight = weight;
    AnalyticSolver solver(sk, settings);
    const Eigen::Vector3d rest_com = solver.posture().com_W;
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> yaw(-1.2, 1.2), pitch(-0.2, 0.8), shift(-0.3, 0.3);
    double worst = 0.0;
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch(rng), Eigen::Vector3d::UnitY()))
                                    .toRotationMatrix();
      const Eigen::Vector3d t(shift(rng), shift(rng), 0.0);
      const auto place = [&](Joint j) -> Eigen::Vector3d {
        return rest_com + t + R * (sk.rest(j) - rest_com);
      };
      EffectorGoals goals;
      goals.head_W = place(Joint::Head);
      goals.cog_W = rest_com + t;
      goals.wrist_left_W = place(Joint::WristLeft);
      goals.wrist_right_W = place(Joint::WristRight);
      solver.reset();
      // With w < 1 the lateral axis moves toward the hands by a fraction per frame.
      const int frames = weight == 1.0 ? 1 : 25;
      for (int f = 0; f < frames; ++f) solver.solve(goals);
      const Posture& p = solver.posture();
      EXPECT_EQ(p.stats.status, SolveStatus::Converged);
      const Eigen::Matrix3d got = p.R_W[index(Joint::Thorax)].toRotationMatrix();
      worst = std::max({worst, angleBetween(got * Eigen::Vector3d::UnitZ(), R * Eigen::Vector3d::UnitZ()),
                        angleBetween(got * Eigen::Vector3d::UnitY(), R * Eigen::Vector3d::UnitY())});
      EXPECT_LT((p.position(Joint::Head) - *goals.head_W).norm(), 1e-12);
    }
    EXPECT_LT(worst, 0.5 * kPi / 180.0) << "weight " << weight;
  }
}

// Any trunk rotation, lateral bending included: the longitudinal axis is exactly head − CoG.
TEST(AnalyticSolver, LongitudinalAxisFollowsHeadMinusCog) {
  const Skeleton sk = defaultSkeleton(1.8);
  AnalyticSolver solver(sk, paperTrunk());
  const Eigen::Vector3d rest_com = solver.posture().com_W;
  const Eigen::Vector3d rest_up = (sk.rest(Joint::Head) - rest_com).normalized();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Matrix3d R = randomRotation(rng, 1.2);
    EffectorGoals goals;
    goals.cog_W = rest_com;
    goals.head_W = rest_com + R * (sk.rest(Joint::Head) - rest_com);
    const Posture& p = solver.solve(goals);
    EXPECT_LT(angleBetween(p.R_W[index(Joint::Back)] * rest_up, *goals.head_W - *goals.cog_W), 1e-9);
  }
}

TEST(AnalyticSolver, WithoutCogTheTrunkKeepsItsCalibrationOrientation) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSettings settings = paperTrunk();
  settings.use_cog = false;
  AnalyticSolver solver(sk, settings);
  EffectorGoals goals;
  goals.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.2, -0.1, -0.05);
  goals.cog_W = Eigen::Vector3d(0.5, 0.3, 0.4);  // ignored in this variant
  const Posture& p = solver.solve(goals);
  EXPECT_LT(p.R_W[index(Joint::Thorax)].angularDistance(Eigen::Quaterniond::Identity()), 1e-15);
  EXPECT_LT((p.position(Joint::Back) - sk.rest(Joint::Back) - Eigen::Vector3d(0.2, -0.1, -0.05)).norm(),
            1e-12);
}

// Translating every input translates the posture (and its CoM) and leaves the frames alone.
TEST(AnalyticSolver, TranslatingAllInputsTranslatesThePosture) {
  const Skeleton sk = defaultSkeleton();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> box(-0.6, 0.6);
  for (int trial = 0; trial < 200; ++trial) {
    // The paper's trunk has no floor; the balanced one keeps its foot on it.
    AnalyticSolver a(sk, paperTrunk()), b(sk, paperTrunk());
    const Eigen::Vector3d t(3 * box(rng), 3 * box(rng), box(rng));
    EffectorGoals g;
    g.head_W = sk.rest(Joint::Head) + 0.2 * Eigen::Vector3d(box(rng), box(rng), box(rng));
    g.cog_W = a.posture().com_W + 0.2 * Eigen::Vector3d(box(rng), box(rng), box(rng));
    g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(box(rng), box(rng), box(rng));
    g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(box(rng), box(rng), box(rng));
    EffectorGoals h = g;
    *h.head_W += t;
    *h.cog_W += t;
    *h.wrist_left_W += t;
    *h.wrist_right_W += t;
    const Posture& pa = a.solve(g);
    const Posture& pb = b.solve(h);
    EXPECT_EQ(pa.stats.status, pb.stats.status);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_LT((pb.p_W[j] - pa.p_W[j] - t).norm(), 1e-9) << jointName(Joint(j));
      EXPECT_LT(pb.R_W[j].angularDistance(pa.R_W[j]), 1e-9) << jointName(Joint(j));
    }
    EXPECT_LT((pb.com_W - pa.com_W - t).norm(), 1e-9);
  }
}

TEST(AnalyticSolver, UnreachableGoalStretchesTheArmTowardIt) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  int unreachable = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Side side = Side(trial % 2);
    const Eigen::Vector3d direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    EffectorGoals goals;
    const Eigen::Vector3d shoulder = sk.rest(shoulderOf(side));
    (side == Side::Left ? goals.wrist_left_W : goals.wrist_right_W) = shoulder + 1.5 * direction;
    solver.reset();
    const Posture& p = solver.solve(goals);
    expectFinite(p);
    ASSERT_EQ(p.stats.status, SolveStatus::Unreachable);
    ++unreachable;
    const Eigen::Vector3d arm = p.position(wristOf(side)) - p.position(shoulderOf(side));
    if (p.stats.clamped_joints == 0) {  // within the shoulder limits: exactly toward the goal
      EXPECT_NEAR(arm.norm(), sk.upper_arm_length[int(side)] + sk.forearm_length[int(side)], 1e-12);
      EXPECT_LT(angleBetween(arm, direction), 1e-9);
    }
  }
  EXPECT_EQ(unreachable, 200);
}

TEST(AnalyticSolver, DegenerateInputsGiveAStatusAndNoNaN) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk, paperTrunk());
  // Hand on the shoulder: closer than the fully flexed arm can fold.
  EffectorGoals on_shoulder;
  on_shoulder.wrist_left_W = sk.rest(Joint::ShoulderLeft);
  on_shoulder.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(1e-12, 0, 0);
  const Posture& p = solver.solve(on_shoulder);
  expectFinite(p);
  EXPECT_EQ(p.stats.status, SolveStatus::Unreachable);
  EXPECT_NEAR(solver.armState(Side::Left).flexion, solver.settings().elbow_max, 1e-12);

  // Head on the CoG: no longitudinal axis; the previous orientation is kept, the head followed.
  solver.reset();
  EffectorGoals tilted;
  tilted.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.2, 0, -0.05);
  tilted.cog_W = solver.posture().com_W;
  const Eigen::Quaterniond before = solver.solve(tilted).R_W[index(Joint::Thorax)];
  EffectorGoals same;
  same.head_W = Eigen::Vector3d(0.1, 0.1, 1.0);
  same.cog_W = same.head_W;
  const Posture& q = solver.solve(same);
  expectFinite(q);
  EXPECT_EQ(q.stats.status, SolveStatus::Singular);
  EXPECT_LT(q.R_W[index(Joint::Thorax)].angularDistance(before), 1e-15);
  EXPECT_LT((q.position(Joint::Head) - *same.head_W).norm(), 1e-12);

  // Hands exactly opposite the body's lateral axis with w = 0.5: T vanishes, the current axis is kept.
  solver.reset();
  EffectorGoals crossed;
  crossed.head_W = sk.rest(Joint::Head);
  crossed.cog_W = solver.posture().com_W;
  crossed.wrist_left_W = Eigen::Vector3d(0.3, -0.1, 1.2);
  crossed.wrist_right_W = Eigen::Vector3d(0.3, 0.1, 1.2);
  const Posture& c = solver.solve(crossed);
  expectFinite(c);
  EXPECT_LT(c.R_W[index(Joint::Thorax)].angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
}

TEST(AnalyticSolver, NonFiniteInputKeepsTheLastValidPosture) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  EffectorGoals good;
  good.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.05, 0, 0);
  good.wrist_left_W = Eigen::Vector3d(0.4, 0.2, 1.1);
  const Posture before = solver.solve(good);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (int field = 0; field < 5; ++field) {
      EffectorGoals g = good;
      g.wrist_right_W = Eigen::Vector3d(0.4, -0.2, 1.1);
      g.cog_W = Eigen::Vector3d(0, 0, 1);
      g.pelvis_W = Eigen::Vector3d(0, 0, 0.93);
      std::optional<Eigen::Vector3d>* target[5] = {&g.head_W, &g.wrist_left_W, &g.wrist_right_W, &g.cog_W,
                                                   &g.pelvis_W};
      (**target[field]).y() = bad;
      const Posture& p = solver.solve(g);
      EXPECT_EQ(p.stats.status, SolveStatus::InvalidInput);
      EXPECT_TRUE(p.valid);
      for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(p.p_W[j], before.p_W[j]) << jointName(Joint(j));
    }
  }
}

// A lost wrist keeps its arm where it was relative to the trunk while the trunk moves.
TEST(AnalyticSolver, MissingWristKeepsThatArmRelativeToTheTrunk) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head);
  g.cog_W = solver.posture().com_W;
  g.wrist_left_W = Eigen::Vector3d(0.45, 0.25, 1.2);
  g.wrist_right_W = Eigen::Vector3d(0.35, -0.3, 1.0);
  const Posture first = solver.solve(g);
  const auto local = [](const Posture& p, Joint j) -> Eigen::Vector3d {
    return p.R_W[index(Joint::Thorax)].conjugate() * (p.position(j) - p.position(Joint::Neck));
  };
  EffectorGoals moved = g;
  moved.wrist_left_W.reset();
  moved.head_W = *g.head_W + Eigen::Vector3d(0.15, 0.05, -0.1);
  const Posture& second = solver.solve(moved);
  EXPECT_GT(second.R_W[index(Joint::Thorax)].angularDistance(first.R_W[index(Joint::Thorax)]), 0.05);
  EXPECT_LT((local(second, Joint::ElbowLeft) - local(first, Joint::ElbowLeft)).norm(), 1e-12);
  EXPECT_LT((local(second, Joint::WristLeft) - local(first, Joint::WristLeft)).norm(), 1e-12);
  EXPECT_LT((second.position(Joint::WristRight) - *moved.wrist_right_W).norm(), 1e-4);
}

// Whatever the goals, the shoulder Euler angles and the elbow stay inside their limits.
TEST(AnalyticSolver, JointLimitsHoldForAnyGoal) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  const AnalyticSettings& s = solver.settings();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> box(-0.9, 0.9);
  int clamped = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    EffectorGoals g;
    g.head_W = sk.rest(Joint::Head);
    g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(box(rng), box(rng), box(rng));
    g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(box(rng), box(rng), box(rng));
    const Posture& p = solver.solve(g);
    expectFinite(p);
    clamped += p.stats.clamped_joints > 0;
    for (Side side : {Side::Left, Side::Right}) {
      const AnalyticArmState& arm = solver.armState(side);
      const std::array<double, 3> e = AnalyticSolver::shoulderEuler(side, arm.R_TS);
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(e[k], s.shoulder_limits.min[k] - 1e-7);
        EXPECT_LE(e[k], s.shoulder_limits.max[k] + 1e-7);
      }
      EXPECT_GE(elbowFlexionOf(p, side), s.elbow_min - 1e-7);
      EXPECT_LE(elbowFlexionOf(p, side), s.elbow_max + 1e-7);
    }
  }
  EXPECT_GT(clamped, 0);  // the box reaches behind the back: some goals need the limits
}

// The Euler extraction (polynomial atan2) inverts the y-x-z composition on both sides.
TEST(AnalyticSolver, ShoulderEulerInvertsTheComposition) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> a(-3.1, 3.1), b(-1.55, 1.55);
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  for (int trial = 0; trial < 5000; ++trial) {
    const std::array<double, 3> e = {a(rng), b(rng), a(rng)};
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const std::array<double, 3> left = AnalyticSolver::shoulderEuler(Side::Left, R);
    const std::array<double, 3> right = AnalyticSolver::shoulderEuler(Side::Right, M * R * M);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(left[k], e[k], 1e-7);
      EXPECT_NEAR(right[k], e[k], 1e-7);
    }
  }
}

TEST(AnalyticSolver, SolveDoesNotAllocate) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> box(-0.5, 0.5);
  std::vector<EffectorGoals> frames(200);
  for (EffectorGoals& g : frames) {
    g.head_W = sk.rest(Joint::Head) + 0.1 * Eigen::Vector3d(box(rng), box(rng), box(rng));
    g.cog_W = solver.posture().com_W + 0.1 * Eigen::Vector3d(box(rng), box(rng), box(rng));
    if (box(rng) > -0.4)
      g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(box(rng), box(rng), box(rng));
    if (box(rng) > -0.4)
      g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(box(rng), box(rng), box(rng));
  }
  solver.solve(frames[0]);
  const test::AllocationScope scope;
  for (const EffectorGoals& g : frames) solver.solve(g);
  solver.reset();
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace reachlab::ik
