#include "reachlab/ik/comparison_metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "reachlab/ik/analytic_solver.h"
#include "support/allocation_counter.h"

namespace reachlab::ik {
namespace {

// Keeps a result alive so the optimiser cannot drop the call under test.
volatile int g_present = 0;
template <class T>
void keep(const std::optional<T>& value) {
  g_present = g_present + (value.has_value() ? 1 : 0);
}

Posture solvedPosture(std::mt19937& rng) {
  static const Skeleton sk = defaultSkeleton();
  // The paper's rigid trunk: its back → neck axis stays perpendicular to the shoulders, which
  // the trunk-angle test below relies on (the balanced trunk bends the back less than the thorax).
  AnalyticSettings settings;
  settings.trunk_model = AnalyticTrunkModel::Paper;
  AnalyticSolver solver(sk, settings);
  std::uniform_real_distribution<double> box(-0.3, 0.3);
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head) + 0.2 * Eigen::Vector3d(box(rng), box(rng), box(rng));
  g.cog_W = solver.posture().com_W;
  g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(0.35 + box(rng), box(rng), box(rng));
  g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(0.35 + box(rng), box(rng), box(rng));
  return solver.solve(g);
}

TEST(ComparisonMetrics, WristGoalErrorIsTheDistanceAndAbsentWithoutAGoal) {
  std::mt19937 rng(1);
  const Posture p = solvedPosture(rng);
  EffectorGoals g;
  g.wrist_left_W = p.position(Joint::WristLeft) + Eigen::Vector3d(0.003, -0.004, 0.0);
  EXPECT_NEAR(*wristGoalError(p, g, Side::Left), 0.005, 1e-15);
  EXPECT_FALSE(wristGoalError(p, g, Side::Right));
  Posture invalid = p;
  invalid.valid = false;
  EXPECT_FALSE(wristGoalError(invalid, g, Side::Left));
}

TEST(ComparisonMetrics, PointErrorsMeasureEveryComparedPoint) {
  std::mt19937 rng(2);
  const Posture p = solvedPosture(rng);
  ReferenceJoints truth = referenceOf(p);
  truth.p_W[index(Joint::ElbowRight)] += Eigen::Vector3d(0, 0, 0.02);
  truth.p_W[index(Joint::Head)] += Eigen::Vector3d(0.01, 0, 0);
  truth.com_W += Eigen::Vector3d(0, 0.007, 0);
  truth.p_W[index(Joint::Thorax)] += Eigen::Vector3d(1, 1, 1);  // not a compared point
  const PointErrors e = *pointErrors(p, truth);
  for (std::size_t k = 0; k < kComparedPointCount; ++k) {
    const ComparedPoint point = ComparedPoint(k);
    const double expected = point == ComparedPoint::ElbowRight ? 0.02
                            : point == ComparedPoint::Head     ? 0.01
                            : point == ComparedPoint::Com      ? 0.007
                                                               : 0.0;
    EXPECT_NEAR(e[k], expected, 1e-15) << comparedPointName(point);
  }
}

// Against a two-pass computation over random sequences; rmse² = mean² + stddev² by definition.
TEST(ComparisonMetrics, StatisticsMatchATwoPassComputation) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    std::lognormal_distribution<double> norm(-5.0, 1.0);
    std::vector<double> values(1 + trial * 37);
    for (double& v : values) v = norm(rng);
    ErrorStatistics stats;
    for (double v : values) stats.add(v);
    stats.add(std::numeric_limits<double>::quiet_NaN());
    double mean = 0, squares = 0, max = 0;
    for (double v : values) mean += v, squares += v * v, max = std::max(max, v);
    mean /= values.size();
    double var = 0;
    for (double v : values) var += (v - mean) * (v - mean);
    var /= values.size();
    EXPECT_EQ(stats.count(), values.size());
    EXPECT_EQ(stats.rejected(), 1u);
    EXPECT_NEAR(stats.mean(), mean, 1e-12 * mean);
    EXPECT_NEAR(stats.rmse(), std::sqrt(squares / values.size()), 1e-12 * mean);
    EXPECT_NEAR(stats.stddev(), std::sqrt(var), 1e-9 * mean);
    EXPECT_NEAR(stats.rmse() * stats.rmse(), stats.mean() * stats.mean() + stats.stddev() * stats.stddev(),
                1e-10 * squares / values.size());
    EXPECT_EQ(stats.max(), max);
  }
  const ErrorStatistics empty;
  EXPECT_EQ(empty.count(), 0u);
  EXPECT_EQ(empty.mean(), 0.0);
  EXPECT_EQ(empty.rmse(), 0.0);
  EXPECT_EQ(empty.stddev(), 0.0);
}

TEST(ComparisonMetrics, AccumulatingDoesNotAllocate) {
  std::mt19937 rng(4);
  const Posture p = solvedPosture(rng);
  const ReferenceJoints truth = referenceOf(solvedPosture(rng));
  EffectorGoals g;
  g.wrist_left_W = Eigen::Vector3d(0.3, 0.2, 1.1);
  PointErrorStatistics stats;
  ErrorStatistics wrist;
  const test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    stats.add(*pointErrors(p, truth));
    wrist.add(*wristGoalError(p, g, Side::Left));
    keep(swivelDifference(p, p, Side::Left));
    keep(trunkAngleDifference(p, p));
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(stats.of(ComparedPoint::Com).count(), 1000u);
}

// Rotating an elbow about its shoulder→wrist axis by θ gives a swivel difference of θ, wherever
// the arm points and whichever posture the other arm plane comes from.
TEST(ComparisonMetrics, SwivelDifferenceIsTheRotationOfTheElbowAboutTheArmAxis) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  int measured = 0, straight_arms = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Posture a = solvedPosture(rng);
    for (Side side : {Side::Left, Side::Right}) {
      const double theta = angle(rng);
      Posture b = a;
      const Eigen::Vector3d s = a.position(shoulderOf(side)), w = a.position(wristOf(side));
      const Eigen::AngleAxisd R(theta, (w - s).normalized());
      b.p_W[index(elbowOf(side))] = s + R * (a.position(elbowOf(side)) - s);
      const Eigen::Vector3d axis = (w - s).normalized(), upper = a.position(elbowOf(side)) - s;
      if ((upper - upper.dot(axis) * axis).norm() < 1e-3) {  // stretched toward an unreachable goal
        ++straight_arms;
        continue;
      }
      ++measured;
      ASSERT_TRUE(swivelDifference(a, b, side));
      EXPECT_NEAR(*swivelDifference(a, b, side), theta, 1e-9);
      EXPECT_NEAR(*swivelDifference(b, a, side), -theta, 1e-9);
      // The whole of b moved rigidly elsewhere: still a defined, finite difference.
      Posture c = b;
      const Eigen::AngleAxisd tilt(0.3, Eigen::Vector3d(1, 2, 3).normalized());
      for (Eigen::Vector3d& p : c.p_W) p = tilt * (p - s) + s + Eigen::Vector3d(1, 0, 0);
      EXPECT_TRUE(std::isfinite(*swivelDifference(a, c, side)));
    }
  }
  EXPECT_GT(measured, 400);
  RecordProperty("straight_arms_skipped", straight_arms);
  Posture straight = solvedPosture(rng);
  straight.p_W[index(Joint::ElbowLeft)] =
      0.5 * (straight.position(Joint::ShoulderLeft) + straight.position(Joint::WristLeft));
  EXPECT_FALSE(swivelDifference(straight, straight, Side::Left));
}

TEST(ComparisonMetrics, TrunkAngleDifferenceMeasuresLeanAndTwist) {
  std::mt19937 rng(6);
  const Posture a = solvedPosture(rng);
  const Eigen::Vector3d pivot = a.position(Joint::Back);
  const Eigen::Vector3d lateral =
      (a.position(Joint::ShoulderRight) - a.position(Joint::ShoulderLeft)).normalized();
  const Eigen::Vector3d up = (a.position(Joint::Neck) - pivot).normalized();
  for (double theta : {0.0, 0.1, 0.7, 2.0}) {
    Posture lean = a, twist = a;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      lean.p_W[j] = pivot + Eigen::AngleAxisd(theta, lateral) * (a.p_W[j] - pivot);
      twist.p_W[j] = pivot + Eigen::AngleAxisd(theta, up) * (a.p_W[j] - pivot);
    }
    const TrunkAngleDifference dl = *trunkAngleDifference(a, lean);
    EXPECT_NEAR(dl.longitudinal, theta, 1e-9);
    EXPECT_NEAR(dl.lateral, 0.0, 1e-7);
    const TrunkAngleDifference dt = *trunkAngleDifference(a, twist);
    EXPECT_NEAR(dt.longitudinal, 0.0, 1e-7);
    const double expected_lateral =
        std::acos(std::cos(theta) * (1 - std::pow(lateral.dot(up), 2)) + std::pow(lateral.dot(up), 2));
    EXPECT_NEAR(dt.lateral, expected_lateral, 1e-7);
  }
}

}  // namespace
}  // namespace reachlab::ik
