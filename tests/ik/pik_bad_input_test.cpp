// Bad arguments to the body model, the general solver and PikSolver: clear errors at setup,
// a status (never a throw, never a changed posture) per frame.
#include <gtest/gtest.h>

#include <limits>

#include "pik_test_support.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::ik {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename F>
std::string thrownMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PikBadInput, NonFiniteGoalKeepsTheLastValidPosture) {
  PikSolver solver(defaultSkeleton());
  EffectorGoals good;
  good.wrist_left_W = Eigen::Vector3d(0.3, 0.25, 1.1);
  good.wrist_right_W = Eigen::Vector3d(0.3, -0.25, 1.1);
  const Posture before = solver.solve(good);
  ASSERT_TRUE(before.valid);
  const BodyVector q = solver.jointAngles();
  for (int which = 0; which < 5; ++which) {
    EffectorGoals bad = good;
    const Eigen::Vector3d nan(kNaN, 0.0, 1.0);
    (which == 0   ? bad.wrist_left_W
     : which == 1 ? bad.wrist_right_W
     : which == 2 ? bad.head_W
     : which == 3 ? bad.cog_W
                  : bad.pelvis_W) = nan;
    const Posture& p = solver.solve(bad);
    EXPECT_EQ(p.stats.status, SolveStatus::InvalidInput);
    EXPECT_EQ(p.stats.iterations, 0);
    EXPECT_TRUE(p.valid);
    EXPECT_EQ(solver.jointAngles(), q);
    for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(p.p_W[j], before.p_W[j]);
  }
  // An infinite goal too, then a good one solves again.
  EffectorGoals inf = good;
  inf.wrist_left_W->z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.solve(inf).stats.status, SolveStatus::InvalidInput);
  EXPECT_NE(solver.solve(good).stats.status, SolveStatus::InvalidInput);
}

TEST(PikBadInput, NoGoalsAtAllStillBalances) {
  PikSolver solver(defaultSkeleton());
  const Posture& p = solver.solve(EffectorGoals{});
  EXPECT_EQ(p.stats.status, SolveStatus::Converged);
  EXPECT_TRUE(solver.setJointAngles(BodyVector::Constant(0.05)));
  EXPECT_NE(solver.solve(EffectorGoals{}, 10).stats.status, SolveStatus::InvalidInput);
  // Forward over the foot; sideways within the stance tolerance of the whole-body masses.
  EXPECT_LT(
      testing::balanceMiss(solver.model(), solver.kinematics(), PikSettings{}.balance_lateral_tolerance),
      1e-3);
}

TEST(PikBadInput, NonFiniteStartStateIsRefused) {
  PikSolver solver(defaultSkeleton());
  const BodyVector q = solver.jointAngles();
  BodyVector bad = BodyVector::Zero();
  bad[4] = kNaN;
  EXPECT_FALSE(solver.setJointAngles(bad));
  EXPECT_EQ(solver.jointAngles(), q);
}

TEST(PikBadInput, BodyModelRejectsBadLimitsAndMassesNamingTheField) {
  BodyModelOptions inverted;
  inverted.limits.lower[dofIndex(BodyDof::ThoraxTwist)] = 1.0;
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), inverted); }).find("thorax_twist"),
            std::string::npos);
  BodyModelOptions excluded;
  excluded.limits.lower[dofIndex(BodyDof::ElbowLeftFlexion)] = 0.3;  // rest flexion 0 lies outside
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), excluded); }).find("elbow_left_flexion"),
            std::string::npos);
  BodyModelOptions nan_limit;
  nan_limit.limits.upper[0] = kNaN;
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), nan_limit); }).find("foot_flexion"),
            std::string::npos);
  BodyModelOptions mass;
  mass.mass_model = BodyMassModel::Paper;
  mass.mass.lower_body = 0.6;
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), mass); }).find("sum to 1"), std::string::npos);
  BodyModelOptions full;
  full.full_body.arm = 0.3;
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), full); }).find("balance_masses.arm"),
            std::string::npos);
  full = BodyModelOptions{};
  full.full_body.head = 0.2;  // no longer sums to 1
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), full); }).find("sum to 1"), std::string::npos);
  BodyModelOptions model;
  model.mass_model = static_cast<BodyMassModel>(9);
  EXPECT_NE(thrownMessage([&] { BodyModel m(defaultSkeleton(), model); }).find("mass_model"),
            std::string::npos);
  Skeleton broken = defaultSkeleton();
  broken.rest_W[index(Joint::Head)].x() = kNaN;
  EXPECT_NE(thrownMessage([&] { BodyModel m(broken); }).find("non-finite"), std::string::npos);
}

TEST(PikBadInput, SettingsAreValidatedWithTheFieldName) {
  const Skeleton s = defaultSkeleton();
  PikSettings steps;
  steps.steps = 0;
  EXPECT_NE(thrownMessage([&] { PikSolver p(s, steps); }).find("steps"), std::string::npos);
  PikSettings damping;
  damping.wrist.damping = 0.0;
  EXPECT_NE(thrownMessage([&] { PikSolver p(s, damping); }).find("wrist.damping"), std::string::npos);
  PikSettings weights;
  weights.joint_weights[3] = -1.0;
  EXPECT_NE(thrownMessage([&] { PikSolver p(s, weights); }).find("joint_weights"), std::string::npos);
  PikSettings extra;
  extra.extra_tasks.push_back({Joint::WristLeft, 1, {0.01, 0.1}, true});
  EXPECT_NE(thrownMessage([&] { PikSolver p(s, extra); }).find("wrist_left"), std::string::npos);
  PikSettings level;
  level.extra_tasks.push_back({Joint::Head, 9, {0.01, 0.1}, true});
  EXPECT_NE(thrownMessage([&] { PikSolver p(s, level); }).find("level"), std::string::npos);
}

TEST(PikBadInput, GeneralSolverRejectsBadTasks) {
  PrioritizedIk<Eigen::Dynamic> ik(10);
  EXPECT_NE(thrownMessage([&] { ik.addTask({-1, 3, 0.01}); }).find("level"), std::string::npos);
  EXPECT_NE(thrownMessage([&] { ik.addTask({0, 0, 0.01}); }).find("rows"), std::string::npos);
  EXPECT_NE(thrownMessage([&] { ik.addTask({0, 3, 0.0}); }).find("damping"), std::string::npos);
  ik.addTask({0, 6, 0.01});
  EXPECT_NE(thrownMessage([&] { ik.addTask({0, 7, 0.01}); }).find("more than 12"), std::string::npos);
  EXPECT_NE(thrownMessage([] { PrioritizedIk<kBodyDofs> fixed(14); }).find("dofs"), std::string::npos);
}

}  // namespace
}  // namespace reachlab::ik
