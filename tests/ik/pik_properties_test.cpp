// PIK properties: strict priority, joint limits after every iteration, the §6.3 observer,
// unreachable goals settling without oscillation, a lost wrist dropping its rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

#include "pik_test_support.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/prioritized_ik.h"

namespace reachlab::ik {
namespace {

using testing::randomBalancedAngles;
using testing::withinLimits;

// Fills a 15-dof solver with the body's CoM / wrist / shoulder Jacobians at q and random errors.
struct BodyLevels {
  PrioritizedIk<kBodyDofs> ik{kBodyDofs};
  int com, wrist_l, wrist_r, shoulder_l, shoulder_r;
  BodyLevels() {
    com = ik.addTask({0, 2, 1e-3});
    wrist_l = ik.addTask({1, 3, 1e-3});
    wrist_r = ik.addTask({1, 3, 1e-3});
    shoulder_l = ik.addTask({2, 3, 0.05});
    shoulder_r = ik.addTask({2, 3, 0.05});
  }
  void load(const BodyModel& model, const BodyVector& q, std::mt19937& rng) {
    BodyKinematics kin = testing::standingKinematics(model);
    forwardKinematics(model, q, kin);
    PointJacobian J;
    std::normal_distribution<double> n(0.0, 0.05);
    comJacobian(model, kin, J);
    ik.jacobian(com) = J.topRows<2>();
    const std::pair<int, Joint> points[] = {{wrist_l, Joint::WristLeft},
                                            {wrist_r, Joint::WristRight},
                                            {shoulder_l, Joint::ShoulderLeft},
                                            {shoulder_r, Joint::ShoulderRight}};
    for (const auto& [task, joint] : points) {
      pointJacobian(model, kin, joint, J);
      ik.jacobian(task) = J;
    }
    for (int t = 0; t < ik.taskCount(); ++t)
      for (int i = 0; i < ik.error(t).size(); ++i) ik.error(t)[i] = n(rng);
    for (int d = 0; d < kBodyDofs; ++d) ik.optimisation()[d] = n(rng);
  }
};

TEST(PikPriority, LowerLevelsDoNotChangeTheFirstOrderAchievementOfHigherOnes) {
  const BodyModel model(defaultSkeleton());
  std::mt19937 rng(17);
  std::normal_distribution<double> n(0.0, 0.05);
  BodyLevels levels;
  int checked = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    levels.load(model, randomBalancedAngles(model, rng), rng);
    BodyVector theta = BodyVector::Zero(), delta1, delta2;
    const IkStepReport report = levels.ik.step(theta, delta1);
    if (report.level_rank[0] < 2 || report.level_rank[1] < 6) continue;  // property needs full rank
    const Eigen::Vector2d com1 = levels.ik.jacobian(levels.com) * delta1;
    const Eigen::Vector3d wl1 = levels.ik.jacobian(levels.wrist_l) * delta1;
    const Eigen::Vector3d wr1 = levels.ik.jacobian(levels.wrist_r) * delta1;
    // Change everything below the wrists: shoulder errors and Jacobians, and z.
    for (int t : {levels.shoulder_l, levels.shoulder_r}) {
      for (int i = 0; i < 3; ++i) levels.ik.error(t)[i] = n(rng);
      levels.ik.jacobian(t) += 0.3 * Eigen::Matrix<double, 3, kBodyDofs>::Random();
    }
    for (int d = 0; d < kBodyDofs; ++d) levels.ik.optimisation()[d] = n(rng);
    levels.ik.step(theta, delta2);
    EXPECT_GT((delta1 - delta2).norm(), 1e-6);  // the lower levels did act
    const double diff = std::max({(levels.ik.jacobian(levels.com) * delta2 - com1).norm(),
                                  (levels.ik.jacobian(levels.wrist_l) * delta2 - wl1).norm(),
                                  (levels.ik.jacobian(levels.wrist_r) * delta2 - wr1).norm()});
    worst = std::max(worst, diff);
    EXPECT_LT(diff, 1e-9) << "trial " << trial;
    // And changing the wrists leaves the CoM level alone.
    levels.ik.error(levels.wrist_l)[0] += 0.1;
    levels.ik.step(theta, delta2);
    EXPECT_LT((levels.ik.jacobian(levels.com) * delta2 - com1).norm(), 1e-9);
    ++checked;
  }
  std::printf("[priority] %d full-rank cases, worst change of J_high dθ: %.2e\n", checked, worst);
  EXPECT_GT(checked, 400);
}

TEST(PikPriority, RankDeficientLevelGetsAnExactProjector) {
  // Two identical rows: rank 1; the next level must still not disturb that direction.
  PrioritizedIk<Eigen::Dynamic> ik(6);
  const int a = ik.addTask({0, 2, 1e-3});
  const int b = ik.addTask({1, 3, 1e-3});
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 1, 6> row;
    for (int i = 0; i < 6; ++i) row[i] = n(rng);
    ik.jacobian(a).row(0) = row;
    ik.jacobian(a).row(1) = 2.0 * row;
    for (int i = 0; i < ik.jacobian(b).size(); ++i) ik.jacobian(b).data()[i] = n(rng);
    for (int i = 0; i < 3; ++i) ik.error(b)[i] = n(rng);
    ik.error(a) << 1.0, 2.0;
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(6), d1(6), d2(6);
    const IkStepReport& report = ik.step(theta, d1);
    EXPECT_EQ(report.level_rank[0], 1);
    const double achieved = row.dot(d1);
    ik.error(b) *= -3.0;
    ik.step(theta, d2);
    EXPECT_NEAR(row.dot(d2), achieved, 1e-9);
  }
}

TEST(PikLimits, NeverExceededAfterAnyIterationWithClampingAndObserver) {
  PikSettings settings;
  settings.stall_threshold = 0.0;
  PikSolver solver(defaultSkeleton(1.75), settings);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int clamped_iterations = 0, observer_iterations = 0, passes_above_one = 0;
  for (int c = 0; c < 300; ++c) {
    solver.reset();
    for (int frame = 0; frame < 10; ++frame) {
      // Goals anywhere in a 2.4 m box around the chest: many unreachable, many at limits.
      EffectorGoals goals;
      goals.wrist_left_W = Eigen::Vector3d(u(rng), u(rng), 1.3 + u(rng));
      goals.wrist_right_W = Eigen::Vector3d(u(rng), u(rng), 1.3 + u(rng));
      if (frame % 3 == 0)
        goals.wrist_left_W = solver.kinematics().position(Joint::ShoulderLeft) +
                             0.5 * (solver.kinematics().position(Joint::WristLeft) -
                                    solver.kinematics().position(Joint::ShoulderLeft));
      for (int it = 0; it < 3; ++it) {
        const Posture& p = solver.solve(goals, 1);
        ASSERT_TRUE(withinLimits(solver.model(), solver.jointAngles())) << "case " << c;
        EXPECT_FALSE(solver.lastStep().limits_forced);
        clamped_iterations += p.stats.clamped_joints > 0;
        observer_iterations += p.stats.observer_fired[0] || p.stats.observer_fired[1];
        passes_above_one += solver.lastStep().clamp_passes > 1;
      }
    }
  }
  std::printf("[limits] 9000 iterations: %d with clamped joints, %d with the observer firing, %d re-solved\n",
              clamped_iterations, observer_iterations, passes_above_one);
  EXPECT_GT(clamped_iterations, 1000);
  EXPECT_GT(observer_iterations, 100);
}

TEST(PikLimits, GeneralStepLandsClampedJointsOnTheirLimits) {
  PrioritizedIk<Eigen::Dynamic> ik(30);
  const int t = ik.addTask({0, 6, 1e-2});
  std::mt19937 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(30, -0.05),
                        upper = Eigen::VectorXd::Constant(30, 0.05);
  ik.setLimits(lower, upper);
  for (int trial = 0; trial < 200; ++trial) {
    for (int i = 0; i < ik.jacobian(t).size(); ++i) ik.jacobian(t).data()[i] = n(rng);
    for (int i = 0; i < 6; ++i) ik.error(t)[i] = n(rng);
    Eigen::VectorXd theta(30), delta(30);
    for (int i = 0; i < 30; ++i) theta[i] = 0.04 * n(rng) / 3.0;
    theta = theta.cwiseMax(lower).cwiseMin(upper);
    const IkStepReport& report = ik.step(theta, delta);
    EXPECT_FALSE(report.limits_forced);
    EXPECT_GT(report.clamped_count, 0);
    const Eigen::VectorXd next = theta + delta;
    EXPECT_LE(next.maxCoeff(), 0.05 + 1e-15);
    EXPECT_GE(next.minCoeff(), -0.05 - 1e-15);
  }
}

// On the virtual-foot body: the legged body reaches a goal toward the shoulder with a knee bend
// even without the observer, so the stall it guards against is the rigid body's.
TEST(PikObserver, FiresForAnExtendedArmWithAGoalTowardTheShoulderAndTheArmFlexes) {
  for (bool observer : {true, false}) {
    PikSettings settings;
    settings.body.layout = BodyLayout::VirtualFoot;
    settings.observer.enabled = observer;
    settings.observer.direction_threshold = 0.1745;  // the paper's 10° cone is enough here
    settings.stall_threshold = 0.0;
    PikSolver solver(defaultSkeleton(1.75), settings);
    const BodyKinematics& rest = solver.kinematics();
    EffectorGoals goals;
    const Eigen::Vector3d shoulder = rest.position(Joint::ShoulderLeft);
    goals.wrist_left_W = shoulder + 0.7 * (rest.position(Joint::WristLeft) - shoulder);  // on the arm line
    goals.wrist_right_W = rest.position(Joint::WristRight);
    bool fired = false;
    int converged_at = -1;
    double error = 0.0;
    for (int it = 1; it <= 40; ++it) {
      const Posture& p = solver.solve(goals, 1);
      fired = fired || p.stats.observer_fired[0];
      error = (solver.kinematics().position(Joint::WristLeft) - *goals.wrist_left_W).norm();
      if (error < 1e-3 && converged_at < 0) converged_at = it;
    }
    std::printf("[observer %s] fired: %d, < 1 mm at iteration %d, error after 40: %.4f m, elbow %.3f rad\n",
                observer ? "on " : "off", fired, converged_at, error,
                solver.jointAngles()[dofIndex(BodyDof::ElbowLeftFlexion)]);
    if (observer) {
      EXPECT_TRUE(fired);
      EXPECT_GT(converged_at, 0);
      EXPECT_LE(converged_at, 20);
      EXPECT_GT(solver.jointAngles()[dofIndex(BodyDof::ElbowLeftFlexion)], 0.5);
    } else {
      EXPECT_FALSE(fired);
      EXPECT_GT(error, 0.05);  // stalls: the first-order step cannot flex a straight arm
    }
  }
}

// Settles, but not to a point: at the stretched-arm singularity with the elbow on its limit
// the body leans toward the goal as far as balance allows (the whole-body CoM, the stretched
// arm's mass included, stays over the foot), and
// the null-space tasks (shoulders, rest attraction) keep a small 2-cycle (measured: 0.07 rad
// per frame; the clavicle, which rises with the arm's elevation, turns it into ~1 mm of wrist
// distance, 0.1 mm without it). The test bounds it so a growing oscillation fails. The first
// frame gets the live budget (no 30-step cold start), so the settling over frames is seen.
// On the virtual-foot body (balance onto the rest CoM); the legged body's far goal is
// PikPelvis.AWristGoalOutOfReachIsReachedTowardAndTheBodySettles.
TEST(PikUnreachable, FarGoalSettlesOnTheClosestPostureWithABoundedResidualCycle) {
  PikSettings settings;
  settings.body.layout = BodyLayout::VirtualFoot;
  settings.cold_start_steps = settings.steps;
  PikSolver solver(defaultSkeleton(1.75), settings);
  const Eigen::Vector3d shoulder = solver.kinematics().position(Joint::ShoulderRight);
  EffectorGoals goals;
  goals.wrist_right_W = shoulder + Eigen::Vector3d(1.5, -0.8, 0.2);  // 1.7 m away: out of reach
  goals.wrist_left_W = solver.kinematics().position(Joint::WristLeft);
  std::vector<double> distance;
  BodyVector previous = solver.jointAngles();
  double largest_late_change = 0.0;
  SolveStatus status = SolveStatus::NotRun;
  for (int frame = 0; frame < 80; ++frame) {
    const Posture& p = solver.solve(goals);
    status = p.stats.status;
    distance.push_back((p.position(Joint::WristRight) - *goals.wrist_right_W).norm());
    if (frame >= 60)
      largest_late_change = std::max(largest_late_change, (solver.jointAngles() - previous).norm());
    previous = solver.jointAngles();
    // Balance is corrected before each step: the last step's arm motion is balanced next frame
    // (measured up to 4 mm in the first frames of this stretch).
    EXPECT_LT(testing::balanceMiss(solver.model(), solver.kinematics(),
                                   solver.settings().balance_lateral_tolerance),
              5e-3);
  }
  const auto [lo, hi] = std::minmax_element(distance.begin() + 60, distance.end());
  std::printf(
      "[unreachable] distance: first %.3f m, final %.4f m, spread over the last 20 frames %.2e m, "
      "largest posture change %.2e rad\n",
      distance.front(), distance.back(), *hi - *lo, largest_late_change);
  EXPECT_EQ(status, SolveStatus::Unreachable);
  EXPECT_LT(distance.back(), distance.front() - 0.3);
  EXPECT_LT(*hi - *lo, 2e-3);
  EXPECT_LT(largest_late_change, 0.1);
}

// One wrist goal from a random balanced posture, the other wrist lost: the lost wrist's rows
// are dropped, the right arm stays near rest, the left wrist reaches its goal. `shrink` and
// `with_head_and_cog` as randomBalancedAngles and the goals of the live pipeline with one hand
// lost; `frames` solves of 30 steps from the rest posture.
void expectALostWristDropsItsRows(BodyLayout layout, double shrink, bool with_head_and_cog, int frames,
                                  int at_least) {
  PikSettings settings;
  settings.body.layout = layout;
  PikSolver solver(defaultSkeleton(1.75), settings);
  const BodyModel& model = solver.model();
  std::mt19937 rng(31);
  int converged = 0, on_goal = 0;
  for (int c = 0; c < 100; ++c) {
    BodyKinematics kin = testing::standingKinematics(model);
    forwardKinematics(model, randomBalancedAngles(model, rng, shrink), kin);
    EffectorGoals goals;
    goals.wrist_left_W = kin.position(Joint::WristLeft);
    if (with_head_and_cog) {
      goals.head_W = kin.position(Joint::Head);
      goals.cog_W = kin.com_W;
    }
    solver.reset();
    const BodyVector before = solver.jointAngles();
    for (int f = 1; f < frames; ++f) solver.solve(goals, 30);
    const Posture& p = solver.solve(goals, 30);
    converged += p.stats.status == SolveStatus::Converged;
    on_goal += (p.position(Joint::WristLeft) - *goals.wrist_left_W).norm() < 1e-3;
    // Only the left wrist's rows (and, on legs, the head's: it shares the wrists' level).
    EXPECT_EQ(solver.lastStep().level_rows[1], layout == BodyLayout::Pelvis && with_head_and_cog ? 6 : 3);
    // The right arm only feels the rest attraction and the shoulders: it stays near rest.
    EXPECT_LT((solver.jointAngles().segment<3>(dofIndex(BodyDof::ShoulderRightFlexion)) -
               before.segment<3>(dofIndex(BodyDof::ShoulderRightFlexion)))
                  .norm(),
              0.3);
  }
  std::printf("[lost wrist, %s] converged %d, left wrist within 1 mm %d of 100\n",
              std::string(layoutName(layout)).c_str(), converged, on_goal);
  EXPECT_GE(converged, at_least);
  EXPECT_GE(on_goal, at_least);
}

// The virtual foot: a wrist alone, from anywhere in the limits, in one 30-step solve.
TEST(PikMissingWrist, ALostWristDropsItsRowsAndTheOtherStillConverges) {
  expectALostWristDropsItsRows(BodyLayout::VirtualFoot, 1.0, false, 1, 95);
}

// The legged body (the default) needs what the live pipeline gives with one hand lost: the head
// and the CoG. Its knee bend and lean are evidenced by the head, and a wrist beyond the arm is
// asked of the shoulder slowly (wrist_within_reach), so it gets six 30-step solves and postures
// in 60 % of the limits. Measured 2026-12-24: 96 of 100 within 1 mm (88 in 80 % of the limits;
// with the wrist goal alone 75, and 56 in the full limits: from one wrist the legged body does
// not find a deep knee bend or trunk flexion, the virtual foot does in one solve).
TEST(PikMissingWrist, OnLegsALostWristDropsItsRowsAndTheOtherConvergesWithTheHead) {
  expectALostWristDropsItsRows(BodyLayout::Pelvis, 0.6, true, 6, 92);
}

// The first solve after construction or reset() has no previous posture to track from and may
// take cold_start_steps; later solves keep the live budget; setJointAngles gives a start, so
// the solve after it is not a cold one.
TEST(PikColdStart, OnlyTheFirstSolveAfterConstructionOrResetTakesTheLongerBudget) {
  PikSettings settings;  // 5 steps, 30 on a cold start
  PikSolver solver(defaultSkeleton(1.75), settings);
  std::mt19937 rng(17);
  auto farGoals = [&] {
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), randomBalancedAngles(solver.model(), rng, 0.6), kin);
    return testing::wristGoalsOf(kin);
  };
  int cold_longer = 0, warm_longer = 0, after_start = 0;
  for (int trial = 0; trial < 20; ++trial) {
    solver.reset();
    const Posture& first = solver.solve(farGoals());
    EXPECT_LE(first.stats.iterations, settings.cold_start_steps);
    if (first.stats.iterations > settings.steps) ++cold_longer;
    warm_longer += solver.solve(farGoals()).stats.iterations > settings.steps ? 1 : 0;
    ASSERT_TRUE(solver.setJointAngles(solver.model().restAngles()));
    after_start += solver.solve(farGoals()).stats.iterations > settings.steps ? 1 : 0;
  }
  std::printf("[cold start] first solves over %d steps: %d of 20\n", settings.steps, cold_longer);
  EXPECT_GT(cold_longer, 10);  // random postures far from the calibration one need more than 5
  EXPECT_EQ(warm_longer, 0);
  EXPECT_EQ(after_start, 0);
  PikSettings bad;
  bad.cold_start_steps = 0;
  EXPECT_THROW(PikSolver(defaultSkeleton(1.75), bad), std::invalid_argument);
}

}  // namespace
}  // namespace reachlab::ik
